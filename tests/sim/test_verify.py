"""The check of a plan in the simulator before it is handed out (pushplan.sim.verify).

References: a random part whose paper-method plan (eqs. 2-7, Fig. 11) says ``ok`` although
the part slips past a finger in the own simulator and in MuJoCo (the soundness issue's
finding), and a Table I part whose plan must survive pushes under pressure models that the
check itself does not use.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from tests.conftest import EXAMPLES

from pushplan.geometry import Pose
from pushplan.io import load_part, load_tool
from pushplan.part import Part
from pushplan.planning import PlanStatus, plan_push
from pushplan.sim.montecarlo import simulate_parallel
from pushplan.sim.plan_scene import scene_from_plan
from pushplan.sim.pressure import hull_tripods, pressure_family
from pushplan.sim.quasistatic import SimSettings
from pushplan.sim.verify import (
    CORNER_MODELS,
    DISC_LADDER,
    final_configuration,
    verification_poses,
    verify_plan,
)
from pushplan.tool import Tool

# A random convex part of the soundness issue's kind: its analytic plan is `ok` (the band
# inside eqs. 2-7's region, stage 3 in Fig. 11's class at rest), but the part slips past.
SLIPS = Part([(28.19, 40.3), (-55.6, 39.74), (-40.32, -14.02), (-10.65, -44.84),
              (17.29, -24.56)], (-17.05, 3.33), name="slips")
WIDE = Tool((-43.21, 0.0), (43.21, 4.24))
SLIPS_UNC = (0.86, 1.98, math.radians(2.3))


def test_a_plan_that_fails_in_simulation_is_refused():
    plan = plan_push(SLIPS, WIDE, (0, 0, 0), SLIPS_UNC, target=math.radians(19.4))
    assert plan.status is PlanStatus.OK and plan.capture == "analytic"
    # The stage-3 gap (b) is named, so the paper's method does not call it guaranteed.
    assert any("leaves its facet" in w for w in plan.warnings)
    checked = verify_plan(plan, SLIPS)
    assert checked.status is PlanStatus.NO_PLAN
    v = checked.verified
    # 16 poses under six models, the box's 8 corners on each corner support, and where
    # Fig. 11 cannot decide stage 3 the 16 poses on each disc of the ladder (the corner
    # supports' discs among them, so not from the corners again).
    may_fail = plan.guarantee == "may-fail"
    own = [m for m in CORNER_MODELS if not (may_fail and m in DISC_LADDER)]
    corners = 8 * (len(hull_tripods(SLIPS.outline, SLIPS.com)) + len(own))
    ladder = 16 * len(DISC_LADDER) if may_fail else 0
    assert v is not None and v.pushes == 6 * 16 + corners + ladder
    assert v.succeeded < v.pushes
    assert "the check in the simulator failed" in checked.warnings[-1]
    assert "finger off the part" in checked.warnings[-1]


@pytest.mark.mujoco
def test_the_refused_plan_fails_in_mujoco_too():
    from pushplan.sim.mujoco import run_pushes

    plan = plan_push(SLIPS, WIDE, (0, 0, 0), SLIPS_UNC, target=math.radians(19.4))
    pc = SLIPS.corner(plan.corner_index)
    scene = replace(scene_from_plan(plan, SLIPS), corner_index=pc.index)
    poses = verification_poses(plan, 0)[:2]
    out = run_pushes([replace(scene, part_pose=Pose(*map(float, q))) for q in poses],
                     workers=1)
    assert not any(o.success for o in out)


def test_a_working_plan_passes_and_holds_under_other_pressures():
    part = load_part(EXAMPLES / "parts" / "paper-alpha90-row5.yaml")
    tool = load_tool(EXAMPLES / "tools" / "paper-tool.yaml").tool
    plan = plan_push(part, tool, (0, 0, 0), (1.0, 1.0, math.radians(3.0)), target=0.0)
    checked = verify_plan(plan, part)
    assert checked.status is PlanStatus.OK
    assert checked.verified is not None and checked.verified.passed
    assert checked.verified.worst_error <= math.radians(0.5)
    # Independent: 12 other poses of the box under two models the check does not use,
    # full-length pushes (no early stop), at the plan's distance.
    rng = np.random.default_rng(7)
    u = rng.uniform(-1, 1, (12, 3)) * np.array(plan.uncertainty)
    pc = part.corner(plan.corner_index)
    base = replace(scene_from_plan(plan, part), corner_index=pc.index)
    scenes = [replace(base, pressure=m, part_pose=Pose(float(d[0]), float(d[1]), float(d[2])))
              for m in pressure_family(("random-7", "points"), part.outline, part.com)
              for d in u]
    out = simulate_parallel(scenes, SimSettings())
    assert out["success"].all()
    err = np.degrees(np.abs(out["pose"][:, 2] - plan.final_pose.theta))
    assert err.max() <= 0.5


def test_final_configuration_names_the_planned_corner_at_the_predicted_rest():
    part = load_part(EXAMPLES / "parts" / "paper-alpha90-row5.yaml")
    tool = load_tool(EXAMPLES / "tools" / "paper-tool.yaml").tool
    plan = plan_push(part, tool, (0, 0, 0), (1.0, 1.0, math.radians(3.0)), target=0.0)
    fp = plan.final_pose
    where = final_configuration(plan, part, np.array([fp.x, fp.y, fp.theta]),
                                plan.push_distance)
    assert where == f"corner {plan.corner_index} between the fingers"
    # Far from the fingers: off the part.
    where = final_configuration(plan, part, np.array([fp.x + 500, fp.y, fp.theta]),
                                plan.push_distance)
    assert where == "a finger off the part"


def test_a_check_in_one_chunk_ends_as_in_two() -> None:
    # The check simulates its pushes as one chunk on one process (each push runs on its own
    # in the compiled loop); split in two, as simulate_parallel does by default, every push
    # ends the same to the last bit.
    from pushplan.sim.verify import _check_scenes

    plan = plan_push(SLIPS, WIDE, (0, 0, 0), SLIPS_UNC, target=math.radians(19.4))
    scenes = _check_scenes(plan, SLIPS, ("uniform", "tripod-1"), 4, 0, None)[::3]
    one = simulate_parallel(scenes, SimSettings(), chunk_size=len(scenes), stop_early=True)
    two = simulate_parallel(scenes, SimSettings(), stop_early=True)
    assert len(scenes) > 32
    for key in ("pose", "com", "settle"):
        assert np.array_equal(one[key], two[key], equal_nan=True), key
    for key in ("success", "valid", "stopped"):
        assert np.array_equal(one[key], two[key]), key
    assert one["success"].any() and not one["success"].all()
