"""Small polygon helpers for building simulation scenes.

A physics engine collides convex shapes only, so a non-convex part outline is cut into convex
pieces: ear clipping triangulates the simple polygon, and the Hertel–Mehlhorn pass then
removes every diagonal whose removal keeps both neighbours convex (at most four times the
optimal number of pieces). Points are ``(n, 2)`` arrays, counter-clockwise outlines; areas,
centroids and inside tests are those of :mod:`pushplan.part`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..geometry import FloatArray, cross2
from ..part import polygon_area

__all__ = [
    "counter_clockwise",
    "triangulate",
    "convex_pieces",
    "edge_distances",
]

_EPS = 1e-12


def counter_clockwise(outline: ArrayLike) -> FloatArray:
    """The outline as an ``(n, 2)`` array in counter-clockwise order."""
    p = np.asarray(outline, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 3:
        raise InputError("outline", outline, "at least three (x, y) vertices")
    a = polygon_area(p)
    if abs(a) <= _EPS:
        raise InputError("outline", outline, "a polygon with a non-zero area")
    return p if a > 0 else p[::-1].copy()


def _is_convex(a: FloatArray, b: FloatArray, c: FloatArray) -> bool:
    return float(cross2(b - a, c - b)) > _EPS


def _in_triangle(p: FloatArray, a: FloatArray, b: FloatArray, c: FloatArray) -> bool:
    d1 = float(cross2(b - a, p - a))
    d2 = float(cross2(c - b, p - b))
    d3 = float(cross2(a - c, p - c))
    return d1 >= -_EPS and d2 >= -_EPS and d3 >= -_EPS


def triangulate(outline: ArrayLike) -> list[tuple[int, int, int]]:
    """Ear-clipping triangulation of a simple counter-clockwise polygon.

    Returns the triangles as vertex-index triples, each counter-clockwise.
    """
    p = np.asarray(outline, dtype=float)
    idx = list(range(len(p)))
    tris: list[tuple[int, int, int]] = []
    guard = 0
    while len(idx) > 3:
        n = len(idx)
        for k in range(n):
            i0, i1, i2 = idx[(k - 1) % n], idx[k], idx[(k + 1) % n]
            a, b, c = p[i0], p[i1], p[i2]
            if not _is_convex(a, b, c):
                continue
            if any(_in_triangle(p[j], a, b, c) for j in idx if j not in (i0, i1, i2)):
                continue
            tris.append((i0, i1, i2))
            idx.pop(k)
            break
        else:
            # Only collinear or degenerate ears remain: drop a vertex that adds no area.
            flat = [k for k in range(n) if abs(float(cross2(p[idx[k]] - p[idx[k - 1]],
                                                          p[idx[(k + 1) % n]] - p[idx[k]])))
                    <= _EPS]
            if not flat:
                raise InputError("outline", p.tolist(), "a simple (non-self-intersecting) "
                                 "polygon")
            idx.pop(flat[0])
        guard += 1
        if guard > 10 * len(p) ** 2:  # pragma: no cover - defensive
            raise InputError("outline", p.tolist(), "a simple polygon")
    tris.append((idx[0], idx[1], idx[2]))
    return tris


def _convex_ring(p: FloatArray, ring: list[int]) -> bool:
    n = len(ring)
    return all(_is_convex(p[ring[k - 1]], p[ring[k]], p[ring[(k + 1) % n]]) or
               abs(float(cross2(p[ring[k]] - p[ring[k - 1]],
                                p[ring[(k + 1) % n]] - p[ring[k]]))) <= _EPS
               for k in range(n))


def _merge(r1: list[int], r2: list[int], u: int, v: int) -> list[int]:
    """Join two rings that share the edge u→v (in r1) / v→u (in r2)."""
    k1 = r1.index(u)
    rot1 = r1[k1 + 1:] + r1[:k1 + 1]  # ... ends with u, starts after u: begins with v
    k2 = r2.index(u)
    rot2 = r2[k2:] + r2[:k2]  # starts with u, ends with v
    # rot1 = [v, ..., u]; rot2 = [u, ..., v]; the union drops the shared endpoints once.
    return rot1[:-1] + rot2[:-1]


def convex_pieces(outline: ArrayLike) -> list[FloatArray]:
    """Cut a simple polygon into convex pieces (ear clipping + Hertel–Mehlhorn).

    Parameters
    ----------
    outline : array_like, shape (n, 2)

    Returns
    -------
    list of ndarray, each (k, 2), counter-clockwise
        A single piece (the outline itself) when the outline is convex.
    """
    p = counter_clockwise(outline)
    n = len(p)
    if _convex_ring(p, list(range(n))):
        return [p.copy()]
    rings = [list(t) for t in triangulate(p)]
    merged = True
    while merged:
        merged = False
        for i in range(len(rings)):
            for j in range(i + 1, len(rings)):
                r1, r2 = rings[i], rings[j]
                shared = None
                for k in range(len(r1)):
                    u, v = r1[k], r1[(k + 1) % len(r1)]
                    # A diagonal is traversed u→v in one ring and v→u in the other.
                    if v in r2 and r2[(r2.index(v) + 1) % len(r2)] == u:
                        shared = (u, v)
                        break
                if shared is None:
                    continue
                cand = _merge(r1, r2, *shared)
                if _convex_ring(p, cand):
                    rings[i] = cand
                    rings.pop(j)
                    merged = True
                    break
            if merged:
                break
    return [p[r].copy() for r in rings]


def edge_distances(outline: ArrayLike, point: ArrayLike) -> FloatArray:
    """The distance from ``point`` (2,) to each edge ``k → k+1`` of the outline, shape (n,)."""
    p = np.asarray(outline, dtype=float)
    x = np.asarray(point, dtype=float)
    a = p
    b = np.roll(p, -1, axis=0)
    ab = b - a
    t = np.clip(np.sum((x - a) * ab, axis=1) / np.maximum(np.sum(ab * ab, axis=1), _EPS),
                0.0, 1.0)
    foot = a + t[:, None] * ab
    return np.asarray(np.hypot(*(x - foot).T))
