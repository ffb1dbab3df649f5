"""Curves flattened to polylines: arcs, DXF bulges and Bézier curves within a chord tolerance.

Every vertex lies on the curve and no chord lies farther than the tolerance from it
(``docs/cad.md`` bounds the centre-of-mass error this gives): an arc's chords by their
sagitta, a Bézier curve's by its second derivative.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import InputError
from ..geometry import FloatArray

#: The most vertices one flattened curve may get (the outline may have MAX_VERTICES).
_MAX_CURVE_STEPS = 1_000_000
#: The largest step of a flattened arc (an arc of 120 degrees or more gets vertices).
_MAX_STEP = 2.0 * math.pi / 3.0


def arc_steps(radius: float, sweep: float, tol: float) -> int:
    """Chords of an arc of ``radius`` and ``sweep`` (radians) within ``tol`` of it.

    A chord over the angle δ lies r (1 − cos(δ/2)) = 2 r sin²(δ/4) from the arc at most
    (its sagitta), so δ ≤ 4 asin(√(tol / 2r)) keeps every chord within ``tol``; no step
    exceeds 120°.
    """
    if not radius > 0:
        return 1
    step = min(4.0 * math.asin(min(1.0, math.sqrt(tol / (2.0 * radius)))), _MAX_STEP)
    return _steps(abs(sweep) / step - 1e-12, tol)


def _steps(n: float, tol: float) -> int:
    """``ceil(n)`` steps, at least 1, refused when a curve would get too many vertices."""
    if not n <= _MAX_CURVE_STEPS:
        raise InputError("--chord-tol-mm", tol, "a tolerance that flattens each curve to "
                         f"at most {_MAX_CURVE_STEPS} vertices")
    return max(1, math.ceil(n))


def flatten_arc(centre: Any, radius: float, start: float, sweep: float,
                tol: float) -> FloatArray:
    """The vertices of an arc flattened within ``tol``: shape (n + 1, 2), on the circle.

    The arc starts at the angle ``start`` and turns by ``sweep`` (radians, positive
    counter-clockwise); the chords are equal, :func:`arc_steps` of them.
    """
    n = arc_steps(radius, sweep, tol)
    t = start + sweep * np.arange(n + 1) / n
    c = np.asarray(centre, dtype=float)
    return np.column_stack([c[0] + radius * np.cos(t), c[1] + radius * np.sin(t)])


def bezier_steps(control: Any, tol: float) -> int:
    """Equal parameter steps that keep a Bézier curve's chords within ``tol`` of it.

    A chord over a parameter step h lies at most h² max|B''| / 8 from the curve; for a
    curve of degree d, |B''| ≤ d (d − 1) max_i |P_i − 2 P_{i+1} + P_{i+2}|.
    """
    p = np.asarray(control, dtype=float)
    d = len(p) - 1
    if d < 2:
        return 1
    second = p[:-2] - 2.0 * p[1:-1] + p[2:]
    bound = d * (d - 1) * float(np.max(np.hypot(second[:, 0], second[:, 1])))
    return _steps(math.sqrt(bound / (8.0 * tol)), tol) if bound > 0 else 1


def _bulge_arc(p0: FloatArray, p1: FloatArray, bulge: float, tol: float,
               ) -> tuple[FloatArray, tuple[tuple[float, float], float], float]:
    """A DXF bulge segment from p0 to p1 flattened: its points, (centre, radius), length.

    The bulge is tan(θ/4) of the signed sweep θ; the centre lies (c/2) cot(θ/2) to the
    left of the chord's midpoint (c the chord's length).
    """
    theta = 4.0 * math.atan(bulge)
    d = p1 - p0
    c = float(np.hypot(*d))
    normal = np.array([-d[1], d[0]]) / c
    centre = (p0 + p1) / 2.0 + normal * (c / 2.0) / math.tan(theta / 2.0)
    radius = abs(c / (2.0 * math.sin(theta / 2.0)))
    start = math.atan2(p0[1] - centre[1], p0[0] - centre[0])
    pts = flatten_arc(centre, radius, start, theta, tol)
    pts[0], pts[-1] = p0, p1  # the ends exactly as drawn
    return pts, ((float(centre[0]), float(centre[1])), radius), radius * abs(theta)

