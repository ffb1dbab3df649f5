"""The designed tool's plans pushed in MuJoCo, the independent physics engine: each part's
checked plan from the 8 corners of its uncertainty box (:func:`check_mujoco`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

from ..geometry import Pose, wrap_angle
from ..part import Part
from .result import MujocoCheck, ToolScore


def check_mujoco(score: ToolScore, parts: Sequence[Part], *,
                 tolerance: float = math.radians(0.5), speed: float = 100.0,
                 workers: int | None = None, progress: bool | None = None,
                 ) -> tuple[MujocoCheck, ...]:
    """Each part's checked plan pushed in MuJoCo from the 8 corners of its uncertainty box
    (OPERATING_FRACTION of the tolerated one), the plan's push distance, ``speed`` mm/s.

    A push is captured when the planned corner ends between the fingers
    (:func:`pushplan.sim.mujoco.run_pushes`' success) and the part has settled; the worst
    error is the largest |ϑ_end − ϑ_planned| of the captured pushes (inf when one was not).
    """
    from ..sim.mujoco import MujocoSettings, run_pushes
    from ..sim.plan_scene import scene_from_plan
    from ..sim.verify import verification_poses

    by_name = {p.name: p for p in parts}
    scenes = []
    owners = []
    for pd in score.parts:
        if pd.plan is None:
            continue
        part = by_name[pd.part]
        pc = part.corner(pd.plan.corner_index, pd.plan.finger_radius)
        base = replace(scene_from_plan(pd.plan, part, speed=speed), corner_index=pc.index)
        for q in verification_poses(pd.plan, 0):
            scenes.append(replace(base, part_pose=Pose(float(q[0]), float(q[1]),
                                                       float(q[2]))))
            owners.append(pd)
    outs = run_pushes(scenes, MujocoSettings(), workers=workers, progress=progress)
    result = []
    for pd in score.parts:
        mine = [(o, q) for o, q in zip(outs, owners, strict=True) if q is pd]
        captured = 0
        worst = 0.0
        for o, q in mine:
            assert q.plan is not None
            ok = o.success and math.isfinite(o.settle_distance)
            err = abs(float(wrap_angle(o.final_pose.theta - q.plan.final_pose.theta)))
            if ok:
                captured += 1
                worst = max(worst, err)
            else:
                worst = math.inf
        result.append(MujocoCheck(pd.part, len(mine), captured,
                                  worst if mine else math.inf, tolerance))
    return tuple(result)
