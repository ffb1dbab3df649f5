"""Planar geometry helpers: angles, rotations, frames and poses.

Arrays in, arrays out: points have shape ``(..., 2)`` and angles shape ``(...)``; every
function broadcasts like a numpy ufunc. Angles are radians, counter-clockwise positive.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InputError

__all__ = [
    "unit",
    "rotate",
    "cross2",
    "wrap_angle",
    "check_finite",
    "check_point",
    "check_coordinates",
    "MAX_COORDINATE",
    "Pose",
    "first_hits",
    "box_samples",
]

FloatArray = NDArray[np.float64]


def unit(angle: ArrayLike) -> FloatArray:
    """The unit vector ``(cos a, sin a)`` (the paper's angle vector, after eq. 5).

    Parameters
    ----------
    angle : array_like, shape (...)

    Returns
    -------
    ndarray, shape (..., 2)

    Examples
    --------
    >>> unit(0.0)
    array([1., 0.])
    """
    a = np.asarray(angle, dtype=float)
    return np.stack([np.cos(a), np.sin(a)], axis=-1)


def rotate(points: ArrayLike, angle: ArrayLike) -> FloatArray:
    """Rotate points about the origin by ``angle`` (counter-clockwise positive).

    Parameters
    ----------
    points : array_like, shape (..., 2)
    angle : array_like, shape (...)

    Returns
    -------
    ndarray, shape (..., 2)

    Examples
    --------
    >>> rotate([1.0, 0.0], np.pi / 2).round(12)
    array([0., 1.])
    """
    p = np.asarray(points, dtype=float)
    a = np.asarray(angle, dtype=float)
    c, s = np.cos(a), np.sin(a)
    x, y = p[..., 0], p[..., 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1)


def cross2(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """The z component of the cross product of planar vectors, shape (...)."""
    u = np.asarray(a, dtype=float)
    v = np.asarray(b, dtype=float)
    return np.asarray(u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0])


def wrap_angle(angle: ArrayLike) -> FloatArray:
    """Wrap angles to ``[-pi, pi)``."""
    a = np.asarray(angle, dtype=float)
    return np.asarray((a + np.pi) % (2.0 * np.pi) - np.pi)


def check_finite(name: str, value: Any) -> float:
    """Return ``value`` as a finite float or raise :class:`InputError` naming ``name``."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(name, value, "a number") from None
    if not math.isfinite(x):
        raise InputError(name, value, "a finite number")
    return x


def check_point(name: str, value: Any) -> tuple[float, float]:
    """Return ``value`` as a pair of finite floats or raise :class:`InputError`.

    Coordinates must not exceed :data:`MAX_COORDINATE` in magnitude.
    """
    if type(value) is tuple and len(value) == 2 and all(type(v) is float for v in value):
        # The common case (a pair made by pushplan itself), without an array.
        x, y = value
        if math.isfinite(x) and math.isfinite(y) and max(abs(x), abs(y)) <= MAX_COORDINATE:
            return (x, y)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(name, value, "two numbers x,y") from None
    if arr.shape != (2,):
        raise InputError(name, value, "two numbers x,y")
    if not np.all(np.isfinite(arr)):
        raise InputError(name, value, "two finite numbers x,y")
    check_coordinates(name, arr)
    return (float(arr[0]), float(arr[1]))


#: The largest coordinate magnitude accepted (any length unit): squares and products of
#: coordinates (areas, moments, eq. 16's d products) must stay far from overflow, and a part
#: of this size relative to its features is nonsense anyway.
MAX_COORDINATE = 1e100


def check_coordinates(name: str, points: NDArray[np.float64]) -> None:
    """Raise :class:`InputError` if a finite coordinate exceeds :data:`MAX_COORDINATE`."""
    if points.size and float(np.max(np.abs(points))) > MAX_COORDINATE:
        raise InputError(name, points.tolist(), f"coordinates of magnitude at most "
                         f"{MAX_COORDINATE:g}")


@dataclass(frozen=True)
class Pose:
    """A planar pose: position ``(x, y)`` and orientation ``theta`` (radians).

    A pose maps local coordinates ``p`` to ``R(theta) p + (x, y)``.
    """

    x: float
    y: float
    theta: float

    def apply(self, points: ArrayLike) -> FloatArray:
        """Map local points, shape (..., 2), to the outer frame."""
        return np.asarray(rotate(points, self.theta) + np.array([self.x, self.y]))

    def inverse_apply(self, points: ArrayLike) -> FloatArray:
        """Map outer-frame points, shape (..., 2), to local coordinates."""
        p = np.asarray(points, dtype=float) - np.array([self.x, self.y])
        return rotate(p, -self.theta)

    def inverse(self) -> Pose:
        """The inverse pose: ``self.compose(self.inverse())`` is the identity.

        Its angle is ``-theta`` (exactly, as given: :meth:`compose` wraps); its matrix is the
        inverse of :meth:`matrix`.

        Examples
        --------
        >>> q = Pose(1.0, 2.0, 0.5).inverse()
        >>> np.allclose(q.matrix() @ Pose(1.0, 2.0, 0.5).matrix(), np.eye(3))
        True
        """
        q = rotate([-self.x, -self.y], -self.theta)
        return Pose(float(q[0]), float(q[1]), -self.theta)

    def compose(self, other: Pose) -> Pose:
        """The pose ``self * other`` (apply ``other`` first, then ``self``); its angle is
        wrapped to ``[-pi, pi)``, and its matrix is ``self.matrix() @ other.matrix()``."""
        p = self.apply([other.x, other.y])
        theta = self.theta + other.theta
        if not -np.pi <= theta < np.pi:  # (an angle in range keeps its every bit)
            theta = float(wrap_angle(theta))
        return Pose(float(p[0]), float(p[1]), theta)

    def matrix(self) -> FloatArray:
        """The 3×3 homogeneous transform ``[[R(theta), (x, y)], [0, 0, 1]]``, shape (3, 3):
        it maps ``(px, py, 1)`` to ``apply((px, py))`` with its 1.

        Examples
        --------
        >>> Pose(1.0, 2.0, 0.0).matrix()
        array([[1., 0., 1.],
               [0., 1., 2.],
               [0., 0., 1.]])
        """
        c, s = np.cos(self.theta), np.sin(self.theta)
        return np.array([[c, 0.0 - s, self.x], [s, c, self.y], [0.0, 0.0, 1.0]], dtype=float)


def first_hits(outlines: ArrayLike, xs: ArrayLike) -> tuple[NDArray[np.int64], FloatArray]:
    """Vertical rays ``x = xs`` going +y against polygons: the lowest hit and its edge.

    Parameters
    ----------
    outlines : array_like, shape (S, n, 2)
        S polygons of n vertices each (edge k runs from vertex k to vertex k + 1).
    xs : array_like, shape (F,)
        The rays' x.

    Returns
    -------
    edge : ndarray of int, shape (S, F)
        The edge each ray meets first (lowest y), −1 where it misses.
    y : ndarray, shape (S, F)
        The height of that hit (inf where it misses).

    Examples
    --------
    >>> sq = [[(0.0, 1.0), (2.0, 1.0), (2.0, 3.0), (0.0, 3.0)]]
    >>> edge, y = first_hits(sq, [1.0, 5.0])
    >>> edge.tolist(), y.tolist()
    ([[0, -1]], [[1.0, inf]])
    """
    a = np.asarray(outlines, dtype=float)
    b = np.roll(a, -1, axis=1)
    x = np.asarray(xs, dtype=float)
    ax_, bx_ = a[:, :, 0], b[:, :, 0]
    lo, hi = np.minimum(ax_, bx_)[:, None, :], np.maximum(ax_, bx_)[:, None, :]
    # Only the edges a ray crosses are intersected (a fine outline has thousands of edges,
    # a ray crosses a few).
    s, f, k = np.nonzero((lo <= x[None, :, None]) & (x[None, :, None] <= hi)
                         & (ax_ != bx_)[:, None, :])
    xa, xb = ax_[s, k], bx_[s, k]
    t = (x[f] - xa) / (xb - xa)
    y = a[s, k, 1] + t * (b[s, k, 1] - a[s, k, 1])
    shape = (a.shape[0], x.shape[0])
    edge = np.full(shape, -1, dtype=np.int64)
    ymin = np.full(shape, np.inf)
    # The lowest hit per ray; among equal heights the first edge (as argmin would).
    order = np.lexsort((k, y, f, s))
    s, f, k, y = s[order], f[order], k[order], y[order]
    first = np.ones(len(s), dtype=bool)
    first[1:] = (s[1:] != s[:-1]) | (f[1:] != f[:-1])
    edge[s[first], f[first]] = k[first]
    ymin[s[first], f[first]] = y[first]
    return edge, ymin


def box_samples(pose: Pose, unc: tuple[float, float, float], num: int = 21) -> FloatArray:
    """Poses (x, y, θ), shape (k, 3), spanning the pose uncertainty box ``pose ± unc``: its
    lateral corners and centre × ``num`` orientations from θ − ε_θ to θ + ε_θ."""
    ex, ey, et = unc
    th = pose.theta + np.linspace(-et, et, num if et > 0 else 1)
    corners = np.array([[0, 0], [-ex, -ey], [-ex, ey], [ex, -ey], [ex, ey]], dtype=float)
    xy = np.array([pose.x, pose.y]) + corners
    out = np.empty((len(th), len(xy), 3))
    out[..., 0] = xy[None, :, 0]
    out[..., 1] = xy[None, :, 1]
    out[..., 2] = th[:, None]
    return out.reshape(-1, 3)
