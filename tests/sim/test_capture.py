"""Capture sets (pushplan.sim.capture) and the plans placed in them.

References: eqs. 2-7 (the analytic tier must lie inside what the simulator captures), the
proven tier (likewise), pushes under pressure models outside the family the set was built
with, and pushes twice as long as the plan's (the push distance must settle the part).
Grids are coarse (10 mm x 10 deg) and windowed to keep the tests short; the full figures
are printed by benchmarks/capture_coverage.py (docs/capture.md).
"""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest
from tests.conftest import EXAMPLES

from pushplan.capture_set import CaptureSet, start_poses
from pushplan.cli import main
from pushplan.geometry import Pose
from pushplan.io import load_part, load_tool
from pushplan.planning import PlanStatus
from pushplan.sim.capture import CaptureCache, capture_set
from pushplan.sim.montecarlo import simulate_parallel
from pushplan.sim.plan_scene import scene_from_plan
from pushplan.sim.pressure import pressure_family
from pushplan.sim.quasistatic import SimSettings
from pushplan.sim.scene import PushScene
from pushplan.sim.verify import plan_checked

ROW5 = EXAMPLES / "parts" / "paper-alpha90-row5.yaml"
ROW1 = EXAMPLES / "parts" / "paper-alpha60-row1.yaml"
TOOL = EXAMPLES / "tools" / "paper-tool.yaml"
COARSE = (10.0, math.radians(10.0))


@pytest.fixture(scope="module")
def row5_set() -> CaptureSet:
    part = load_part(ROW5)
    tool = load_tool(TOOL).tool
    return CaptureCache().get(part, tool, corner=0, mu_contact=0.0, resolution=COARSE,
                              theta_window=(math.radians(10), math.radians(80)),
                              progress=False)


def test_tiers_nest(row5_set):
    a, g, s = (row5_set.tier(t) for t in ("analytic", "guaranteed", "simulated"))
    assert a.any() and s.sum() > a.sum()  # the paper's region holds a part of what works
    assert not np.any(a & ~s), "a start of eqs. 2-7 that the simulator does not capture"
    assert not np.any(g & ~s), "a proven start that the simulator does not capture"
    d = row5_set.distances()
    assert np.all(np.isfinite(d[s])) and np.all(np.isnan(d[~s]))


def test_simulated_starts_hold_under_other_pressures(row5_set):
    # Independent: full-length pushes (no early stop) under two models outside the family.
    part = load_part(ROW5)
    pc = part.corner(0)
    tool = row5_set.tool
    s = row5_set.tier("simulated")
    ii, jj = np.nonzero(s)
    pick = np.random.default_rng(3).choice(len(ii), size=min(10, len(ii)), replace=False)
    cx = np.asarray(row5_set.vertex_x)[jj[pick]]
    th = np.asarray(row5_set.theta)[ii[pick]]
    poses = start_poses(part, pc, tool, cx, th, row5_set.clearance)
    base = PushScene(outline=part.outline, com=part.com, part_pose=Pose(0, 0, 0),
                     finger_n=row5_set.finger_n, finger_m=row5_set.finger_m,
                     tool_start=Pose(0, 0, 0), push_distance=400.0, corner_index=pc.index)
    scenes = [replace(base, pressure=m, part_pose=Pose(*map(float, q)))
              for m in pressure_family(("random-5", "tripod-21"), part.outline, part.com)
              for q in poses]
    out = simulate_parallel(scenes, SimSettings())
    assert out["success"].all()
    rest = np.degrees(out["pose"][:, 2] + pc.frame.theta - row5_set.theta_f)
    assert np.abs(rest).max() <= 0.5


@pytest.mark.parametrize("paper_first, source", [(False, "verification"),
                                                  (True, "verification")])
def test_push_distance_settles_the_part(paper_first, source):
    # A plan placed in the capture set, or the paper's plan shortened to what its checked
    # pushes needed: every drawn start (not among the checked ones, and under a pressure
    # outside the family) is within 0.1 deg of where a push twice as long leaves it. (The
    # capture set's distance is lengthened by its check here: the corner supports settle
    # later than the set's own family, so the source is the check's.)
    part = load_part(ROW5)
    tool = load_tool(TOOL).tool
    plan = plan_checked(part, tool, (0, 0, 0), (1.0, 1.0, math.radians(3.0)), target=0.0,
                        resolution=COARSE, progress=False, paper_first=paper_first)
    tiers = ("analytic",) if paper_first else ("guaranteed", "simulated")
    assert plan.status is PlanStatus.OK and plan.capture in tiers
    assert plan.push_distance_source == source
    assert plan.verified is not None and plan.verified.passed
    assert plan.push_distance < plan.push_distance_bound
    rng = np.random.default_rng(11)
    u = rng.uniform(-1, 1, (12, 3)) * np.array(plan.uncertainty)
    pc = part.corner(plan.corner_index)
    base = replace(scene_from_plan(plan, part), corner_index=pc.index,
                   pressure=pressure_family(("random-9",), part.outline, part.com)[0])
    starts = [Pose(float(d[0]), float(d[1]), float(d[2])) for d in u]
    once = simulate_parallel([replace(base, part_pose=p) for p in starts], SimSettings())
    twice = simulate_parallel([replace(base, part_pose=p, push_distance=2 * plan.push_distance)
                               for p in starts], SimSettings())
    assert once["success"].all() and twice["success"].all()
    assert np.degrees(np.abs(once["pose"][:, 2] - twice["pose"][:, 2])).max() <= 0.1


def test_cache_returns_the_stored_set(tmp_path):
    part = load_part(ROW5)
    tool = load_tool(TOOL).tool
    cache = CaptureCache(tmp_path)
    opts = dict(corner=0, mu_contact=0.0, resolution=(20.0, math.radians(20.0)),
                theta_window=(math.radians(40), math.radians(60)), progress=False)
    first = cache.get(part, tool, **opts)
    again = cache.get(part, tool, **opts)
    assert (cache.misses, cache.hits) == (1, 1)
    assert json.dumps(again.to_dict()) == json.dumps(first.to_dict())
    # The stored set is the computed one (an independent computation, no cache).
    assert capture_set(part, tool, **opts).simulated == first.simulated
    # A window that selects the same grid rows is the same set: ϑ0 rows of the 20° lattice
    # over (-90°, 180°) (α = 90°) lie at -90° + k·270°/14; 40°-60° keeps 25.7°, 45° and
    # 64.3° (one beyond each end), and so does 39°-61°; 20°-60° adds 6.4°.
    rows = -90.0 + np.arange(1, 14) * 270.0 / 14
    keep = rows[(rows >= 40 - 270 / 14) & (rows <= 60 + 270 / 14)]
    assert np.degrees(first.theta) == pytest.approx(keep)
    near = dict(opts, theta_window=(math.radians(39), math.radians(61)))
    assert json.dumps(cache.get(part, tool, **near).to_dict()) == json.dumps(first.to_dict())
    assert (cache.misses, cache.hits) == (1, 2)
    wider = dict(opts, theta_window=(math.radians(20), math.radians(60)))
    assert len(cache.get(part, tool, **wider).theta) == len(keep) + 1
    assert (cache.misses, cache.hits) == (2, 2)


def test_capture_command_json(capsys):
    assert main(["capture", str(ROW5), "--tool", str(TOOL), "--mu-contact", "0",
                 "--resolution", "20,20", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    keys = {"corner_index", "alpha_deg", "gamma_deg", "finger_n_mm", "finger_m_mm",
            "mu_contact", "clearance_mm", "vertex_x_mm", "theta_deg", "captured",
            "guaranteed", "analytic", "push_distance_mm", "pressure_models"}
    assert keys <= set(d)
    rows, cols = len(d["theta_deg"]), len(d["vertex_x_mm"])
    for k in ("captured", "guaranteed", "analytic", "push_distance_mm"):
        assert len(d[k]) == rows and all(len(r) == cols for r in d[k])
    assert max(np.diff(d["vertex_x_mm"])) <= 20 + 1e-9
    assert max(np.diff(d["theta_deg"])) <= 20 + 1e-9
    # gamma as plan's (eq. 16) and the fingers after it.
    assert d["gamma_deg"] == pytest.approx(15.34, abs=0.01)
    n = np.array([-28.5, -2.5])
    g = math.radians(d["gamma_deg"])
    rot = np.array([[math.cos(g), -math.sin(g)], [math.sin(g), math.cos(g)]])
    assert np.allclose(d["finger_n_mm"], rot @ n)
    for row_c, row_d in zip(d["captured"], d["push_distance_mm"], strict=True):
        assert all((v is not None) == c for c, v in zip(row_c, row_d, strict=True))


@pytest.mark.parametrize("argv, field", [
    (["--resolution", "0,5"], "--resolution"),
    (["--resolution", "x"], "--resolution"),
    (["--corner", "9"], "--corner"),
    (["--mu-contact", "-1"], "--mu-contact"),
    (["--clearance-mm", "0"], "--clearance-mm"),
])
def test_capture_bad_options(argv, field, capsys):
    assert main(["capture", str(ROW5), "--tool", str(TOOL), *argv]) == 2
    err = capsys.readouterr().err
    assert field in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


@pytest.mark.slow
def test_paper_row1_plan_is_ok(capsys):
    # The capture issue: eqs. 2-7 hold nothing of this Table I corner, yet it is captured.
    assert main(["plan", str(ROW1), "--tool", str(TOOL), "--pose", "0,0,0", "--uncertainty",
                 "3,3,8", "--target-deg", "10", "--mu-contact", "0", "--resolution", "10,10",
                 "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["status"] == "ok" and d["capture"] == "simulated"
    assert d["tiers"]["analytic"]["scale"] == 0.0
    assert d["verified"]["succeeded"] == d["verified"]["pushes"]
    assert d["final_pose"]["theta_deg"] == pytest.approx(10.0, abs=1e-9)


@pytest.mark.slow
def test_row5_box_of_the_issue_cannot_be_held_in_either_engine():
    """The capture issue's second command (row 5, pose 0, ±2 mm, ±2 mm, ±33°, ω = -0.8°,
    μ_c = 0.3) asks for a box that no placement of the tool holds: docs/capture.md.

    The part's frame has its origin at the pushed vertex, so the box maps into (C_x, ϑ0) as
    a band of constant C_x, ±(2 |sin ψ| + 2 |cos ψ|) wide (ψ the tool's direction for the
    target, eq. 16's γ), over ϑ0 = ϑ0_nom ± 33°. At its lowest orientation every start from
    C_x = 3.5 mm outwards escapes, at its highest every start from C_x = 0.5 mm inwards: in
    the own simulator under two supports and in MuJoCo. The band is wider than that gap, so
    whatever the placement one of its ends holds an escaping start."""
    from pushplan.mechanics.friction import friction_ambiguity
    from pushplan.sim.capture import _corner_rotation, start_scene
    from pushplan.sim.mujoco import run_pushes
    from pushplan.tool import Tool

    part = load_part(ROW5)
    tool = load_tool(TOOL).tool
    mu, omega = 0.3, math.radians(-0.8)
    _, pc, rot, tool_g = _corner_rotation(part, tool, 0, mu)
    theta_f = rot.stage3.theta_f
    # ψ of the target (§III): x_P ends at ω + φ; the band's centre ϑ0 = ϑ_f − (ω − θ).
    psi = omega + pc.frame.theta - theta_f + math.pi / 2
    half = 2.0 * abs(math.sin(psi)) + 2.0 * abs(math.cos(psi))
    th_mid = theta_f - omega
    lo_th, hi_th = th_mid - math.radians(33.0), th_mid + math.radians(33.0)
    assert math.degrees(lo_th) == pytest.approx(20.5, abs=0.1)
    assert math.degrees(hi_th) == pytest.approx(86.5, abs=0.1)
    escape = [(3.5, lo_th), (8.0, lo_th), (0.5, hi_th), (-5.0, hi_th)]
    hold = [(1.5, lo_th), (1.5, hi_th), (1.5, th_mid)]
    assert 2.0 * half > 3.5 - 0.5  # the band cannot fit between the escaping starts
    starts = escape + hold
    cx = np.array([s[0] for s in starts])
    tt = np.array([s[1] for s in starts])
    poses = start_poses(part, pc, tool_g, cx, tt, 5.0).reshape(-1, 3)
    spread = float(np.hypot(*(tool_g.m - tool_g.n)))
    template = start_scene(part, pc, tool_g, mu, 4.0 * (part.radius() + spread), 10.0)
    uniform, random1 = pressure_family(("uniform", "random-1"), part.outline, part.com)
    scenes = [replace(template, pressure=m, part_pose=Pose(*map(float, p)))
              for m in (uniform, random1) for p in poses]
    own = simulate_parallel(scenes, SimSettings(), workers=1, stop_early=True)
    mj = run_pushes(scenes[:len(starts)], workers=1)
    # Captured: the corner kept, at rest inside eq. 17's interval (37.5°-67.8° here)
    # widened by the capture sets' 0.5°; the escapes end more than 90° away.
    lo, hi = friction_ambiguity(pc.corner, Tool((float(tool_g.n[0]), float(tool_g.n[1])),
                                                (float(tool_g.m[0]), float(tool_g.m[1]))),
                                mu).interval
    assert math.degrees(lo) == pytest.approx(37.5, abs=0.1)
    assert math.degrees(hi) == pytest.approx(67.8, abs=0.1)

    def captured(theta_part: float) -> bool:
        v = theta_part + pc.frame.theta
        return lo - math.radians(0.5) <= v <= hi + math.radians(0.5)
    own_ok = [bool(s) and captured(float(t))
              for s, t in zip(own["success"], own["pose"][:, 2], strict=True)]
    mj_ok = [o.success and captured(o.final_pose.theta) for o in mj]
    want = [False] * len(escape) + [True] * len(hold)
    assert own_ok == want + want
    assert mj_ok == want
