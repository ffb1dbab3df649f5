"""``pushplan figures``: the numbers behind each figure against independent computations.

The pixels are not compared; each figure's JSON is, with values recomputed here from the
paper's equations written out again, plain line intersections, or brute force
(``tests/_independent.py``).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from pushplan import final_orientation
from pushplan.cli import main
from tests._independent import brute_force_minimum, independent_com_height

NAMES = {
    "4": "fig04-capture-region",
    "4b": "fig04b-capture-tiers",
    "7": "fig07-final-orientation",
    "8": "fig08-stage3",
    "9-10": "fig09-10-failure-and-better-tool",
    "11": "fig11-friction-cones",
    "12": "fig12-wiggle-friction",
    "13": "fig13-simple-push",
    "14": "fig14-wiggle-push",
}


@pytest.fixture(scope="module")
def figures(tmp_path_factory):
    out = tmp_path_factory.mktemp("figures")
    assert main(["figures", "--out", str(out)]) == 0
    data = {}
    for number, name in NAMES.items():
        png = out / f"{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
        doc = json.loads((out / f"{name}.json").read_text())
        assert doc["schema_version"] == 1 and doc["figure"] == number and doc["caption"]
        data[number] = doc["data"]
    return out, data


def _domain(alpha, n, m):
    """eqs. (14)-(15) written out again."""
    beta = math.atan2(m[1] - n[1], m[0] - n[0])
    return (max(beta, math.pi / 2 - alpha, 0.0),
            min(math.pi - alpha + beta, math.pi - alpha, math.pi / 2))


def test_fig4_boundary_satisfies_eq6(figures):
    """Every boundary sample of Fig. 4 from eqs. (2)-(6) and the limits stated after eq. (7)."""
    _, data = figures
    d = data["4"]
    alpha = math.radians(d["alpha_deg"])
    eta, xi = d["com_part_mm"]
    nx, mx = d["finger_n_mm"][0], d["finger_m_mm"][0]
    mus = set()
    for reg in d["regions"]:
        mu = reg["mu_contact"]
        mus.add(mu)
        cone = math.atan(mu)
        lo, hi = (math.radians(x) for x in reg["theta_range_deg"])
        assert lo == pytest.approx(-cone) and hi == pytest.approx(math.pi - alpha + cone)  # (7)
        for th_deg, left, right in zip(reg["theta_deg"], reg["left_mm"], reg["right_mm"],
                                       strict=True):
            th = math.radians(th_deg)
            assert lo < th < hi
            delta_m = th if -cone < th < cone else cone  # eq. (2)
            lam_m = eta - xi * math.tan(delta_m)  # eq. (3)
            tilt = math.pi - th - alpha
            delta_n = tilt if -cone < tilt < cone else cone  # eq. (4)
            along = eta * math.cos(alpha) + xi * math.sin(alpha)  # T·(α)
            height = eta * math.cos(alpha - math.pi / 2) + xi * math.sin(alpha - math.pi / 2)
            lam_n = along - height * math.tan(delta_n)  # eq. (5)
            # A contact point lies on the facet, beyond the vertex: λ >= 0.
            lam_m, lam_n = max(lam_m, 0.0), max(lam_n, 0.0)
            c_mx = mx - lam_m * math.cos(th)  # eq. (6)
            c_nx = nx - lam_n * math.cos(th + alpha)
            # After eq. (7): an unreachable facet's finger must miss: the limit is its x.
            if th >= math.pi / 2:
                c_mx = mx
            if th <= math.pi / 2 - alpha:
                c_nx = nx
            assert right == pytest.approx(c_mx, abs=1e-9)
            assert left == pytest.approx(c_nx, abs=1e-9)
    assert mus == {0.0, 0.3}  # the paper's dashed and solid regions


def test_fig7_com_on_the_push_line_through_the_icr(figures):
    """At ϑ_f the CoM lies on the vertical through the ICR (eq. 9, r = 0): the ICR from plain
    line intersections of the two contact normals."""
    _, data = figures
    parts = data["7"]["parts"]
    assert len(parts) == 2 and parts[0]["alpha_deg"] != parts[1]["alpha_deg"]
    for p in parts:
        th = math.radians(p["theta_f_deg"])
        a = math.radians(p["alpha_deg"])
        n, m = np.array(p["finger_n_mm"]), np.array(p["finger_m_mm"])
        um = np.array([math.cos(th), math.sin(th)])  # M facet direction
        un = np.array([math.cos(th + a), math.sin(th + a)])  # N facet direction
        # The vertex: C + s um = M and C + t un = N.
        s, t = np.linalg.solve(np.column_stack([um, -un]), m - n)
        c = m - s * um
        assert np.allclose(c, n - t * un)
        # The normals through M and N: M + u nm = N + w nn.
        nm, nn = np.array([-um[1], um[0]]), np.array([-un[1], un[0]])
        u, w = np.linalg.solve(np.column_stack([nm, -nn]), n - m)
        icr = m + u * nm
        eta, xi = p["com_part_mm"]
        com = c + eta * um + xi * np.array([-um[1], um[0]])
        assert com[0] == pytest.approx(icr[0], abs=1e-6)
        assert np.allclose(p["icr_mm"], icr, atol=1e-9)
        assert np.allclose(p["com_mm"], com, atol=1e-9)
        assert np.allclose(p["vertex_mm"], c, atol=1e-9)
        # The outline drawn is the part placed there: the vertex C is one of its vertices.
        outline = np.array(p["outline_mm"])
        assert np.min(np.hypot(*(outline - c).T)) < 1e-9


def test_fig8_minimum_is_final_orientation(figures):
    _, data = figures
    d = data["8"]
    alpha = math.radians(d["alpha_deg"])
    com = np.array(d["com_part_mm"])
    n, m = np.array(d["finger_n_mm"]), np.array(d["finger_m_mm"])
    th_f = math.radians(d["theta_f_deg"])
    assert th_f == pytest.approx(float(final_orientation(alpha, com, n, m)), abs=1e-12)
    lo, hi = _domain(alpha, n, m)
    assert np.allclose(np.radians(d["domain_deg"]), (lo, hi))
    x, fx = brute_force_minimum(alpha, com, n, m, lo, hi)
    assert th_f == pytest.approx(x, abs=1e-6)
    # The drawn curve is eq. (13), recomputed by intersecting the facet lines.
    th = np.radians(d["theta_deg"])
    assert np.allclose(d["com_height_mm"], independent_com_height(th, alpha, com, n, m),
                       atol=1e-9)
    assert np.allclose(np.array(d["com_path_mm"])[:, 1], d["com_height_mm"])
    assert d["com_at_rest_mm"][1] == pytest.approx(fx, abs=1e-9)
    ends = independent_com_height(np.array([lo, hi]), alpha, com, n, m)
    assert d["symmetry_d_mm"] == pytest.approx(abs(ends[1] - ends[0]), abs=1e-9)
    assert d["symmetry_d_mm"] < 1e-6  # eq. (16)'s γ balances the two ends (as in Fig. 8)


def test_figs9_10_failure_and_the_better_tool(figures):
    _, data = figures
    f9, f10 = data["9-10"]["fig9"], data["9-10"]["fig10"]
    for d in (f9, f10):
        alpha = math.radians(d["alpha_deg"])
        com = np.array(d["com_part_mm"])
        n, m = np.array(d["finger_n_mm"]), np.array(d["finger_m_mm"])
        lo, hi = _domain(alpha, n, m)
        th = np.linspace(lo, hi, 20001)
        ty = independent_com_height(th, alpha, com, n, m)
        d["_interior"] = 0 < int(np.argmin(ty)) < len(th) - 1
        d["_d"] = abs(ty[-1] - ty[0])
        d["_brute"] = brute_force_minimum(alpha, com, n, m, lo, hi)[0]
        assert np.allclose(d["com_height_mm"],
                           independent_com_height(np.radians(d["theta_deg"]), alpha, com, n, m),
                           atol=1e-9)
    # Fig. 9: γ = 0, ᴳT_y has no minimum inside the domain: the part falls to the lower end.
    assert f9["gamma_deg"] == 0.0 and f9["status"] == "no-minimum" and not f9["_interior"]
    assert f9["falls_at"] == ("low" if f9["com_height_mm"][0] < f9["com_height_mm"][-1]
                              else "high")
    # Fig. 10: the better γ has a stable interior minimum, found by brute force too.
    assert f10["status"] == "stable" and f10["_interior"]
    assert math.radians(f10["theta_f_deg"]) == pytest.approx(f10["_brute"], abs=1e-6)
    assert f10["_d"] < 1e-6 < f9["_d"]


def test_figure_names_match_the_figures(figures):
    from pushplan.figures import FIGURE_NAMES

    out, _ = figures
    assert sorted(f"{n}.png" for n in FIGURE_NAMES) == sorted(p.name for p in out.glob("*.png"))


def test_figures_refuses_to_overwrite(figures, capsys):
    out, _ = figures
    assert main(["figures", "--out", str(out)]) == 2
    assert "--force" in capsys.readouterr().err
    (out / "x").write_text("")
    assert main(["figures", "--out", str(out / "x")]) == 2
    assert main(["figures", "--out", str(out / "new"), "--examples", str(out)]) == 2
    assert "--examples" in capsys.readouterr().err


def test_fig12_in_plane_friction_share(figures):
    """Coulomb friction against the relative velocity (v_t, V cos φ): its in-plane share is
    v_t/|v|, and over a period it averages (2/π) K(−(V/v_t)²) (complete elliptic integral)."""
    from scipy.special import ellipk

    _, data = figures
    d = data["12"]
    phase = np.radians(d["phase_deg"])
    assert phase[0] == 0.0 and phase[-1] == pytest.approx(2 * math.pi)
    ratios = [c["ratio"] for c in d["curves"]]
    assert ratios[0] == 0.0 and len(ratios) >= 3
    for c in d["curves"]:
        k = c["ratio"]
        vt, vz = 1.0, k * np.cos(phase)
        assert np.allclose(c["share"], vt / np.hypot(vt, vz), atol=1e-12)
        assert c["mean"] == pytest.approx(2 / math.pi * ellipk(-k * k), rel=1e-6)
    means = [c["mean"] for c in d["curves"]]
    assert means[0] == pytest.approx(1.0) and all(np.diff(means) < 0)
    ins = d["instant"]
    v, f = np.array(ins["velocity"]), np.array(ins["friction"])
    # The friction opposes the relative velocity and has the magnitude μ_c (F_n = 1).
    assert np.hypot(*f) == pytest.approx(ins["mu_contact"])
    assert np.dot(f, v) == pytest.approx(-ins["mu_contact"] * np.hypot(*v))
    assert ins["in_plane_share"] == pytest.approx(abs(f[0]) / ins["mu_contact"])


def test_figs13_14_wiggling_removes_the_spread(figures):
    """Figs. 13-14 simulated: the paper's starts (the part's x_P at 20°, 44°, 81° and 23°,
    67°, 87° in the tool frame), ω = 0; with wiggling the final orientations gather at the
    frictionless rest (ω = 0, §III) and spread far less than without (paper: 9° and 0.6°)."""
    _, data = figures
    f13, f14 = data["13"], data["14"]
    assert f13["runs"][0]["start_theta_deg"] == 20.0 and f14["runs"][2]["start_theta_deg"] == 87.0
    for d in (f13, f14):
        psi = d["push_direction_deg"]
        # ψ = ω + φ − ϑ_f + 90° (φ = 0: the pushed corner's x_P is the part frame's x).
        assert psi == pytest.approx(0.0 - d["theta_f_deg"] + 90.0)
        for run in d["runs"]:
            assert run["success"]
            # ϑ_0 = θ + φ − ψ + 90°: the start pose has the part at ϑ_0 in the tool frame.
            assert run["start_pose"]["theta_deg"] - psi + 90.0 == pytest.approx(
                run["start_theta_deg"], abs=1e-9)
        finals = [r["final_pose"]["theta_deg"] for r in d["runs"]]
        assert d["spread_deg"] == pytest.approx(max(finals) - min(finals))
    assert f13["wiggle"] is None and f14["wiggle"]["amplitude_mm"] > 0
    assert max(abs(t) for t in f14["final_theta_deg"]) < 1.0
    assert f14["spread_deg"] < 1.0 < f13["spread_deg"]
    assert f14["spread_deg"] < f13["spread_deg"] / 5
    # Without wiggling each part stops inside the rest interval of eq. (17) (Fig. 11, the
    # same part, tool and μ_c): in the world θ = ϑ − ϑ_f, since ω = 0.
    lo, hi = data["11"]["interval_deg"]
    tf = data["11"]["theta_f_deg"]
    for t in f13["final_theta_deg"]:
        assert lo - tf - 0.5 <= t <= hi - tf + 0.5


def _brute_lines(theta, alpha, n, m, mu, grid=401):
    """u and v (Fig. 11) by brute force: contact forces a(n_M + s μ t_M) and b(n_N + w μ t_N)
    over a grid of s, w in [-1, 1] with a, b >= 0 and F_M + F_N = ŷ; the range of the moment
    M × F_M + N × F_N (= the CoM's x at rest)."""
    nm = np.array([-math.sin(theta), math.cos(theta)])
    nn = np.array([math.sin(theta + alpha), -math.cos(theta + alpha)])
    tm, tn = np.array([-nm[1], nm[0]]), np.array([-nn[1], nn[0]])
    s = np.linspace(-1, 1, grid)
    dm = nm[None, :] + mu * s[:, None] * tm[None, :]
    dn = nn[None, :] + mu * s[:, None] * tn[None, :]
    d1, d2 = dm[:, None, :], dn[None, :, :]
    det = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
    a = (0 * d2[..., 1] - 1 * d2[..., 0]) / det
    b = (d1[..., 0] * 1 - d1[..., 1] * 0) / det
    mom = a * (m[0] * d1[..., 1] - m[1] * d1[..., 0]) + b * (n[0] * d2[..., 1] - n[1] * d2[..., 0])
    ok = (a >= 0) & (b >= 0)
    vals = list(mom[ok])
    # One finger alone carries ŷ where ŷ lies inside its cone: the moment is its x.
    for p, nrm in ((m, nm), (n, nn)):
        if nrm[1] > 0 and abs(nrm[0]) <= mu * nrm[1] + 1e-12 or \
                math.atan2(abs(nrm[0]), nrm[1]) <= math.atan(mu):
            vals.append(p[0])
    return min(vals), max(vals)


def test_fig11_lines_u_v_by_brute_force(figures):
    _, data = figures
    d = data["11"]
    alpha = math.radians(d["alpha_deg"])
    n, m = np.array(d["finger_n_mm"]), np.array(d["finger_m_mm"])
    mu = d["mu_contact"]
    assert mu == 0.3
    th = np.radians(d["theta_deg"])
    for k in range(0, len(th), 20):
        u, v = _brute_lines(th[k], alpha, n, m, mu)
        assert d["u_mm"][k] == pytest.approx(u, abs=0.05)
        assert d["v_mm"][k] == pytest.approx(v, abs=0.05)
    # The CoM's x is eq. (12) again; the rest interval holds ϑ_f and ends where the CoM
    # crosses u or v (brute force, to the grid's accuracy).
    com = np.array(d["com_part_mm"])
    lo, hi = np.radians(d["interval_deg"])
    assert lo < math.radians(d["theta_f_deg"]) < hi
    for end in (lo, hi):
        c = np.array(independent_com_x(end, alpha, com, n, m))
        u, v = _brute_lines(end, alpha, n, m, mu)
        assert min(abs(c - u), abs(v - c)) < 0.05
    # In the middle of the interval the CoM lies strictly between u and v.
    mid = 0.5 * (lo + hi)
    u, v = _brute_lines(mid, alpha, n, m, mu)
    assert u < independent_com_x(mid, alpha, com, n, m) < v
    sh = d["shown"]
    assert sh["theta_deg"] == pytest.approx(d["interval_deg"][1])
    assert sh["com_mm"][0] == pytest.approx(sh["v_mm"], abs=1e-6) or \
        sh["com_mm"][0] == pytest.approx(sh["u_mm"], abs=1e-6)


def independent_com_x(theta, alpha, com, n, m):
    """ᴳT_x at ϑ from the facet lines' intersection (as tests/_independent.py does for y)."""
    um = np.array([math.cos(theta), math.sin(theta)])
    un = np.array([math.cos(theta + alpha), math.sin(theta + alpha)])
    s, _ = np.linalg.solve(np.column_stack([um, -un]), m - n)
    c = m - s * um
    return float(c[0] + com[0] * um[0] - com[1] * um[1])


def test_fig4b_analytic_cells_are_eqs_2_7(figures):
    """Fig. 4b's analytic tier, start by start, is eqs. (2)-(7) at the figure's tool (point
    fingers: the real vertex is the effective one); the tool's γ is eq. (16)'s, as Fig. 8's."""
    from pushplan.io import load_part
    from pushplan.mechanics.stage2 import capture_region
    from pushplan.tool import Tool
    from tests.conftest import EXAMPLES

    _, data = figures
    d = data["4b"]
    assert d["finger_radius_mm"] == 0.0 and d["mu_contact"] == 0.0
    assert d["gamma_deg"] == pytest.approx(data["8"]["gamma_deg"], abs=1e-9)
    part = load_part(EXAMPLES / "parts" / d["part"])
    reg = capture_region(part.corner(d["corner_index"]),
                         Tool(tuple(d["finger_n_mm"]), tuple(d["finger_m_mm"])), 0.0)
    vx, th = np.meshgrid(d["vertex_x_mm"], np.radians(d["theta_deg"]))
    analytic = np.asarray(d["tiers"]["analytic"])
    assert analytic.shape == vx.shape and analytic.any()
    assert np.array_equal(analytic, reg.contains(vx, th))
    assert {k: int(np.sum(v)) for k, v in d["tiers"].items()} == d["counts"]
    # The guaranteed tier lies in the simulated one (docs/capture.md).
    sim, gua = np.asarray(d["tiers"]["simulated"]), np.asarray(d["tiers"]["guaranteed"])
    assert not np.any(gua & ~sim)


def test_fig4b_starts_are_where_both_fingers_meet_the_facets(figures):
    """The Figs. 13/14 starts of Fig. 4b: the vertex at which N and M lie on the facet lines
    together (eq. 10), solved here as two line equations, at the paper's six orientations."""
    _, data = figures
    d = data["4b"]
    alpha = math.radians(d["alpha_deg"])
    n, m = np.asarray(d["finger_n_mm"]), np.asarray(d["finger_m_mm"])
    starts = d["starts"]
    assert [t for _, t in starts["Fig. 13"]] == pytest.approx([20.0, 44.0, 81.0])
    assert [t for _, t in starts["Fig. 14"]] == pytest.approx([23.0, 67.0, 87.0])
    for cx, deg in starts["Fig. 13"] + starts["Fig. 14"]:
        th = math.radians(deg)
        nm = np.array([-math.sin(th), math.cos(th)])  # normals of the M and N facet lines
        nn = np.array([math.sin(th + alpha), -math.cos(th + alpha)])
        c = np.linalg.solve(np.array([nm, nn]), [nm @ m, nn @ n])
        assert cx == pytest.approx(float(c[0]), abs=1e-9)


def test_fig4b_band_lies_in_the_simulated_cells(figures):
    """The plan of Fig. 4b rests on the simulated tier (the guaranteed one holds none of it)
    and its band lies between captured grid starts: at every ϑ of the band, on both grid rows
    around it, every grid start from the one left of the band to the one right of it is
    simulated."""
    _, data = figures
    d = data["4b"]
    plan = d["plan"]
    assert plan["status"] == "ok" and plan["capture"] == "simulated"
    assert plan["tier_scales"]["simulated"] >= 1.0 > plan["tier_scales"]["guaranteed"]
    assert plan["scale"] == plan["tier_scales"]["simulated"]
    vx, th = np.asarray(d["vertex_x_mm"]), np.asarray(d["theta_deg"])
    sim = np.asarray(d["tiers"]["simulated"])
    bx, by = np.asarray(d["band"]["vertex_x_mm"]), np.asarray(d["band"]["theta_deg"])
    assert by.max() - by.min() == pytest.approx(2 * plan["uncertainty"][2], abs=1e-9)
    for t in np.unique(np.round(by, 9)):
        xs = bx[np.isclose(by, t, atol=1e-9)]
        lo = np.searchsorted(vx, xs.min(), side="right") - 1
        hi = np.searchsorted(vx, xs.max(), side="left")
        i = np.searchsorted(th, t, side="right") - 1
        for row in {i, min(i + 1, len(th) - 1)} if not np.isclose(th[i], t) else {i}:
            assert sim[row, lo:hi + 1].all(), (t, row)


def test_fig4b_reads_its_capture_set_from_the_cache(figures):
    """A second drawing of Fig. 4b takes the set the command stored (PUSHPLAN_CACHE)."""
    from pushplan.figures import figure_4b
    from pushplan.sim.capture import CaptureCache

    cache = CaptureCache()
    fig = figure_4b(cache=cache)
    assert (cache.hits, cache.misses) == (1, 0)
    assert fig.data["tiers"] == figures[1]["4b"]["tiers"]
