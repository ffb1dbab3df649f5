"""The own quasi-static simulator against the paper's analysis.

(a) Frictionless fingers: the final orientation is the analytic ϑ_f of eqs. (13)-(15) for
    every pressure distribution (the paper's claim that it does not depend on it).
(b) Finger friction μ_c = 0.3: every final orientation lies in the rest interval of
    eq. (17); with wiggling they gather at ϑ_f (§II-C, Fig. 12).
(c) The push distance needed differs between parts and pressure distributions, and a
    settled part pushed further keeps its orientation.
"""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from pushplan import Corner, Tool, analyze_stage3, best_tool_rotation
from pushplan.geometry import Pose
from pushplan.mechanics.friction import friction_ambiguity
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N
from pushplan.sim.corner_scene import corner_scene, random_corner_setups
from pushplan.sim.pressure import PRESSURE_KINDS
from pushplan.sim.quasistatic import SimSettings, simulate_push, simulate_pushes
from pushplan.sim.scene import PushOutcome, PushScene, Wiggle

TOL = math.radians(0.2)
ROW5 = Corner(math.radians(90.0), (39.6, 30.2))  # Table I, row 5
TOOL5 = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M, math.radians(14.8))


def _table1(row: object) -> tuple[Corner, Tool]:
    corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))  # type: ignore
    tool = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
    return corner, tool.with_rotation(best_tool_rotation(corner, tool).gamma)


def _starts(lo: float, hi: float) -> tuple[float, float]:
    return lo + 0.12 * (hi - lo), lo + 0.88 * (hi - lo)


def _thetas(outcomes: list[PushOutcome]) -> np.ndarray:
    return np.array([o.final_pose.theta for o in outcomes])


def test_frictionless_table1_every_pressure() -> None:
    scenes, expected = [], []
    for row in TABLE_I:
        corner, tool = _table1(row)
        s3 = analyze_stage3(corner, tool)
        assert s3.stable
        for kind in PRESSURE_KINDS:
            for th0 in _starts(*s3.domain):
                scenes.append(corner_scene(corner, tool, th0, push_distance=1200.0,
                                           pressure=kind, seed=row.row))  # type: ignore
                expected.append(s3.theta_f)
    out = simulate_pushes(scenes, record=False)
    assert all(o.success for o in out)
    err = np.abs(_thetas(out) - np.array(expected))
    assert err.max() < TOL, math.degrees(err.max())


def test_frictionless_random_corners() -> None:
    scenes, expected = [], []
    for corner, tool in random_corner_setups(np.random.default_rng(7), 8):
        s3 = analyze_stage3(corner, tool)
        for kind in PRESSURE_KINDS:
            for th0 in _starts(*s3.domain):
                scenes.append(corner_scene(corner, tool, th0, push_distance=1500.0,
                                           pressure=kind, seed=len(expected)))
                expected.append(s3.theta_f)
    out = simulate_pushes(scenes, record=False)
    assert all(o.success for o in out)
    assert np.abs(_thetas(out) - np.array(expected)).max() < TOL


def test_round_fingers_follow_the_offset_corner() -> None:
    # A disc of radius r on a straight facet acts as a point on the facet moved outwards by
    # r: the effective vertex is C' = (−r cot(α/2), −r) in P, so that the CoM is at
    # (η + r cot(α/2), ξ + r) from it (derived in docs/simulator.md).
    r = 2.0
    a = ROW5.alpha
    eff = Corner(a, (ROW5.eta + r / math.tan(a / 2), ROW5.xi + r))
    s3 = analyze_stage3(eff, TOOL5)
    sc = corner_scene(ROW5, TOOL5, math.radians(35.0), push_distance=600.0,
                      finger_radius=r)
    out = simulate_push(sc)
    assert out.success
    assert abs(out.final_pose.theta - s3.theta_f) < math.radians(0.05)
    # ...and not the point-finger value (the radius matters).
    assert abs(s3.theta_f - analyze_stage3(ROW5, TOOL5).theta_f) > math.radians(0.3)


def test_friction_rests_inside_the_ambiguity_interval() -> None:
    mu = 0.3
    amb = friction_ambiguity(ROW5, TOOL5, mu)
    lo_d, hi_d = amb.domain
    starts = np.linspace(lo_d + math.radians(2), hi_d - math.radians(2), 14)
    scenes = [corner_scene(ROW5, TOOL5, float(t), push_distance=250.0, mu_contact=mu)
              for t in starts]
    out = simulate_pushes(scenes, record=False)
    assert all(o.success for o in out)
    th = _thetas(out)
    lo, hi = amb.interval
    assert np.all((th >= lo - 1e-9) & (th <= hi + 1e-9))
    # They spread widely: parts that turn into the interval stop near its ends.
    assert np.ptp(th) > 0.8 * amb.width
    assert th.min() - lo < math.radians(0.5) and hi - th.max() < math.radians(0.5)


def test_wiggling_removes_the_ambiguity() -> None:
    mu = 0.3
    lo_d, hi_d = friction_ambiguity(ROW5, TOOL5, mu).domain
    starts = np.linspace(lo_d + math.radians(3), hi_d - math.radians(3), 4)
    wiggle = Wiggle(amplitude=2.0, frequency=1.0)  # 12.6 mm/s vertical at 10 mm/s push
    scenes = [corner_scene(ROW5, TOOL5, float(t), push_distance=350.0, mu_contact=mu,
                           wiggle=wiggle) for t in starts]
    out = simulate_pushes(scenes, record=False)
    assert all(o.success for o in out)
    assert all(math.isfinite(o.settle_distance) for o in out)
    th = _thetas(out)
    assert np.ptp(th) < math.radians(0.5)
    assert abs(th.mean() - analyze_stage3(ROW5, TOOL5).theta_f) < math.radians(0.2)


def test_settle_distance_depends_on_part_and_pressure() -> None:
    scenes = []
    for row in (TABLE_I[1], TABLE_I[2]):  # rows 2 and 3: α = 60°
        corner, tool = _table1(row)
        lo, hi = analyze_stage3(corner, tool).domain
        scenes.append(corner_scene(corner, tool, lo + 0.2 * (hi - lo), push_distance=1500.0))
    s3 = analyze_stage3(ROW5, TOOL5)
    th0 = s3.domain[0] + 0.2 * (s3.domain[1] - s3.domain[0])
    for kind in ("com", "points"):
        scenes.append(corner_scene(ROW5, TOOL5, th0, push_distance=1500.0, pressure=kind))
    d = np.array([o.settle_distance for o in simulate_pushes(scenes, record=False)])
    assert np.all(np.isfinite(d))
    assert d[1] > 2.0 * d[0]  # row 3 needs far longer than row 2
    assert d[3] > 3.0 * d[2]  # three feet far longer than a load at the CoM


@pytest.mark.parametrize("kind,mu", [("uniform", 0.0), ("points", 0.0), ("random", 0.3)])
def test_pushing_on_keeps_the_orientation(kind: str, mu: float) -> None:
    sc = corner_scene(ROW5, TOOL5, math.radians(30.0), push_distance=1200.0, pressure=kind,
                      mu_contact=mu)
    first = simulate_push(sc, record=False)
    assert first.success and math.isfinite(first.settle_distance)
    # Continue from where it ended: the tool advanced by the push distance.
    g = sc.tool_start
    adv = g.apply([0.0, sc.push_distance])
    again = replace(sc, part_pose=first.final_pose,
                    tool_start=Pose(float(adv[0]), float(adv[1]), g.theta),
                    push_distance=300.0)
    second = simulate_push(again, record=False)
    assert abs(second.final_pose.theta - first.final_pose.theta) < math.radians(0.1)
    # Pushed exactly the settle distance, the part is within 0.1° of its final orientation.
    short = simulate_push(replace(sc, push_distance=first.settle_distance), record=False)
    assert abs(short.final_pose.theta - first.final_pose.theta) < math.radians(0.1)


def _point_polygon_distance(p: np.ndarray, poly: np.ndarray) -> float:
    """Signed distance of p from a polygon, by brute force over its edges (negative
    inside, by the crossing rule)."""
    best = math.inf
    inside = False
    for a, b in zip(poly, np.roll(poly, -1, axis=0), strict=True):
        e = b - a
        t = min(max(float(np.dot(p - a, e) / np.dot(e, e)), 0.0), 1.0)
        best = min(best, float(np.hypot(*(p - a - t * e))))
        if (a[1] > p[1]) != (b[1] > p[1]):
            if p[0] < a[0] + (p[1] - a[1]) * e[0] / e[1]:
                inside = not inside
    return -best if inside else best


def test_trajectory_never_penetrates_and_part_waits_for_contact() -> None:
    sc = corner_scene(ROW5, TOOL5, math.radians(75.0), push_distance=200.0,
                      vertex_x=2.0, clearance=12.0)
    out = simulate_push(sc)
    poly = np.asarray(sc.outline)
    size = max(float(np.hypot(*(v - np.asarray(sc.com)))) for v in poly)
    first_contact = next(i for i, m in enumerate(out.contact_modes) if m != "N:none,M:none")
    assert first_contact > 0
    for i, (s, p) in enumerate(zip(out.travel, out.poses, strict=True)):
        pose = Pose(*p)
        fingers = pose.inverse_apply(sc.fingers_world(s))
        for f in fingers:
            assert _point_polygon_distance(f, poly) > -1e-5 * size
        if i < first_contact:
            assert p == out.poses[0]  # stage 1: nothing touches, nothing moves
    # Stage 2 comes before stage 3 with this lateral offset: one finger first.
    assert out.contact_modes[first_contact].count("none") == 1
    assert out.contact_modes[-1] == "N:slide,M:slide"


def test_vectorised_equals_per_push() -> None:
    scenes = [corner_scene(ROW5, TOOL5, math.radians(t), push_distance=200.0,
                           pressure=k, mu_contact=mu)
              for t, k, mu in ((25, "uniform", 0.0), (60, "com", 0.3), (80, "points", 0.1),
                               (40, "random", 0.0))]
    batch = simulate_pushes(scenes, record=False)
    for sc, b in zip(scenes, batch, strict=True):
        one = simulate_push(sc, record=False)
        assert one.final_pose.theta == pytest.approx(b.final_pose.theta, abs=1e-9)
        assert one.final_pose.x == pytest.approx(b.final_pose.x, abs=1e-7)
        assert one.success == b.success


def test_outcome_round_trip_and_world_frame() -> None:
    # A tool turned and moved in the world: the final orientation is γ_world + ϑ_f.
    pose = Pose(100.0, -50.0, 0.7)
    sc = corner_scene(ROW5, TOOL5, math.radians(40.0), push_distance=400.0, tool_pose=pose)
    out = simulate_push(sc)
    assert out.engine == "quasistatic" and out.success
    assert out.final_pose.theta == pytest.approx(0.7 + analyze_stage3(ROW5, TOOL5).theta_f,
                                                 abs=TOL)
    back = PushOutcome.from_dict(json.loads(json.dumps(out.to_dict())))
    assert back == out
    scene_back = PushScene.from_dict(json.loads(json.dumps(sc.to_dict())))
    assert scene_back == sc
    settings = SimSettings(max_rotation_step=0.01)
    assert SimSettings.from_dict(json.loads(json.dumps(settings.to_dict()))) == settings


def test_figures_13_14_and_animation(tmp_path: object) -> None:
    from pushplan.plotting import animate_push, plot_fig13_14, save_figure

    s1 = [corner_scene(ROW5, TOOL5, math.radians(t), push_distance=150.0, mu_contact=0.3)
          for t in (20.0, 44.0, 81.0)]
    s2 = [replace(s, wiggle=Wiggle(2.0, 1.0)) for s in s1]
    o1, o2 = simulate_pushes(s1), simulate_pushes(s2)
    fig = plot_fig13_14((s1, o1), (s2, o2))
    # The figures' point (§IV): with finger friction the three starts rest at different
    # orientations (Fig. 13); wiggled, they end in one pose (Fig. 14). Read back from the
    # drawing: the dashed start outlines differ in both panels; the solid end outlines are
    # apart in the first and coincide in the second.
    spread = []
    for ax in fig.axes:
        starts = [np.c_[ln.get_xdata(), ln.get_ydata()] for ln in ax.lines
                  if ln.get_linestyle() == "--"]
        ends = [np.c_[ln.get_xdata(), ln.get_ydata()] for ln in ax.lines
                if ln.get_linestyle() == "-" and len(ln.get_xdata()) == len(starts[0])]
        assert len(starts) == len(ends) == 3
        assert min(np.abs(a - b).max() for a, b in ((starts[0], starts[1]),
                                                    (starts[1], starts[2]))) > 5.0
        spread.append(max(np.abs(e - ends[0]).max() for e in ends[1:]))
    assert spread[0] > 5.0 and spread[1] < 0.5
    path = tmp_path / "fig13_14.png"  # type: ignore[operator]
    save_figure(fig, path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    gif = tmp_path / "push.gif"  # type: ignore[operator]
    animate_push(s1[0], o1[0], gif, frames=8)
    assert gif.read_bytes()[:6] in (b"GIF89a", b"GIF87a")


def test_window_integral_matches_the_trapezoid_sum():
    """The period-averaged orientation of a wiggled push integrates θ over travel by
    trapezoids up to each sample; the bisection lookup must give the integral a direct
    sum gives (brute force: every trapezoid up to ``at`` added, the last one cut at it),
    for travel with plateaus (the padded end of a record) and ``at`` before the first
    sample (0)."""
    from pushplan.sim.quasistatic import _window_integral

    rng = np.random.default_rng(1)
    m, n, k = 5, 120, 40
    ss = np.sort(rng.uniform(0, 50, (m, n)), axis=1)
    ss[:, -10:] = ss[:, -11:-10]
    tv = rng.normal(size=(m, n))
    seg = 0.5 * (tv[:, 1:] + tv[:, :-1]) * np.diff(ss, axis=1)
    cum = np.concatenate([np.zeros((m, 1)), np.cumsum(seg, axis=1)], axis=1)
    at = np.concatenate([rng.uniform(ss[:, :1], ss[:, -1:], (m, k - 2)), ss[:, -1:],
                         np.full((m, 1), -1.0)], axis=1)
    got = _window_integral(ss, tv, cum, at)
    for i in range(m):
        for q in range(k):
            a = at[i, q]
            total = 0.0
            for t in range(n - 1):
                s0, s1 = ss[i, t], ss[i, t + 1]
                if a <= s0 or s1 <= s0:
                    continue
                e = min(a, s1)
                te = tv[i, t] + (e - s0) / (s1 - s0) * (tv[i, t + 1] - tv[i, t])
                total += 0.5 * (tv[i, t] + te) * (e - s0)
            assert got[i, q] == pytest.approx(total, abs=1e-9)


def test_settle_distance_of_a_push_ignores_the_other_pushes_records() -> None:
    """The settle distances of a batch whose records are padded to its longest push (NaN
    past each push's samples), computed in groups of similar length, are those of each push
    computed on its own samples alone (brute force, one push at a time), with and without
    the wiggle's averaging window."""
    from pushplan.sim._qs_outcome import _settle, _settle_grouped

    rng = np.random.default_rng(4)
    m, n, tol = 40, 700, math.radians(0.1)
    count = rng.integers(2, 120, m)
    count[[3, 17]] = (700, 300)
    rec_s = np.full((m, n), np.nan)
    rec_th = np.full((m, n), np.nan)
    for i in range(m):
        s = np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 2.0, count[i] - 1))])
        rec_s[i, : count[i]] = s
        # A turn that decays and stops (settled) or goes on to the end (not settled).
        rate = 0.0 if i % 3 else 1e-3
        rec_th[i, : count[i]] = 0.8 * np.exp(-s / 3.0) + rate * s
    size = rng.uniform(50.0, 100.0, m)
    window = np.where(np.arange(m) % 4 == 0, 5.0, 0.0)
    got = _settle_grouped(rec_s, rec_th, count, size, window, tol)
    for i in range(m):
        k = max(int(count[i]), 2)
        one = _settle(rec_s[i:i + 1, :k], rec_th[i:i + 1, :k], count[i:i + 1], size[i:i + 1],
                      window[i:i + 1], tol)
        assert np.array_equal(got[i:i + 1], one, equal_nan=True)
    assert np.isfinite(got).sum() >= 10 and np.isnan(got).sum() >= 5


@pytest.mark.parametrize(("field", "value"), [("push_distance", -1.0),
                                              ("push_distance", math.inf),
                                              ("speed", 0.0), ("mu_support", 0.0),
                                              ("mu_contact", -0.1), ("finger_radius", math.nan)])
def test_a_bad_scene_is_named_by_its_index_and_field(field: str, value: float) -> None:
    from pushplan.errors import InputError

    good = corner_scene(ROW5, TOOL5, math.radians(40.0), push_distance=100.0)
    scenes = [good, good, replace(good, **{field: value}), replace(good, **{field: value})]
    with pytest.raises(InputError) as err:
        simulate_pushes(scenes, record=False)
    assert err.value.field == f"scenes[2].{field}"
