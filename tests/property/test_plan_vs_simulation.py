"""A plan's predicted final pose lies inside the simulated range (hypothesis).

For a random part, tool, nominal pose and uncertainty box (the strategies of
``test_planner_properties``; μ_c = 0, the planner choosing ψ) the push is planned with
:func:`~pushplan.planning.plan_push`. Where the plan is ``ok``, five poses of the box are
pushed along the plan by the own quasi-static simulator: the four corners of a tetrahedron
inscribed in the box (every coordinate at both of its extremes; which of the two tetrahedra
is drawn) and one pose drawn inside it. Where every push succeeds (the corner ends between
the fingers), every final pose must equal the prediction:

* orientation: within 0.2° of the plan's final θ. Without finger friction ϑ_f does not
  depend on the start (eqs. 13–15), so the simulated finals have no spread of their own;
  0.2° is the tolerance of the frictionless Monte Carlo against the analytic pose in
  ``tests/sim/test_montecarlo.py``, and the simulator stops counting a turn below its
  settle tolerance of 0.05°.
* position: the body frame's origin where the plan puts it for the orientation the part
  settled at (eqs. 10–11: at rest the vertex lies where both fingers touch the facets),
  within 1e-5 L (L the part's size; the simulator keeps the facets in place and solves
  the contacts to ~1e-8 L). With the orientation bound this puts the plan's predicted
  position inside the simulated range widened by the distance the rest pose moves over
  ϑ_f ± 0.2°; the map gives the plan's own final pose at ϑ_f.

The pushes run twice the plan's push distance (the predicted pose then moves along ψ with
the tool by the extra distance: at rest the part goes with the fingers), so the check does
not depend on how tight the distance bound is.

Every plan that comes out ``ok`` is drawn, whatever its guarantee class or warnings: the
filter this test once applied (plans whose corner's facets might not carry the fingers:
(a) a rest within 5 % of a facet's end, (b) a contact beyond a facet's far end somewhere in
the stage-3 domain, (c) an entry bound clipped at the domain's end) is gone. The planner
now refuses (a) itself and names (b) and (c); and since a plan whose push fails is not
handed out when the planner's check refuses it, the test asserts what is handed out: a
drawn plan whose five pushes all succeed within 0.2° of the plan must predict their final
poses (below); a drawn plan with a failed push, or a push that ends farther off, must be
refused by the check the planner runs by default (:func:`~pushplan.sim.verify.verify_plans`:
96 pushes over the box's corners, 8 poses inside it and six pressure models; all of an
example's such plans in one batch), unless all five pushes landed within the check's own
tolerance of 0.5° (what a verified plan promises). Without the filter, the CI profile's
draws include such a plan: a six-vertex part whose pushes all land 0.7–0.9° short of ϑ_f. Since
"verified ⇒ the five pushes succeed" is the same claim as "a push fails ⇒ not verified",
only the failing plans need the (costly) check. ``tests/property/test_soundness.py`` checks
the other direction on its own family: every verified plan works under a wider pressure
family.

The draws are the same on every run (a fixed seed), so that ``make test`` does not depend
on whether a run meets another gap of the planner; set ``PUSHPLAN_PROPERTY_RANDOM=1`` for
fresh ones.

Cost: 400 plans and 2,000 pushes per run (the test counts them; 1,000 before the planner's
own checks made planning slower), in two test items of 200 with their own seeds,
so that the two workers of ``make test`` run them side by side;
up to 10 plans per hypothesis example and one simulator call per example for all its
pushes (vectorised; the simulator's time goes mostly into per-step overhead, so pushes are
cheap in bulk). Some 2,800 plans are made to find the 1,000; about 190 s on one core in
all, 80 s of it planning and 90 s simulating.
"""

from __future__ import annotations

import math
import os
from dataclasses import replace
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, seed, settings
from hypothesis import strategies as st

from pushplan.errors import InputError
from pushplan.geometry import Pose
from pushplan.mechanics.stage3 import vertex_position
from pushplan.part import Part, PartCorner
from pushplan.planning import PushPlan, plan_push
from pushplan.sim.capture import ORIENTATION_TOLERANCE
from pushplan.sim.plan_scene import scene_from_plan
from pushplan.sim.pressure import make_pressure
from pushplan.sim.quasistatic import simulate_batch
from pushplan.sim.scene import PushScene
from pushplan.sim.verify import verify_plans

from .test_planner_properties import POSES, SETTINGS, UNCERTAINTIES, maybe_parts, tools

#: Plans checked per run, in PARTS test items (the workers of ``make test`` share them);
#: per example at most CASES (one simulator call) of the ATTEMPTS drawn (an example's
#: draws must stay within hypothesis's buffer of 8 KB); EXAMPLES examples check TOTAL with
#: room to spare (the test counts them).
TOTAL = 400
PARTS = 2
CASES = 10
ATTEMPTS = 28
EXAMPLES = 200
#: Tolerances (see the module docstring).
THETA_TOL = math.radians(0.2)
POSITION_TOL = 1e-5  # × the part's size L

#: The same draws on every run, a seed per test item (see the module docstring).
FIXED = not os.environ.get("PUSHPLAN_PROPERTY_RANDOM")

#: A tetrahedron inscribed in the box [-1, 1]^3: every coordinate at both extremes.
TETRAHEDRON = np.array([(-1, -1, -1), (-1, 1, 1), (1, -1, 1), (1, 1, -1)], dtype=float)


def _plan(part: Part, tool, pose, unc) -> PushPlan | None:
    try:
        return plan_push(part, tool, pose, unc, mu_contact=0.0, psi_samples=31)
    except InputError:  # no corner the tool can hold
        return None


def _rest_pose(plan: PushPlan, pc: PartCorner, theta_g: float, travel: float) -> Pose:
    """The body frame B in W at rest at the orientation ϑ (in G, of the effective corner)
    with the tool ``travel`` along ψ: P' at eqs. (10)–(11)'s C(ϑ) turned by ϑ, then
    B = P' ∘ (P' in B)⁻¹ (as the planner composes it)."""
    c = vertex_position(theta_g, pc.alpha, plan.finger_n, plan.finger_m)
    g = plan.tool_start
    tool = Pose(g.x + travel * math.cos(plan.psi), g.y + travel * math.sin(plan.psi), g.theta)
    e = pc.effective_frame
    q = Pose(0.0, 0.0, -e.theta).apply([-e.x, -e.y])  # P' in B, inverted
    return tool.compose(Pose(float(c[0]), float(c[1]), theta_g)).compose(
        Pose(float(q[0]), float(q[1]), -e.theta))


def _scenes(plan: PushPlan, part: Part, inside: tuple[float, float, float],
            flip: bool) -> list[PushScene]:
    base = scene_from_plan(plan, part, push_distance=2 * plan.push_distance,
                           pressure=make_pressure("uniform", part.outline, part.com))
    corners = -TETRAHEDRON if flip else TETRAHEDRON
    offsets = np.vstack([corners, inside]) * np.array(plan.uncertainty)
    p0 = base.part_pose
    return [replace(base, part_pose=Pose(p0.x + dx, p0.y + dy, p0.theta + dt))
            for dx, dy, dt in offsets]


_UNIT = st.floats(-1.0, 1.0)


#: One drawn case: part (or None), tool, pose, uncertainty, a pose inside the box (× ε) and
#: which of the two tetrahedra.
CASE = st.tuples(maybe_parts(), tools(), POSES, UNCERTAINTIES,
                 st.tuples(_UNIT, _UNIT, _UNIT), st.booleans())


def _check(cases: list[tuple[Part, PushPlan, tuple[float, float, float], bool]]) -> None:
    """Push every case's poses in one simulator call and compare with the plans."""
    per_case = [_scenes(plan, part, inside, flip) for part, plan, inside, flip in cases]
    out = simulate_batch([s for sc in per_case for s in sc], record=False)
    k = len(per_case[0])
    failed: list[tuple[Part, PushPlan, str, Any, bool]] = []
    for i, (part, plan, _, _) in enumerate(cases):
        rows = slice(k * i, k * (i + 1))
        what = (f"part {part.outline} com {part.com}, fingers {plan.finger_n} "
                f"{plan.finger_m} r {plan.finger_radius}, pose {plan.pose}, "
                f"uncertainty {plan.uncertainty}")
        fp = plan.final_pose
        final = out.final_pose[rows]
        dtheta = np.remainder(final[:, 2] - fp.theta + np.pi, 2 * np.pi) - np.pi
        if not (out.success[rows].all() and np.max(np.abs(dtheta)) <= THETA_TOL):
            failed.append((part, plan, what, dtheta, bool(out.success[rows].all())))
            continue
        pc = part.corner(plan.corner_index, plan.finger_radius)
        size = part.radius()
        # The map from a rest orientation to the pose gives the plan's own prediction at ϑ_f.
        at_f = _rest_pose(plan, pc, plan.theta_f, plan.push_distance)
        assert math.hypot(at_f.x - fp.x, at_f.y - fp.y) <= 1e-9 * (size + math.hypot(fp.x,
                                                                                      fp.y))
        e = pc.effective_frame
        for (x, y, th) in final:
            # The orientation in G at which the part settled: P' = B ∘ (P' in B).
            theta_g = th + e.theta - plan.tool_start.theta
            rest = _rest_pose(plan, pc, theta_g, 2 * plan.push_distance)
            assert math.hypot(x - rest.x, y - rest.y) <= POSITION_TOL * size, (x, y, rest,
                                                                                 what)
    # A plan with a failed push, or one ending off its prediction, is not handed out
    # unless it keeps the planner's own promise: the check the planner runs by default
    # (all such plans of the example in one batch) refuses it, or every push of the five
    # succeeded within the check's tolerance (0.5°, ``ORIENTATION_TOLERANCE``).
    checked = verify_plans([f[1] for f in failed], [f[0] for f in failed])
    for (_, _, what, dtheta, landed), plan in zip(failed, checked, strict=True):
        if plan.ok:
            assert landed, ("a failed push passed the check", what)
            assert np.max(np.abs(dtheta)) <= ORIENTATION_TOLERANCE, (
                "a push off the plan passed the check", np.degrees(dtheta), what)


@pytest.mark.parametrize("part", range(PARTS))
def test_predicted_final_pose_lies_in_the_simulated_range(part: int) -> None:
    checked = [0]
    total = TOTAL // PARTS

    def run(drawn: list[tuple[Any, ...]]) -> None:
        # Every example draws the same (no assume(): one rejected draw would reject the
        # whole example), and plans only until CASES are usable or all are checked.
        cases: list[tuple[Part, PushPlan, tuple[float, float, float], bool]] = []
        for shape, tool, pose, unc, inside, flip in drawn:
            if len(cases) == CASES or checked[0] + len(cases) >= total:
                break
            plan = None if shape is None else _plan(shape, tool, pose, unc)
            if shape is not None and plan is not None and plan.ok:
                cases.append((shape, plan, inside, flip))
        if cases:
            _check(cases)
            checked[0] += len(cases)

    test = given(st.lists(CASE, min_size=ATTEMPTS, max_size=ATTEMPTS))(run)
    test = settings(SETTINGS, max_examples=EXAMPLES // PARTS, database=None,
                    phases=[Phase.generate],
                    suppress_health_check=[*SETTINGS.suppress_health_check,
                                           HealthCheck.large_base_example,
                                           HealthCheck.data_too_large])(test)
    if FIXED:
        test = seed(part)(test)
    test()
    assert checked[0] >= total  # every plan checked, and counted
