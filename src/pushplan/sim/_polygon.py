"""Vectorised polygon queries for the simulator: area, inside test, nearest boundary point.

Polygons are arrays of vertices, shape (V, 2), counter-clockwise. Batches of polygons with
different vertex counts are stored as :class:`Edges`, padded with degenerate edges that
every function here ignores.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ..geometry import FloatArray

__all__ = ["signed_area", "area_centroid", "ccw", "inside", "Edges", "edges",
           "nearest_on_boundary"]


def signed_area(poly: ArrayLike) -> FloatArray:
    """Signed area (positive counter-clockwise) of polygons (..., V, 2), shape (...)."""
    p = np.asarray(poly, dtype=float)
    q = np.roll(p, -1, axis=-2)
    return np.asarray(0.5 * np.sum(p[..., 0] * q[..., 1] - q[..., 0] * p[..., 1], axis=-1))


def area_centroid(poly: ArrayLike) -> FloatArray:
    """The area centroid of one polygon (V, 2), shape (2,)."""
    p = np.asarray(poly, dtype=float)
    q = np.roll(p, -1, axis=0)
    c = p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]
    a = 0.5 * c.sum()
    return np.asarray(((p + q) * c[:, None]).sum(axis=0) / (6.0 * a))


def ccw(poly: ArrayLike) -> FloatArray:
    """The polygon (V, 2) in counter-clockwise order."""
    p = np.asarray(poly, dtype=float)
    return p if signed_area(p) > 0 else p[::-1].copy()


def inside(points: ArrayLike, poly: ArrayLike) -> FloatArray:
    """Even-odd inside test of points (..., 2) against polygons (..., V, 2), bool (...).

    ``points`` may carry extra leading axes before the polygon's batch axes, e.g. points
    (M, P, 2) against polygons (M, 1, V, 2).
    """
    p = np.asarray(points, dtype=float)[..., None, :]
    a = np.asarray(poly, dtype=float)
    b = np.roll(a, -1, axis=-2)
    ay, by = a[..., 1], b[..., 1]
    py, px = p[..., 1], p[..., 0]
    straddle = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        xcross = a[..., 0] + (py - ay) * (b[..., 0] - a[..., 0]) / (by - ay)
    hits = straddle & (px < xcross)
    return np.asarray(np.count_nonzero(hits, axis=-1) % 2 == 1)


class Edges(NamedTuple):
    """Edge data of a batch of counter-clockwise polygons, each array (M, E, ...).

    Polygons with fewer edges are padded with degenerate edges (``length2 == 0``), which
    :func:`nearest_on_boundary` never picks.
    """

    start: FloatArray  #: (M, E, 2) first vertex of each edge
    vec: FloatArray  #: (M, E, 2) edge vector
    length2: FloatArray  #: (M, E) squared length
    normal: FloatArray  #: (M, E, 2) outward unit normal
    normal0: FloatArray  #: (M, E, 2) outward pseudo-normal at the first vertex
    normal1: FloatArray  #: (M, E, 2) outward pseudo-normal at the second vertex


def edges(polys: list[FloatArray]) -> Edges:
    """:class:`Edges` of counter-clockwise polygons (each (V, 2), consecutive vertices
    distinct)."""
    m = len(polys)
    e_max = max(len(p) for p in polys)
    start = np.zeros((m, e_max, 2))
    vec = np.zeros((m, e_max, 2))
    normal = np.zeros((m, e_max, 2))
    n0 = np.zeros((m, e_max, 2))
    n1 = np.zeros((m, e_max, 2))
    for i, p in enumerate(polys):
        v = len(p)
        ev = np.roll(p, -1, axis=0) - p
        ln = np.hypot(ev[:, 0], ev[:, 1])
        nr = np.stack([ev[:, 1], -ev[:, 0]], axis=-1) / ln[:, None]
        # A vertex's pseudo-normal: the sum of its two edges' normals.
        vn = nr + np.roll(nr, 1, axis=0)
        start[i, :v] = p
        vec[i, :v] = ev
        normal[i, :v] = nr
        n0[i, :v] = vn
        n1[i, :v] = np.roll(vn, -1, axis=0)
        start[i, v:] = p[-1]
    return Edges(start, vec, np.sum(vec * vec, axis=-1), normal, n0, n1)


def nearest_on_boundary(points: ArrayLike, ed: Edges,
                        ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Nearest boundary point of polygons to points, with the outward normal.

    Parameters
    ----------
    points : array_like, shape (M, P, 2)
        P query points per polygon.
    ed : Edges
        The M polygons.

    Returns
    -------
    signed_distance : ndarray, shape (M, P)
        Distance to the boundary, negative inside.
    nearest : ndarray, shape (M, P, 2)
        The nearest boundary point.
    normal : ndarray, shape (M, P, 2)
        Outward unit normal at the nearest point: along ``point − nearest`` outside, against
        it inside, and the edge's own normal where the point lies on the boundary.
    edge : ndarray of int, shape (M, P)
        Index of the edge holding the nearest point.
    at_vertex : ndarray of bool, shape (M, P)
        The nearest point is a vertex and the point lies off the boundary (the normal is
        then radial and turns as the point moves).
    """
    p = np.asarray(points, dtype=float)
    a = ed.start[:, None]
    e = ed.vec[:, None]
    ee = ed.length2[:, None]
    rel = p[:, :, None, :] - a  # (M, P, E, 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (rel[..., 0] * e[..., 0] + rel[..., 1] * e[..., 1]) / ee
    t = np.clip(np.nan_to_num(t, nan=0.0), 0.0, 1.0)
    dx = rel[..., 0] - t * e[..., 0]
    dy = rel[..., 1] - t * e[..., 1]
    d2 = np.where(ee > 0, dx * dx + dy * dy, np.inf)
    k = np.argmin(d2, axis=-1)  # (M, P)
    mi = np.arange(p.shape[0])[:, None]
    pi = np.arange(p.shape[1])[None, :]
    tk = t[mi, pi, k]
    diff = np.stack([dx[mi, pi, k], dy[mi, pi, k]], axis=-1)  # point − nearest
    dist = np.sqrt(d2[mi, pi, k])
    nrm_e = ed.normal[mi, k]
    at0 = tk <= 0.0
    at1 = tk >= 1.0
    side = np.where(at0[..., None], ed.normal0[mi, k],
                    np.where(at1[..., None], ed.normal1[mi, k], nrm_e))
    outside = np.sum(diff * side, axis=-1) >= 0.0
    sign = np.where(outside, 1.0, -1.0)
    scale = np.max(np.abs(ed.start), axis=(1, 2))[:, None]
    on_edge = dist <= 1e-12 * np.maximum(scale, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        radial = sign[..., None] * diff / dist[..., None]
    normal = np.where(on_edge[..., None], nrm_e, radial)
    near = p - diff
    at_vertex = (at0 | at1) & ~on_edge
    return sign * dist, near, normal, k, at_vertex
