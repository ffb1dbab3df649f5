"""The best finger placement for a family of parts (the open question of Balorda & Bajd 1994, §I).

"What is the optimal finger spread? What is the best finger position?" :func:`design_tool`
searches the two finger positions N, M in G for the tool that tolerates the most pose
uncertainty over every part of a family (``docs/design.md``).

**A part's scale.** For a tool and a part, :func:`pushplan.planning.plan_push` plans every
convex corner at its eq. (16) rotation γ in the paper's region (eqs. 2–7), for the part at
the reference pose (0, 0, 0) of its file's frame with the reference uncertainty
``REFERENCE_UNCERTAINTY`` (±1 mm, ±1 mm, ±1°), ψ free; a corner's scale is how many times
that box fits (``PushPlan.scale``, capped at ``SCALE_MAX``). The part's scale is that of its
best corner among those whose plan, at ``OPERATING_FRACTION`` of the tolerated box, **passes
a check in the own simulator** (:func:`pushplan.sim.verify.verify_plan`; in the search the
box's 8 corners under the supports ``CHECK_MODELS``, 24 pushes): eqs. 2–7 alone are not a
proof (``docs/planning.md``; Table I row 8's corner 4 fits 6.7 times with any tool and fails
a third of its pushes even at half of that). The designed tool's and the baseline's parts
are then checked as ``pushplan plan`` checks a plan (96 pushes, six supports). The scale
does not depend on the part's pose: the planner chooses ψ, the tool's lateral offset and
its start, and moving both fingers together changes no scale (translation in G; tested).

**The objective** is leximin: the worst part's scale first, then the next worst, and so on
(several tools often share the worst part's scale).

**The variables.** M = (x, y), N = (−x, −y) in G at γ = 0 on a 0.1 mm grid: the spread
|M − N| within ``spread`` and the heights |N_y| = |M_y| <= ``height``. The lateral offset
(N_x + M_x)/2 and the common height (N_y + M_y)/2 are zero: they change no scale.

**The optimiser** (deterministic, no random numbers): a grid of spreads every
``spread_step``, each at the heights −``height``, 0, +``height``, then a compass search in
(x, y) with steps 1, 0.5, 0.2 and 0.1 mm from the grid's best. Among any set of candidates
the best is found exactly by best-first search: a candidate's eqs. 2–7 scales bound its
checked ones from above (a check can only move a part to a worse corner), so candidates are
checked in the order of their bound until the best checked one is at least every other's
bound. The Pareto front is the best checked tool of each spread of the grid.

The design lives in one module per concept, all re-exported here:

- :mod:`.result`: what a design finds (:class:`CornerScale`, :class:`PartDesign`,
  :class:`ToolScore`, :class:`ParetoPoint`, :class:`MujocoCheck`, :class:`DesignResult`);
- :mod:`.space`: the variables and their bounds (:func:`tool_from_m`, :func:`check_bounds`,
  :func:`spread_grid`, :data:`REFINE_STEPS`);
- :mod:`.evaluation`: a part's scales in eqs. 2–7 (:func:`corner_scales`) and the check in
  the own simulator (:func:`check_corners`), at the reference box and pose;
- :mod:`.search`: the best-first and compass search (:func:`design_tool`,
  :func:`score_tool`);
- :mod:`.mujoco_check`: the plans pushed in MuJoCo (:func:`check_mujoco`).
"""

from __future__ import annotations

from .evaluation import (
    CHECK_MODELS,
    OPERATING_FRACTION,
    REFERENCE_POSE,
    REFERENCE_UNCERTAINTY,
    check_corners,
    corner_scales,
)
from .evaluation import REFERENCE_CLEARANCE as REFERENCE_CLEARANCE
from .evaluation import REFERENCE_SPEED as REFERENCE_SPEED
from .mujoco_check import check_mujoco
from .result import CornerScale, DesignResult, MujocoCheck, ParetoPoint, PartDesign, ToolScore
from .search import design_tool, score_tool
from .space import REFINE_STEPS, check_bounds, spread_grid, tool_from_m

__all__ = [
    "REFERENCE_UNCERTAINTY",
    "REFERENCE_POSE",
    "OPERATING_FRACTION",
    "CHECK_MODELS",
    "REFINE_STEPS",
    "CornerScale",
    "PartDesign",
    "ToolScore",
    "ParetoPoint",
    "MujocoCheck",
    "DesignResult",
    "design_tool",
    "corner_scales",
    "score_tool",
    "tool_from_m",
    "check_corners",
    "spread_grid",
    "check_bounds",
    "check_mujoco",
]
