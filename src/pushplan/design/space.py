"""The search space of a tool design: the finger positions M = (x, y), N = (−x, −y) in G at
γ = 0 (:func:`tool_from_m`), their bounds (:func:`check_bounds`: the spread |M − N| and
the heights |N_y| = |M_y|), the grid of spreads (:func:`spread_grid`) and the compass
search's steps (:data:`REFINE_STEPS`).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..geometry import check_finite
from ..tool import Tool

#: The compass search's steps in x and y of M (mm); the spread changes by twice as much.
REFINE_STEPS = (1.0, 0.5, 0.2, 0.1)


def tool_from_m(x: float, y: float, finger_radius: float = 0.0) -> Tool:
    """The design's tool: M = (x, y), N = (−x, −y) in G at γ = 0."""
    return Tool((0.0 - x, 0.0 - y), (x, y), 0.0, finger_radius)  # (0.0 - 0.0: no −0.0)


def check_bounds(spread: tuple[float, float], height: float, finger_radius: float,
                 step: float) -> tuple[float, float, float, float, float]:
    """The search's bounds checked: (spread MIN, MAX, height, finger radius, grid step), or
    :class:`InputError` naming the parameter (``spread``, ``height``, ``finger_radius``,
    ``spread_step``)."""
    try:
        lo, hi = spread
    except (TypeError, ValueError):
        raise InputError("spread", spread, "two numbers MIN,MAX (mm)") from None
    lo = check_finite("spread", lo)
    hi = check_finite("spread", hi)
    if not 0 < lo <= hi:
        raise InputError("spread", f"{lo:g},{hi:g}", "0 < MIN <= MAX (mm)")
    h = check_finite("height", height)
    if h < 0:
        raise InputError("height", height, "a height bound >= 0 (mm)")
    r = check_finite("finger_radius", finger_radius)
    if r < 0:
        raise InputError("finger_radius", finger_radius, "a radius >= 0 (mm)")
    if 2 * r > lo:
        raise InputError("finger_radius", finger_radius,
                         f"a radius of at most half the smallest spread ({lo / 2:g} mm)")
    st = check_finite("spread_step", step)
    if st <= 0:
        raise InputError("spread_step", step, "a grid step > 0 (mm)")
    return lo, hi, h, r, st


def spread_grid(spread: tuple[float, float], height: float, step: float,
                ) -> list[list[tuple[float, float]]]:
    """The grid's candidates M = (x, y), one row per spread (every ``step`` from the lower
    bound), at the heights −``height``, 0, +``height`` (x rounded to 0.1 mm)."""
    lo, hi = spread
    rows = []
    for s in np.arange(lo, hi + 1e-9, step):
        row = []
        for y in sorted({-height, 0.0, height}):
            if s / 2 > abs(y):
                q = (round(math.sqrt((s / 2) ** 2 - y * y), 1), round(y, 1))
                if lo - 1e-9 <= 2 * math.hypot(*q) <= hi + 1e-9 and q not in row:
                    row.append(q)
        if row:
            rows.append(row)
    return rows
