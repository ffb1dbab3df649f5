"""A plan handed out as ``ok`` works: random cases against a wider pressure family.

The soundness issue's family of random cases, drawn with a seeded generator:

* convex parts of 4–7 vertices, 60–140 mm across, the CoM anywhere in the middle half of
  the part's bounding box; and star-shaped non-convex parts of the same kind;
* tools of spread 35–90 mm with M up to ±5 mm off N's height; point fingers, and round
  fingers of radius 1–3 mm;
* pose uncertainty ±0.3–2 mm and ±1–8°, a turn of up to ±30° to the target;
* μ_c = 0, and μ_c = 0.3.

Each case is planned as ``pushplan plan`` hands a plan out by the paper's method:
:func:`~pushplan.planning.plan_push` (eqs. 2–7, with the planner's refusals of gaps
(a)–(c)), then its check in the simulator (:func:`~pushplan.sim.verify.verify_plans`,
shortened to the distance its pushes needed). Nothing is filtered: every plan that comes out
``ok`` is then pushed by the own quasi-static simulator from ten poses of its uncertainty
box (the corners of both tetrahedra inscribed in the box, so all eight corners, and two
poses inside it, drawn apart from the check's) under every model of
:data:`~pushplan.sim.pressure.VALIDATION_FAMILY` (``points``, four ``random``, five more
``tripod`` and two ``hub`` supports: none of them is used by the planner's check), at the
plan's own push distance. Without finger friction, every push must end as the plan says when
the tool stops: the planned corner between the fingers, at the plan's final orientation
within 0.5° (with μ_c > 0 the band is eq. 17's rest interval widened by 0.5°, the planner's
own criterion). That is the pose the robot gets. The check itself also asks each of its
pushes to have settled (turning less than 0.05° per part size at the end) and pushes twice
as far as they needed (``sim.verify.SETTLE_FACTOR``); under the wider family a push may
still be turning slowly then, near the plan (the test prints how many).

With finger friction (μ_c = 0.3) the check is a sample, not a proof. Before a verified plan
pushed twice as far as its check needed, 2 of about 100 handed-out friction plans had pushes
ending 12° outside the rest interval under supports outside the check's family, and another
run of the same draws found one ending 116° off under ``random-4``. With the longer pushes
these four items showed none (0 of 9,800 pushes) under ten models; with the two ``hub``
supports added, 3 of the 12,000 pushes fail, all of friction plans (one ends 150° off). So
the test only bounds failures of friction plans (at most 2 % of their pushes, at most one
plan in five), so that a rare one on another machine's rounding does not fail the run while
a real regression does; docs/planning.md states it.

Soundness must not be bought by refusing everything, so the test also counts the share of
cases that the paper's method plans ``ok`` before the check and after it, and asserts that
the check keeps most of them (the figures are in docs/planning.md).

The capture-set route of ``pushplan plan`` (taken when this one fails) costs minutes of
simulation per part and is checked in ``tests/sim/test_capture.py``; here each case costs
a plan and its pushes, all plans' pushes simulated in one batch.

``PUSHPLAN_PROPERTY_RANDOM=1`` draws fresh cases.
"""

from __future__ import annotations

import math
import os
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from pushplan.errors import InputError
from pushplan.geometry import Pose, wrap_angle
from pushplan.part import Part
from pushplan.planning import PushPlan, plan_push
from pushplan.sim.capture import ORIENTATION_TOLERANCE
from pushplan.sim.montecarlo import simulate_parallel
from pushplan.sim.plan_scene import scene_from_plan
from pushplan.sim.pressure import PRESSURE_FAMILY, VALIDATION_FAMILY, pressure_family
from pushplan.sim.quasistatic import SimSettings
from pushplan.sim.verify import CORNER_MODELS, STALLED, _allowed, verify_plans
from pushplan.tool import Tool

#: Cases per run, in test items of ITEM_CASES each (item k draws with seed k; the two
#: workers of ``make test`` share the items): the soundness issue's 2,000 in every run.
CASES = int(os.environ.get("PUSHPLAN_SOUNDNESS_CASES", "2000"))
ITEM_CASES = 100
ITEMS = max(1, CASES // ITEM_CASES)
KINDS = ("convex", "friction", "round", "non-convex")
FIXED = not os.environ.get("PUSHPLAN_PROPERTY_RANDOM")

#: A tetrahedron inscribed in the box [-1, 1]^3; with its mirror, all eight corners.
TETRAHEDRON = np.array([(-1, -1, -1), (-1, 1, 1), (1, -1, 1), (1, 1, -1)], dtype=float)


def draw_case(rng: np.random.Generator, kind: str,
              ) -> tuple[Part, Tool, tuple[float, float, float], tuple[float, float, float],
                         float, float] | None:
    """One random case of the soundness issue's family (module docstring); None where the
    drawn outline is no valid part."""
    n = int(rng.integers(4, 8))
    size = rng.uniform(60.0, 140.0)
    ang = np.sort(rng.uniform(0.0, 2 * math.pi, n))
    r = 0.5 * size * (rng.uniform(0.55, 1.0, n) if kind == "non-convex" else np.ones(n))
    pts = np.stack([r * np.cos(ang), r * np.sin(ang)], 1)
    if kind != "non-convex":
        from scipy.spatial import ConvexHull

        pts = pts[ConvexHull(pts).vertices]
    lo, hi = pts.min(0), pts.max(0)
    com = lo + (hi - lo) * rng.uniform(0.25, 0.75, 2)
    spread, dy = rng.uniform(35.0, 90.0), rng.uniform(-5.0, 5.0)
    radius = rng.uniform(1.0, 3.0) if kind == "round" else 0.0
    tool = Tool((-spread / 2, 0.0), (spread / 2, dy), 0.0, radius)
    pose = (rng.uniform(-200, 200), rng.uniform(-200, 200), rng.uniform(-math.pi, math.pi))
    unc = (rng.uniform(0.3, 2.0), rng.uniform(0.3, 2.0), math.radians(rng.uniform(1.0, 8.0)))
    target = pose[2] + math.radians(rng.uniform(-30.0, 30.0))
    mu = 0.3 if kind == "friction" else 0.0
    try:
        part = Part([tuple(p) for p in pts.tolist()], tuple(com.tolist()))
    except InputError:
        return None
    return part, tool, pose, unc, target, mu


def draw_cases(rng: np.random.Generator, count: int) -> list[Any]:
    """``count`` valid cases of :func:`draw_case`, the kinds in turn (the benchmarks')."""
    cases: list[Any] = []
    while len(cases) < count:
        case = draw_case(rng, KINDS[len(cases) % len(KINDS)])
        if case is not None:
            cases.append(case)
    return cases


def _plan(case) -> PushPlan | None:
    part, tool, pose, unc, target, mu = case
    try:
        return plan_push(part, tool, pose, unc, mu_contact=mu, target=target)
    except InputError:  # no corner the tool can hold
        return None


def _wider_check(plans: list[PushPlan], parts: list[Part], seeds: list[int],
                 ) -> list[tuple[int, int, float, int, int]]:
    """Per plan: (failed pushes, pushes, worst |error| in degrees, pushes that ended as
    planned but still turning by the settle criterion, pushes the simulator left undecided)
    under the validation family, from ten poses of the box (module docstring), each plan's
    pushes in a batch of their own (as its check, :func:`~pushplan.sim.verify.verify_plans`).

    Undecided pushes (``stalled`` at the shortest step, ``SimSettings.max_stalled_steps``)
    are counted apart: neither a success nor a failure of the plan."""
    result = []
    for plan, part, s in zip(plans, parts, seeds, strict=True):
        inside = np.random.default_rng(10_000 + s).uniform(-1, 1, (2, 3))
        u = np.vstack([TETRAHEDRON, -TETRAHEDRON, inside]) * np.array(plan.uncertainty)
        p = plan.pose
        poses = np.array([p.x, p.y, p.theta]) + u
        pc = part.corner(plan.corner_index, plan.finger_radius)
        base = replace(scene_from_plan(plan, part), corner_index=pc.index)
        models = pressure_family(VALIDATION_FAMILY, part.outline, part.com)
        group = [replace(base, pressure=m, part_pose=Pose(*map(float, q)))
                 for m in models for q in poses]
        out = simulate_parallel(group, SimSettings(), stop_early=True)
        err = np.asarray(wrap_angle(out["pose"][:, 2] - plan.final_pose.theta))
        lo, hi = _allowed(plan, part, ORIENTATION_TOLERANCE)
        good = out["valid"] & out["success"] & (err >= lo) & (err <= hi)
        unsettled = good & ~np.isfinite(out["settle"])
        undecided = ~good & (out["stopped"] == STALLED)
        decided = ~undecided
        result.append((int(np.count_nonzero(~good & decided)), len(group),
                       float(np.degrees(np.max(np.abs(err[decided]), initial=0.0))),
                       int(np.count_nonzero(unsettled)), int(np.count_nonzero(undecided))))
    return result


def test_the_validation_family_is_wider_and_disjoint() -> None:
    assert len(VALIDATION_FAMILY) > len(PRESSURE_FAMILY)
    assert not set(VALIDATION_FAMILY) & (set(PRESSURE_FAMILY) | set(CORNER_MODELS))


@pytest.mark.slow
@pytest.mark.parametrize("item", range(ITEMS))
def test_ok_plans_work_under_a_wider_pressure_family(item: int) -> None:
    rng = np.random.default_rng(item if FIXED else None)
    count = ITEM_CASES
    cases, plans, drawn = [], [], 0
    while len(cases) < count:
        case = draw_case(rng, KINDS[drawn % len(KINDS)])
        drawn += 1
        if case is not None:
            cases.append(case)
            plans.append(_plan(case))
    assert drawn <= 1.5 * count  # the family draws valid parts
    planned = [(c, p) for c, p in zip(cases, plans, strict=True) if p is not None and p.ok]
    checked = verify_plans([p for _, p in planned], [c[0] for c, _ in planned], shorten=True)
    handed = [(c, p) for (c, _), p in zip(planned, checked, strict=True) if p.ok]
    # Soundness is not bought by refusing everything: the paper's method plans about a
    # third of the cases `ok`, and the check keeps about two in three of those (64 % over
    # 2,000 cases, 52-76 % per item; the figures are in docs/planning.md).
    assert len(planned) >= 0.2 * len(cases), (len(planned), len(cases))
    assert len(handed) >= 0.5 * len(planned), (len(handed), len(planned))
    seeds = [item * count + k for k in range(len(handed))]
    outcome = _wider_check([p for _, p in handed], [c[0] for c, _ in handed], seeds)
    failures = [(c, p, o) for (c, p), o in zip(handed, outcome, strict=True) if o[0]]
    turning = sum(o[3] for o in outcome)
    undecided = sum(o[4] for o in outcome)
    pushes = sum(o[1] for o in outcome)
    print(f"cases {len(cases)}, ok by eqs. 2-7 {len(planned)}, handed out {len(handed)}, "
          f"pushes {pushes}, failed {sum(o[0] for o in outcome)}, "
          f"as planned but still turning {turning}, undecided {undecided}, worst "
          f"{max((o[2] for o in outcome), default=0.0):.3f} deg")
    # A push the simulator cannot decide is rare (item 0: none, at most 9 steps in a row at
    # the shortest length; the bound held in all 20 items of a 2,000-case run).
    assert undecided <= 0.001 * pushes, (undecided, pushes)
    # Without finger friction: no handed-out plan fails.
    frictionless = [f for f in failures if f[0][5] == 0]
    # With finger friction the check is a sample (docs/planning.md): a rare support outside
    # its family sent a push elsewhere before the factor-2 distance (0.9 % of the friction
    # plans' pushes, one plan of about seven per item); with the hubs 3 of about 3,000
    # friction pushes fail. Bounded, not zero.
    rubbing = [(c, o) for (c, _), o in zip(handed, outcome, strict=True) if c[5] > 0]
    failed_pushes = sum(o[0] for _, o in rubbing)
    assert failed_pushes <= 0.02 * sum(o[1] for _, o in rubbing), (failed_pushes, len(rubbing))
    assert sum(1 for _, o in rubbing if o[0]) <= max(1, 0.2 * len(rubbing))
    assert not frictionless, [
        (f"outline {c[0].vertices.round(3).tolist()} com {c[0].com} tool {c[1]} pose {c[2]} "
         f"uncertainty {c[3]} target {c[4]} mu {c[5]}: {o[0]} of {o[1]} pushes failed, "
         f"worst {o[2]:.2f} deg") for c, _, o in frictionless]
