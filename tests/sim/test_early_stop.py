"""``simulate_batch(stop_early=True)`` against the full-length push as the reference.

A push stopped early must end as the push run to its full distance does: the same
``success`` for every start, the same final orientation where it succeeds, and a settle
distance inside the band that the difference of the two final orientations allows around
the reference's own (recomputed here from the reference trajectory).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from pushplan import Corner, Tool, best_tool_rotation
from pushplan.geometry import Pose
from pushplan.reference import TABLE_I_FINGER_M, TABLE_I_FINGER_N
from pushplan.sim.corner_scene import corner_scene
from pushplan.sim.quasistatic import STOP_REASONS, SimSettings, simulate_batch, simulate_pushes
from pushplan.sim.scene import PushScene

SETTINGS = SimSettings(max_steps=3000)
TOL = SETTINGS.settle_tolerance
CORNERS = (Corner(math.radians(90.0), (39.6, 30.2)),  # Table I, row 5
           Corner(math.radians(60.0), (63.9, 30.1)))  # Table I, row 2


def _grid(corner: Corner, mu_c: float, seed: int, count: int) -> list[PushScene]:
    tool = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
    tool = tool.with_rotation(best_tool_rotation(corner, tool).gamma)
    rng = np.random.default_rng(seed)
    th0 = np.radians(rng.uniform(-15.0, 105.0, count))
    vx = rng.uniform(-45.0, 45.0, count)
    return [corner_scene(corner, tool, float(t), push_distance=200.0, vertex_x=float(x),
                         mu_contact=mu_c) for t, x in zip(th0, vx, strict=True)]


def _settle_at(travel: np.ndarray, theta: np.ndarray, theta_end: float, tol: float) -> float:
    """The travel after which |θ − θ_end| stays within ``tol`` (linear inside the step
    where it last left the band): an independent reading of a trajectory."""
    dev = np.abs(theta - theta_end)
    out = np.flatnonzero(dev > tol)
    if out.size == 0:
        return 0.0
    j = int(out[-1])
    if j + 1 >= dev.size:
        return math.nan
    f = (dev[j] - tol) / (dev[j] - dev[j + 1])
    return float(travel[j] + f * (travel[j + 1] - travel[j]))


@pytest.fixture(scope="module")
def runs() -> tuple[list[PushScene], object, object]:
    scenes = [s for k, corner in enumerate(CORNERS) for mu in (0.0, 0.3)
              for s in _grid(corner, mu, seed=10 * k + int(10 * mu), count=9)]
    full = simulate_batch(scenes, SETTINGS, record=True)
    early = simulate_batch(scenes, SETTINGS, record=True, stop_early=True)
    return scenes, full, early


def test_same_success_and_final_orientation(runs: tuple) -> None:  # type: ignore[type-arg]
    scenes, full, early = runs
    ok = full.stopped == 0  # the reference reached its push distance
    assert ok.sum() >= len(scenes) - 1
    np.testing.assert_array_equal(early.success[ok], full.success[ok])
    reasons = [STOP_REASONS[k] for k in early.stopped]
    # The grid holds both kinds of stop, and a stopped push takes fewer steps.
    assert reasons.count("settled") >= 5 and reasons.count("escaped") >= 5
    stopped = early.stopped > 0
    assert np.all(early.steps[stopped] <= full.steps[stopped])
    assert early.steps.sum() < full.steps.sum()
    win = ok & full.success
    assert win.sum() >= 10
    dth = np.abs(early.final_pose[win, 2] - full.final_pose[win, 2])
    assert np.degrees(dth.max()) < 0.1
    # A settled part was carried on with the tool: its place is the reference's too.
    dxy = np.hypot(*(early.final_pose[win, :2] - full.final_pose[win, :2]).T)
    size = np.array([np.max(np.hypot(*(np.asarray(s.outline) - s.com).T)) for s in scenes])
    assert np.all(dxy < 1e-3 * size[win])
    # Every record ends at the push distance.
    for i, s in enumerate(scenes):
        if ok[i]:
            assert early.travel[i][-1] == pytest.approx(s.push_distance)


def test_settle_distance_inside_the_tolerance_band(runs: tuple) -> None:  # type: ignore[type-arg]
    scenes, full, early = runs
    rows = np.flatnonzero((full.stopped == 0) & (early.stopped == 1))
    assert rows.size >= 5
    for i in rows:
        th_ref = full.theta[i]
        th_f = float(th_ref[-1])
        delta = abs(float(early.final_pose[i, 2]) - th_f)
        assert delta < TAIL_BOUND
        lo = _settle_at(full.travel[i], th_ref, th_f, TOL + delta)
        hi = _settle_at(full.travel[i], th_ref, th_f, TOL - delta)
        s_e = float(early.settle_distance[i])
        assert not math.isnan(s_e)
        assert lo - 1e-9 * scenes[i].push_distance <= s_e <= hi + 1e-9 * scenes[i].push_distance
        # Its own record agrees: after s_e it stays within the tolerance of its end.
        own = _settle_at(early.travel[i], early.theta[i], float(early.theta[i][-1]), TOL)
        assert own == pytest.approx(s_e, abs=1e-9 * scenes[i].push_distance)


#: The stop rule's bound on the turn still to come (a quarter of the tolerance), with room
#: for the step's own error.
TAIL_BOUND = 0.5 * TOL


def test_escape_without_contact_and_not_before() -> None:
    corner, tool = CORNERS[0], Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
    ahead = corner_scene(corner, tool, math.radians(40.0), push_distance=150.0)
    # The same part moved 200 mm to the side: neither finger's path meets it.
    p = ahead.part_pose
    beside = replace(ahead, part_pose=Pose(p.x + 200.0, p.y, p.theta))
    out = simulate_batch([ahead, beside], record=True, stop_early=True)
    assert [STOP_REASONS[k] for k in out.stopped] == ["settled", "escaped"]
    assert out.steps[1] == 1
    np.testing.assert_allclose(out.final_pose[1], (p.x + 200.0, p.y, p.theta), atol=1e-12)
    assert not out.success[1] and out.success[0]
    # simulate_pushes passes the option through and keeps the outcome's meaning.
    one = simulate_pushes([ahead], record=False, stop_early=True)[0]
    assert one.success and one.final_pose.theta == pytest.approx(out.final_pose[0, 2])


def test_default_is_the_full_push() -> None:
    sc = _grid(CORNERS[0], 0.0, seed=3, count=2)
    a = simulate_batch(sc, record=False)
    b = simulate_batch(sc, record=False, stop_early=False)
    np.testing.assert_array_equal(a.final_pose, b.final_pose)
    np.testing.assert_array_equal(a.settle_distance, b.settle_distance)
    assert [STOP_REASONS[k] for k in a.stopped] == ["distance", "distance"]


def test_a_push_that_creeps_at_the_shortest_step_ends_as_stalled() -> None:
    """A push whose equilibrium fails at every step length creeps at the shortest one
    (``min_step`` × L per step) and would hold its whole batch for thousands of rounds;
    ``max_stalled_steps`` ends it there as ``stalled`` (undecided), not at ``max_steps``.

    Crippled on purpose: with one Newton iteration per mode set, the Table I row-5 push from
    ϑ0 = 10°, C_x = −10 mm with μ_c = 0.3 fails from its 48th step on (without the limit it
    crept for over 1,000 steps and settled after 3,658). The travel of each stalled step
    is checked against min_step × L, with L the largest CoM–vertex distance of the part's
    outline."""
    corner, mu = CORNERS[0], 0.3
    tool = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
    tool = tool.with_rotation(best_tool_rotation(corner, tool).gamma)
    scene = corner_scene(corner, tool, math.radians(10.0), push_distance=200.0,
                         vertex_x=-10.0, mu_contact=mu)
    size = float(np.max(np.hypot(*(np.asarray(scene.outline) - scene.com).T)))
    crippled = SimSettings(newton_iterations=1, max_stalled_steps=200, max_steps=1000)
    out = simulate_batch([scene], crippled, record=True, stop_early=True)
    assert STOP_REASONS[out.stopped[0]] == "stalled"
    assert 200 <= out.steps[0] < 300
    last = np.diff(out.travel[0])[-200:]
    np.testing.assert_allclose(last, crippled.min_step * size, rtol=1e-3)
    assert not out.success[0]  # where it stalled, the corner is not between the fingers
    unguarded = simulate_batch([scene], replace(crippled, max_stalled_steps=10**6),
                               stop_early=True)
    assert STOP_REASONS[unguarded.stopped[0]] == "step_limit"
    # The default run is not affected: the same push with Newton's default iterations.
    normal = simulate_batch([scene], SETTINGS, stop_early=True)
    assert STOP_REASONS[normal.stopped[0]] in ("settled", "escaped", "distance")
    assert normal.steps[0] < 200
