"""The paper's stage-2 premise against the simulator (``docs/planning.md``, "The stage-2
slide can run towards the vertex" and "The stage-3 entry bound").

Balorda & Bajd (§II, stage 2, Fig. 3) require the first contact to slide away from the
vertex C, take it as given when the pushing line lies right of the CoM and inside or right
of the friction cone, and bound the stage-3 entry on it (the part enters before the
two-contact position of eq. 10 falls to the first contact's). The contact kinematics (R1
of ``docs/capture.md``) say otherwise: the slide per turn du/dϑ = (u − c_x) tan ϑ − c_y has
the sign of its centre of rotation c, and a support that turns the part fast (c near the
CoM, above the facet) makes it negative. A drawn plan of the soundness family shows it in
the own simulator: from a start inside the eqs. 2–7 region, finger N slides towards C, the
part enters stage 3 later than that bound, and on one support outside the planner's family
finger M then slides off its facet's end. The planner's bound
(:func:`pushplan.placement._stage_entry`) rests on the first finger staying on its facet
instead, and with it the plan's stage-3 guarantee sees that M can leave its facet. So the
region proves nothing, and the guaranteed tier no longer takes its starts on the paper's
word (:func:`pushplan.mechanics.robust.two_finger_contact`): another drawn start of the
region fails in stage 2 itself, and the tube does not prove it.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from tests.drawn_cases import ITEM6, ITEM7, ITEM10, planned

from pushplan.geometry import Pose
from pushplan.mechanics.robust import two_finger_contact
from pushplan.mechanics.stage2 import capture_region
from pushplan.sim.plan_scene import scene_from_plan
from pushplan.sim.pressure import VALIDATION_FAMILY, pressure_family
from pushplan.sim.quasistatic import simulate_push, simulate_pushes
from pushplan.sim.verify import final_configuration, verification_poses
from pushplan.tool import Tool


def _push(plan, part, model: str):
    """The push from the box's corner (−x, −y, −ϑ) on the support ``model``, recorded."""
    ex, ey, et = plan.uncertainty
    start = Pose(plan.pose.x - ex, plan.pose.y - ey, plan.pose.theta - et)
    pc = part.corner(plan.corner_index, plan.finger_radius)
    support = pressure_family((model,), part.outline, part.com)[0]
    scene = replace(scene_from_plan(plan, part), corner_index=pc.index, pressure=support,
                    part_pose=start)
    return simulate_push(scene)


def _stage2(plan, part, out):
    """Per recorded sample while only finger N touches: the distance of N from the real
    vertex C, and ϑ (x_G to x_P) at the first sample with both fingers on."""
    vertex = np.asarray(part.vertices[plan.corner_index])
    dist = []
    for travel, pose, mode in zip(out.travel, out.poses, out.contact_modes, strict=True):
        if mode == "N:slide,M:none":
            c = Pose(*pose).apply(vertex[None])[0]
            dist.append(float(np.hypot(*(plan.fingers_world(travel)[0] - c))))
        elif dist and "none" not in mode:
            rel = math.remainder(pose[2] - plan.final_pose.theta, 2 * math.pi)
            return np.array(dist), plan.theta_f + rel
    raise AssertionError("no two-finger contact after stage 2")


def test_the_first_contact_slides_towards_the_vertex_inside_the_paper_region() -> None:
    part, plan = planned(ITEM7)
    assert plan.ok and plan.corner_index == 3 and plan.capture == "analytic"
    assert plan.scale >= 1.0  # the start below lies in the eqs. 2-7 region
    alpha = part.corner(plan.corner_index, plan.finger_radius).alpha
    d = np.asarray(plan.finger_m) - np.asarray(plan.finger_n)
    beta = math.atan2(d[1], d[0])

    def paper_bound(lam0: float) -> float:
        # N first: the part turns to smaller ϑ and enters at the latest where
        # λ_N^(2)(ϑ) = |D| sin(ϑ − β)/sin α (eq. 10) falls to the first contact λ_0.
        return beta + math.asin(lam0 * math.sin(alpha) / math.hypot(*d))

    # On the planner's own support at the CoM: N slides 0.1 mm or more towards C.
    dist, entry = _stage2(plan, part, _push(plan, part, "com"))
    assert dist.min() < dist[0] - 0.1
    assert entry > paper_bound(dist[0])  # (still inside the paper's bound here)
    # On three feet (tripod-13 of the validation family) it slides 0.5 mm or more towards C,
    # the part enters stage 3 beyond the paper's bound, and M slides off its facet's far end.
    out = _push(plan, part, "tripod-13")
    dist, entry = _stage2(plan, part, out)
    assert dist.min() < dist[0] - 0.5
    assert entry < paper_bound(dist[0]) - math.radians(0.2)
    assert not out.success
    # The planner's bound holds that entry, and over it the stage-3 guarantee sees M leave
    # its facet (eq. 10): the plan is not guaranteed.
    assert plan.guarantee_interval[0] <= entry <= plan.guarantee_interval[1]
    assert plan.guarantee.value == "may-fail"
    assert any("a finger leaves its facet in stage 3" in w for w in plan.warnings)


def test_a_start_of_the_paper_region_that_fails_in_stage_2_is_not_proven() -> None:
    part, plan = planned(ITEM6)
    assert plan.ok and plan.capture == "analytic" and plan.scale >= 1.0
    # The start (+x, +y, −ϑ) of the box in (C_x, ϑ0): C_x of the real vertex along x_G.
    ex, ey, et = plan.uncertainty
    start = Pose(plan.pose.x + ex, plan.pose.y + ey, plan.pose.theta - et)
    pc = part.corner(plan.corner_index, plan.finger_radius)
    x_g = np.array([math.sin(plan.psi), -math.cos(plan.psi)])
    c = start.apply(np.asarray(part.vertices[plan.corner_index])[None])[0]
    cx = float((c - np.asarray(plan.path_start)) @ x_g)
    th = math.remainder(start.theta + pc.frame.theta - plan.psi + math.pi / 2, 2 * math.pi)
    turned = Tool(plan.finger_n, plan.finger_m, 0.0, plan.finger_radius)
    assert capture_region(pc, turned, 0.0).contains(np.array([cx]), np.array([th]))[0]
    assert not two_finger_contact(part, plan.corner_index, turned, 0.0, cx, th)
    # The simulator on three feet: finger N lands on M's facet, flat against both fingers.
    support = pressure_family(("tripod-11",), part.outline, part.com)[0]
    scene = replace(scene_from_plan(plan, part), corner_index=pc.index, pressure=support,
                    part_pose=start)
    out = simulate_push(scene)
    k = next(i for i, mode in enumerate(out.contact_modes) if "none" not in mode)
    where = final_configuration(plan, part, np.array(out.poses[k]), out.travel[k])
    assert where == "the facet from vertex 4 to 5 flat against both fingers"
    assert not out.success


@pytest.mark.parametrize("case", [ITEM6, ITEM7, ITEM10], ids=["item6", "item7", "item10"])
def test_every_simulated_stage3_entry_lies_in_the_planned_interval(case) -> None:
    # The entry bound without the paper's premise (docs/planning.md, "The stage-3 entry
    # bound") against the simulator: the box's 8 corners on the 12 supports of the
    # validation family (none of them the planner's). Every push that reaches two-finger
    # contact enters stage 3 inside the plan's interval, which the guarantee is checked on.
    part, plan = planned(case)
    lo, hi = plan.guarantee_interval
    pc = part.corner(plan.corner_index, plan.finger_radius)
    base = replace(scene_from_plan(plan, part), corner_index=pc.index)
    starts = verification_poses(plan, 0)  # the box's 8 corners
    scenes = [replace(base, pressure=m, part_pose=Pose(*map(float, q)))
              for m in pressure_family(VALIDATION_FAMILY, part.outline, part.com)
              for q in starts]
    entries = []
    for out in simulate_pushes(scenes):
        k = next((i for i, mode in enumerate(out.contact_modes) if "none" not in mode), None)
        if k is None:
            continue
        rel = math.remainder(out.poses[k][2] - plan.final_pose.theta, 2 * math.pi)
        entries.append(plan.theta_f + rel)
    assert len(entries) >= 0.9 * len(scenes)
    tol = math.radians(0.5)  # the simulator's rotation step is 2°, its samples are steps
    assert min(entries) >= lo - tol and max(entries) <= hi + tol
