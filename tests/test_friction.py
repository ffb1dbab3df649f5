"""The friction ambiguity of the rest orientation (Balorda & Bajd 1994, eq. 17, Fig. 11).

The rest interval is checked against a brute-force static-equilibrium test written here
from scratch: for sampled ϑ, a linear program asks whether contact forces inside both
friction cones (written as half-planes, not as cone edges) balance the support friction of
a pure translation along y_G through the CoM, force and moment about the CoM.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.optimize import linprog

from pushplan import Corner, Tool, analyze_stage3, best_tool_rotation
from pushplan.errors import InputError
from pushplan.mechanics.friction import (
    AmbiguityStatus,
    FrictionAmbiguity,
    friction_ambiguity,
    rest_lines,
)
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N

ROW5 = Corner(math.radians(90.0), (39.6, 30.2))  # Table I, row 5 (Fig. 14)
TOOL5 = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M, math.radians(14.8))  # Table I, row 5: γ


def _geometry(theta: float, corner: Corner, tool: Tool) -> tuple[np.ndarray, ...]:
    """Contact points, inward normals and the CoM in G, from the part frame directly."""
    a = corner.alpha
    n, m = tool.n, tool.m
    d = m - n
    # Eq. (10)-(11): the vertex C where both facets pass through the fingers.
    k = (d[1] * math.cos(theta) - d[0] * math.sin(theta)) / math.sin(a)
    c = n + k * np.array([math.cos(theta + a), math.sin(theta + a)])
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    t = c + rot @ np.asarray(corner.com)
    # Inward normals: y_P for the M facet; the N facet's direction turned clockwise.
    e_n = np.array([math.cos(theta + a), math.sin(theta + a)])
    n_m = rot @ np.array([0.0, 1.0])
    n_n = np.array([e_n[1], -e_n[0]])
    return m, n_m, n, n_n, t


def _can_rest_lp(theta: float, corner: Corner, tool: Tool, mu: float) -> bool:
    """Static equilibrium by linear programming: F_M, F_N inside their cones,
    F_M + F_N = (0, 1) (the support friction −μ_s m g ŷ reversed), zero moment about T."""
    pm, n_m, pn, n_n, t = _geometry(theta, corner, tool)
    rm, rn = pm - t, pn - t
    a_eq = np.array([
        [1.0, 0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0, 1.0],
        [-rm[1], rm[0], -rn[1], rn[0]],  # (p − T) × F
    ])
    b_eq = np.array([0.0, 1.0, 0.0])
    rows = []
    for j, nn in ((0, n_m), (2, n_n)):
        tt = np.array([-nn[1], nn[0]])
        for sgn in (1.0, -1.0):
            row = np.zeros(4)
            row[j: j + 2] = sgn * tt - mu * nn  # ±t·F − μ n·F <= 0
            rows.append(row)
        row = np.zeros(4)
        row[j: j + 2] = -nn  # n·F >= 0
        rows.append(row)
    res = linprog(np.zeros(4), A_ub=np.array(rows), b_ub=np.zeros(len(rows)), A_eq=a_eq,
                  b_eq=b_eq, bounds=[(None, None)] * 4, method="highs")
    return bool(res.status == 0)


def test_interval_matches_brute_force_equilibrium() -> None:
    mu = 0.3
    r = friction_ambiguity(ROW5, TOOL5, mu)
    assert r.status is AmbiguityStatus.OK
    lo, hi = r.interval
    grid = np.linspace(r.domain[0] + 1e-6, r.domain[1] - 1e-6, 400)
    margin = math.radians(0.05)
    checked = 0
    for th in grid:
        if abs(th - lo) < margin or abs(th - hi) < margin:
            continue  # a thin band around the two ends
        feasible = _can_rest_lp(float(th), ROW5, TOOL5, mu)
        inside = any(a - 1e-12 <= th <= b + 1e-12 for a, b in r.rest_set)
        assert feasible == inside, math.degrees(th)
        checked += 1
    assert checked > 380
    # The interval's ends are where rest stops being possible, to within 0.01°.
    d = math.radians(0.01)
    assert _can_rest_lp(lo + d, ROW5, TOOL5, mu) and not _can_rest_lp(lo - d, ROW5, TOOL5, mu)
    assert _can_rest_lp(hi - d, ROW5, TOOL5, mu) and not _can_rest_lp(hi + d, ROW5, TOOL5, mu)


@pytest.mark.parametrize("row", TABLE_I, ids=lambda r: f"row{r.row}")
def test_table1_intervals_match_brute_force(row: object) -> None:
    corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))  # type: ignore
    tool = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
    tool = tool.with_rotation(best_tool_rotation(corner, tool).gamma)
    r = friction_ambiguity(corner, tool, 0.2)
    assert r.status is AmbiguityStatus.OK
    lo, hi = r.interval
    assert lo <= r.theta_f <= hi
    d = math.radians(0.02)
    for th in (lo + d, (lo + r.theta_f) / 2, (hi + r.theta_f) / 2, hi - d):
        assert _can_rest_lp(th, corner, tool, 0.2)
    if not r.clipped[0] and lo - d > r.domain[0]:
        assert not _can_rest_lp(lo - d, corner, tool, 0.2)
    if not r.clipped[1] and hi + d < r.domain[1]:
        assert not _can_rest_lp(hi + d, corner, tool, 0.2)


def test_lines_u_v_pass_through_crossings_of_like_cone_edges() -> None:
    # Fig. 11: u and v are the lines along the push through the crossing points of the
    # two cones' left edges and of their right edges.
    mu = 0.3
    for th_deg in (40.0, 52.0, 65.0):
        th = math.radians(th_deg)
        pm, n_m, pn, n_n, _ = _geometry(th, ROW5, TOOL5)
        xs = []
        for sgn in (1.0, -1.0):
            dm = n_m + sgn * mu * np.array([-n_m[1], n_m[0]])
            dn = n_n + sgn * mu * np.array([-n_n[1], n_n[0]])
            s = np.linalg.solve(np.column_stack([dm, -dn]), pn - pm)
            xs.append(float((pm + s[0] * dm)[0]))
        u, v = rest_lines(th, ROW5.alpha, TOOL5.n, TOOL5.m, mu)
        assert sorted(xs) == pytest.approx([float(u), float(v)], abs=1e-9)


def test_frictionless_limit_is_theta_f() -> None:
    r = friction_ambiguity(ROW5, TOOL5, 0.0)
    s3 = analyze_stage3(ROW5, TOOL5)
    assert r.interval == (s3.theta_f, s3.theta_f)
    assert r.width == 0.0
    # Both lines pass through the ICR, which lies on the vertical through T at ϑ_f.
    u, v = rest_lines(s3.theta_f, ROW5.alpha, TOOL5.n, TOOL5.m, 0.0)
    assert float(u) == pytest.approx(float(v), abs=1e-9)
    assert float(u) == pytest.approx(s3.com[0], abs=1e-9)


def test_width_grows_with_friction() -> None:
    widths = [friction_ambiguity(ROW5, TOOL5, mu).width for mu in (0.05, 0.1, 0.2, 0.3, 0.5)]
    assert all(b > a for a, b in zip(widths, widths[1:], strict=False))
    assert widths[0] > 0


def test_json_round_trip() -> None:
    r = friction_ambiguity(ROW5, TOOL5, 0.3)
    back = FrictionAmbiguity.from_dict(json.loads(json.dumps(r.to_dict())))
    assert back == r


def test_bad_friction_is_rejected() -> None:
    with pytest.raises(InputError, match="mu_contact"):
        friction_ambiguity(ROW5, TOOL5, -0.1)
    with pytest.raises(InputError, match="mu_contact"):
        friction_ambiguity(ROW5, TOOL5, float("nan"))


def test_fig11_plot(tmp_path: object) -> None:
    from pushplan.plotting import save_figure

    r = friction_ambiguity(ROW5, TOOL5, 0.3)
    fig = r.plot()
    # What Fig. 11 shows, read back from the drawing: at each finger a dashed contact normal
    # perpendicular to its facet and two cone edges at ±atan(μ_c) from it (Coulomb).
    ax = fig.axes[0]
    th = r.interval[1]
    segments = [ln for ln in ax.lines if len(ln.get_xdata()) == 2]
    for p, facet in ((r.finger_m, th), (r.finger_n, th + r.alpha)):
        mine = [ln for ln in segments
                if np.allclose([ln.get_xdata()[0], ln.get_ydata()[0]], p, atol=1e-9)]
        direction = {ln: math.atan2(ln.get_ydata()[1] - ln.get_ydata()[0],
                                    ln.get_xdata()[1] - ln.get_xdata()[0]) for ln in mine}
        normal = [a for ln, a in direction.items() if ln.get_linestyle() == "--"]
        edges = sorted(a for ln, a in direction.items() if ln.get_linestyle() == "-")
        assert len(normal) == 1 and len(edges) == 2
        assert math.cos(normal[0] - facet) == pytest.approx(0.0, abs=1e-12)
        off = sorted(math.remainder(a - normal[0], 2 * math.pi) for a in edges)
        assert off == pytest.approx([-math.atan(0.3), math.atan(0.3)], abs=1e-12)
    out = tmp_path / "fig11.png"  # type: ignore[operator]
    save_figure(fig, out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
