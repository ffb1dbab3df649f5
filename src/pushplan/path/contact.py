"""Discs swept along a straight line against a polygon: where each first touches it.

The geometry under the path's first contact, its earliest possible contact over the
uncertainty set and the grasp's closing fingers (:func:`sweep_contact`, vectorised over
discs, placed outlines and directions).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ..geometry import FloatArray


class SweepHit(NamedTuple):
    """Where discs moving in a straight line first touch a polygon (arrays over the discs).

    Attributes
    ----------
    travel : ndarray, shape (k,)
        Distance moved until contact (inf: never).
    edge : ndarray of int, shape (k,)
        The touched edge (from vertex ``edge`` to ``edge + 1``), −1 for a vertex contact or
        none.
    vertex : ndarray of int, shape (k,)
        The touched vertex, −1 for an edge contact or none.
    point : ndarray, shape (k, 2)
        The contact point on the outline.
    normal : ndarray, shape (k, 2)
        The outline's outward unit normal at the contact (towards the disc's centre).
    """

    travel: FloatArray
    edge: np.ndarray
    vertex: np.ndarray
    point: FloatArray
    normal: FloatArray


def sweep_contact(polygon: ArrayLike, centres: ArrayLike, radius: float,
                  direction: ArrayLike) -> SweepHit:
    """Move discs of ``radius`` along ``direction`` and find where each first meets a polygon.

    A disc touches a straight edge when its centre reaches the edge moved outwards by the
    radius, and a vertex when its centre comes within the radius of it; the first of these
    along the motion is the contact. Discs that already overlap the outline are not
    detected (start them outside). Leading dimensions broadcast (many placed outlines, or
    many directions, in one call).

    Parameters
    ----------
    polygon : array_like, shape (..., n, 2)
        A simple polygon, counter-clockwise (as :attr:`pushplan.part.Part.vertices`).
    centres : array_like, shape (..., k, 2) or (2,)
        The discs' centres at the start.
    radius : float
        The discs' radius (0: points).
    direction : array_like, shape (..., 2)
        The direction of motion (any length > 0).

    Returns
    -------
    SweepHit
        Arrays of shape (..., k) (points and normals (..., k, 2)).

    Examples
    --------
    >>> hit = sweep_contact([(0, 0), (10, 0), (10, 10), (0, 10)], [(5, -5)], 1.0, (0, 1))
    >>> float(hit.travel[0]), int(hit.edge[0])
    (4.0, 0)
    """
    p0 = np.asarray(polygon, dtype=float)
    c0 = np.asarray(centres, dtype=float)
    if c0.ndim == 1:
        c0 = c0[None, :]
    d = np.asarray(direction, dtype=float)
    u0 = d / np.hypot(d[..., 0], d[..., 1])[..., None]
    lead = np.broadcast_shapes(p0.shape[:-2], c0.shape[:-2], u0.shape[:-1])
    p = np.broadcast_to(p0, lead + p0.shape[-2:])
    c = np.broadcast_to(c0, lead + c0.shape[-2:])
    u = np.broadcast_to(u0, lead + (2,))
    xr = np.stack([u[..., 1], -u[..., 0]], axis=-1)  # to the right of the motion

    def along(q: FloatArray, axis: FloatArray) -> FloatArray:
        return np.asarray(np.einsum("...ji,...i->...j", q, axis))

    px, py = along(p, xr), along(p, u)  # (..., n)
    cx, cy = along(c, xr), along(c, u)  # (..., k)
    r = float(radius)
    size = float(np.max(np.ptp(p0.reshape(-1, 2), axis=0)))
    tol = 1e-9 * max(size, 1.0)
    # Vertices: the centre's line passes within r of the vertex.
    dx = px[..., None, :] - cx[..., :, None]  # (..., k, n)
    h2 = r * r - dx * dx
    tv = np.where(h2 >= 0.0, py[..., None, :] - np.sqrt(np.maximum(h2, 0.0))
                  - cy[..., :, None], np.inf)
    # Edges: the outer side of each edge, moved out by r, met while moving against its normal.
    nxt = np.roll(p, -1, axis=-2)
    e = nxt - p
    length = np.hypot(e[..., 0], e[..., 1])
    n_out = np.stack([e[..., 1], -e[..., 0]], axis=-1) / length[..., None]
    facing = np.einsum("...ni,...i->...n", n_out, u) < 0.0
    ao, bo = p + r * n_out, nxt + r * n_out
    aox, aoy, box, boy = along(ao, xr), along(ao, u), along(bo, xr), along(bo, u)
    span = box - aox
    ok_edge = facing & (span != 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (cx[..., :, None] - aox[..., None, :]) / np.where(ok_edge, span, 1.0)[..., None, :]
        te = np.where(ok_edge[..., None, :] & (s >= 0.0) & (s <= 1.0),
                      aoy[..., None, :] + s * (boy - aoy)[..., None, :] - cy[..., :, None],
                      np.inf)
    tv = np.where(tv >= -tol, tv, np.inf)
    te = np.where(te >= -tol, te, np.inf)
    iv = np.argmin(tv, axis=-1)
    ie = np.argmin(te, axis=-1)
    bv = np.take_along_axis(tv, iv[..., None], axis=-1)[..., 0]
    be = np.take_along_axis(te, ie[..., None], axis=-1)[..., 0]
    use_edge = be <= bv
    travel = np.maximum(np.where(use_edge, be, bv), 0.0)
    hit = np.isfinite(travel)
    edge = np.where(hit & use_edge, ie, -1)
    vertex = np.where(hit & ~use_edge, iv, -1)
    at = c + np.where(hit, travel, 0.0)[..., None] * u[..., None, :]

    def pick(q: FloatArray, idx: np.ndarray) -> FloatArray:
        full = np.broadcast_to(idx[..., None], idx.shape + (2,))
        return np.asarray(np.take_along_axis(q, full, axis=-2))

    rad = at - pick(p, iv)
    nr = np.hypot(rad[..., 0], rad[..., 1])[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        vn = np.where(nr > 0, rad / np.where(nr > 0, nr, 1.0), -u[..., None, :])
    normal = np.where(use_edge[..., None], pick(n_out, ie), vn)
    point = np.where(hit[..., None], at - r * normal, np.nan)
    normal = np.where(hit[..., None], normal, np.nan)
    return SweepHit(travel, edge, vertex, point, normal)
