"""The tool rotation γ of each corner as the planner uses it (Balorda & Bajd 1994, eq. 16).

:func:`_rotations` gives eq. (16)'s most symmetric γ for each corner whose facets can hold
both fingers (:func:`~pushplan.mechanics.symmetry.best_tool_rotations`), and
:func:`clear_rest_rotation` the γ whose stable rest (eqs. 13–15) also keeps both contacts
clear of the facets' ends, where the most symmetric one hangs the part on a vertex (gap (a)
of ``docs/planning.md``). Both :func:`~pushplan.planning.plan_push` and the capture sets
(:mod:`pushplan.sim.capture`) rest on them.
"""

from __future__ import annotations

import math

import numpy as np

from .capture_set import REST_MARGIN, fingers_clear
from .geometry import rotate
from .mechanics.stage3 import analyze_stage3, stable_final_orientations
from .mechanics.symmetry import (
    MIN_DOMAIN,
    RotationStatus,
    ToolRotationResult,
    best_tool_rotations,
    signed_symmetry,
)
from .part import PartCorner
from .tool import Tool

__all__ = ["clear_rest_rotation"]

#: A fine grid of tool rotations over (−π/2, π/2): :func:`clear_rest_rotation` searches half
#: as many by default.
_GAMMA_SAMPLES = 1801


def _rotations(usable: list[PartCorner], base: Tool) -> list[ToolRotationResult | None]:
    """Eq. (16)'s tool rotation for each corner; None for one whose facets are too short.

    Fingers |M − N| apart cannot both rest on facets whose reaches sum to less (the
    triangle inequality, at every γ): such a corner is "facet-too-short" without the
    tool-rotation search, which fine outlines (flattened arcs) would pay at every vertex.
    """
    spread = math.dist(base.n, base.m)
    short = [pc.reach_n[1] + pc.reach_m[1] < spread / (1.0 + 1e-9) for pc in usable]
    rotations = iter(best_tool_rotations([pc.corner for pc, s in zip(usable, short, strict=True)
                                      if not s], base))
    return [None if too_short else next(rotations) for too_short in short]


def clear_rest_rotation(pc: PartCorner, base: Tool, rot: ToolRotationResult,
                    samples: int = _GAMMA_SAMPLES // 2) -> ToolRotationResult:
    """Eq. (16) under the constraint that the rest stays clear of the facets' ends.

    Where the most symmetric γ puts a rest contact within REST_MARGIN of a facet's end
    (there the part hangs on a vertex: gap (a) of docs/planning.md), the γ with the
    smallest |d| among those whose stable rest keeps both contacts clear, on a grid of
    ``samples`` rotations over (−π/2, π/2); ``rot`` itself when there is none.
    """
    g = np.linspace(-math.pi / 2, math.pi / 2, samples + 2)[1:-1]
    corner = pc.corner
    d, width = signed_symmetry(g, corner.alpha, corner.com, base.n, base.m)
    ok = (width >= MIN_DOMAIN) & np.isfinite(d)
    order = np.flatnonzero(ok)[np.argsort(np.abs(d[ok]))][:200]
    if order.size == 0:
        return rot
    # Every candidate's rest in one closed-form call; a result only for the one chosen.
    ns = rotate(base.finger_n, g[order])
    ms = rotate(base.finger_m, g[order])
    theta = stable_final_orientations(corner, ns, ms)
    stable = np.isfinite(theta)
    clear = np.zeros(order.size, dtype=bool)
    if stable.any():
        clear[stable] = fingers_clear(pc, ns[stable], ms[stable], theta[stable], REST_MARGIN)
    if not clear.any():
        return rot
    k = int(order[np.argmax(clear)])
    s3 = analyze_stage3(corner, base.with_rotation(float(g[k])))
    return ToolRotationResult(RotationStatus.UNBALANCED, float(g[k]), float(d[k]),
                              s3.theta_f, s3, (), MIN_DOMAIN, "symmetry-facet-clear")
