"""Random ``ok`` plans pushed in MuJoCo from their worst poses (the soundness issue).

Cases are drawn from the soundness family of ``tests/property/test_soundness.py`` (convex
and non-convex parts, point and round fingers, μ_c = 0 and 0.3) and handed out as ``plan``
does by the paper's method: :func:`~pushplan.planning.plan_push`, then the check in the own
simulator (:func:`~pushplan.sim.verify.verify_plans`). For every plan handed out, its worst
pose is the one of the eight corners of its uncertainty box whose push, in the own
simulator under uniform pressure, ends farthest from the plan's orientation (ties: the
longest settle distance). MuJoCo (``sim/mujoco.py``: an independent contact solver and
integrator) pushes that pose along the plan's path, at the plan's own distance, on the
same uniform support (MuJoCo's own tilted-uniform support cannot put its centre at a CoM
that lies in a non-convex part's notch). It must end as planned: the corner between the
fingers, at the plan's final orientation within the check's band plus 1° (the two engines
agree to 0.04° on Table I, ``docs/mujoco.md``; the band is eq. 17's rest interval with
finger friction).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from tests.property.test_soundness import KINDS, _plan, draw_case

from pushplan.geometry import Pose, wrap_angle
from pushplan.sim.capture import ORIENTATION_TOLERANCE
from pushplan.sim.montecarlo import simulate_parallel
from pushplan.sim.plan_scene import scene_from_plan
from pushplan.sim.pressure import make_pressure
from pushplan.sim.quasistatic import SimSettings
from pushplan.sim.verify import _allowed, verification_poses, verify_plans

#: Plans pushed in MuJoCo per run, in ITEMS test items.
PLANS = 100
ITEMS = 4
#: At most this many cases are drawn per item to find its plans (about one in four is
#: handed out).
DRAWS = 600
ENGINE_TOLERANCE = math.radians(1.0)


def _handed_out(item: int, want: int):
    rng = np.random.default_rng(1_000 + item)
    handed, drawn = [], 0
    while len(handed) < want and drawn < DRAWS:
        planned = []
        for _ in range(40):
            case = draw_case(rng, KINDS[drawn % len(KINDS)])
            drawn += 1
            plan = None if case is None else _plan(case)
            if case is not None and plan is not None and plan.ok:
                planned.append((case[0], plan))
        checked = verify_plans([p for _, p in planned], [c for c, _ in planned],
                               shorten=True)
        handed += [(part, plan) for (part, _), plan in zip(planned, checked, strict=True)
                   if plan.ok]
    assert len(handed) >= want, (len(handed), drawn)
    return handed[:want]


def _worst_scenes(handed):
    """Each plan's push from its worst box corner (module docstring)."""
    scenes = []
    for part, plan in handed:
        pc = part.corner(plan.corner_index, plan.finger_radius)
        base = replace(scene_from_plan(plan, part,
                                       pressure=make_pressure("uniform", part.outline,
                                                              part.com)),
                       corner_index=pc.index)
        scenes.append([replace(base, part_pose=Pose(*map(float, q)))
                       for q in verification_poses(plan, 0)])
    flat = [s for group in scenes for s in group]
    out = simulate_parallel(flat, SimSettings(), stop_early=True)
    worst = []
    for k, ((_, plan), group) in enumerate(zip(handed, scenes, strict=True)):
        rows = slice(8 * k, 8 * k + 8)
        err = np.abs(np.asarray(wrap_angle(out["pose"][rows, 2] - plan.final_pose.theta)))
        settle = np.nan_to_num(out["settle"][rows], nan=np.inf)
        j = int(np.lexsort((settle, err))[-1])
        worst.append(group[j])
    return worst


@pytest.mark.mujoco
@pytest.mark.slow
@pytest.mark.parametrize("item", range(ITEMS))
def test_random_ok_plans_work_in_mujoco_from_their_worst_poses(item: int) -> None:
    from pushplan.sim.mujoco import run_pushes

    handed = _handed_out(item, PLANS // ITEMS)
    scenes = _worst_scenes(handed)
    outcomes = run_pushes(scenes, workers=1, progress=False)
    bad = []
    for (part, plan), scene, o in zip(handed, scenes, outcomes, strict=True):
        lo, hi = _allowed(plan, part, ORIENTATION_TOLERANCE)
        err = float(wrap_angle(o.final_pose.theta - plan.final_pose.theta))
        if not (o.success and lo - ENGINE_TOLERANCE <= err <= hi + ENGINE_TOLERANCE):
            bad.append((part.vertices.round(3).tolist(), part.com, plan.finger_n,
                        plan.finger_m, plan.finger_radius, plan.mu_contact,
                        scene.part_pose, o.success, math.degrees(err)))
    assert not bad, bad
