"""Planar polygons: area, centroid, orientation, containment, distances, simplicity and the
convex decomposition.

The one owner of these primitives in pushplan. A polygon is an array of vertices, shape
``(n, 2)``, closed by itself (edge k runs from vertex k to vertex k + 1, the last edge back to
vertex 0); functions that say so accept batches ``(..., n, 2)``. Batches of polygons with
different vertex counts are stored as :class:`Edges`, padded with degenerate edges.

numpy only at import; :func:`convex_pieces` imports shapely (the ``cad`` or ``sim`` extra)
when it runs.

Examples
--------
>>> square = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]
>>> float(signed_area(square)), centroid(square).tolist()
(4.0, [1.0, 1.0])
>>> point_in_polygon([(1.0, 1.0), (3.0, 1.0)], square).tolist()
[True, False]
>>> outline_distance((1.0, 3.0), square).item()
1.0
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InputError, MissingExtraError
from .geometry import FloatArray, cross2

__all__ = [
    "signed_area",
    "area",
    "centroid",
    "orientation",
    "counter_clockwise",
    "is_convex",
    "convex_hull",
    "hull_width",
    "point_in_polygon",
    "grid_points",
    "point_segment_distance",
    "edge_distances",
    "outline_distance",
    "signed_outline_distance",
    "segment_segment_distance",
    "self_intersection",
    "is_simple",
    "convex_pieces",
    "Edges",
    "edges",
    "nearest_on_boundary",
]


def signed_area(polygon: ArrayLike) -> FloatArray:
    """Signed area (shoelace; positive counter-clockwise) of polygons (..., n, 2), shape (...).

    >>> float(signed_area([(0, 0), (0, 1), (1, 0)]))
    -0.5
    """
    p = np.asarray(polygon, dtype=float)
    q = np.roll(p, -1, axis=-2)
    return np.asarray(0.5 * np.sum(p[..., 0] * q[..., 1] - q[..., 0] * p[..., 1], axis=-1))


def area(polygon: ArrayLike) -> FloatArray:
    """Area of polygons (..., n, 2) of either orientation, shape (...)."""
    return np.asarray(np.abs(signed_area(polygon)))


def centroid(polygon: ArrayLike) -> FloatArray:
    """The area centroid of one simple polygon (n, 2), shape (2,)."""
    p = np.asarray(polygon, dtype=float)
    q = np.roll(p, -1, axis=0)
    c = p[:, 0] * q[:, 1] - q[:, 0] * p[:, 1]
    a = 0.5 * np.sum(c)
    out = np.array([np.sum((p[:, 0] + q[:, 0]) * c), np.sum((p[:, 1] + q[:, 1]) * c)])
    return np.asarray(out / (6.0 * a), dtype=float)


def orientation(polygon: ArrayLike) -> FloatArray:
    """+1 for counter-clockwise polygons (..., n, 2), −1 for clockwise, 0 without area."""
    return np.asarray(np.sign(signed_area(polygon)))


def counter_clockwise(polygon: ArrayLike) -> FloatArray:
    """The polygon as an ``(n, 2)`` array in counter-clockwise order (reversed if clockwise).

    Raises :class:`~pushplan.errors.InputError` unless it has at least three vertices and a
    non-zero area.

    >>> counter_clockwise([(0, 0), (0, 1), (1, 0)]).tolist()
    [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    """
    p = np.asarray(polygon, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 3:
        raise InputError("outline", polygon, "at least three (x, y) vertices")
    a = float(signed_area(p))
    if not a != 0.0:
        raise InputError("outline", polygon, "a polygon with a non-zero area")
    return p if a > 0 else p[::-1].copy()


def _turns(p: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The turn cross(e_in, e_out) at each vertex and |e_in| |e_out|, shape (n,) each."""
    e_in = p - np.roll(p, 1, axis=0)
    e_out = np.roll(p, -1, axis=0) - p
    return cross2(e_in, e_out), np.hypot(*e_in.T) * np.hypot(*e_out.T)


def is_convex(polygon: ArrayLike, *, rel_tol: float = 1e-12) -> bool:
    """Whether a counter-clockwise polygon (n, 2) turns left (or goes straight, to
    ``rel_tol`` of the edge lengths) at every vertex."""
    cr, ln = _turns(np.asarray(polygon, dtype=float))
    return bool(np.all(cr >= -rel_tol * ln))


def convex_hull(points: ArrayLike) -> FloatArray:
    """The convex hull of points (n, 2) by Andrew's monotone chain, counter-clockwise, shape
    (h, 2) (collinear points left out; fewer than three distinct points are returned as
    they are)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    pts = pts[np.lexsort((pts[:, 1], pts[:, 0]))]  # by x, then y (as np.unique(axis=0))
    if len(pts) > 1:  # drop repeated points (np.unique would load numpy.ma, 17 ms)
        pts = pts[np.r_[True, np.any(pts[1:] != pts[:-1], axis=1)]]
    if len(pts) < 3:
        return pts

    def half(seq: list[list[float]]) -> list[list[float]]:
        out: list[list[float]] = []
        for v in seq:  # plain floats: a 10,000-point arc in milliseconds
            while len(out) >= 2:
                o, a = out[-2], out[-1]
                if (a[0] - o[0]) * (v[1] - o[1]) - (a[1] - o[1]) * (v[0] - o[0]) > 0:
                    break
                out.pop()
            out.append(v)
        return out

    seq = pts.tolist()
    lower = half(seq)
    upper = half(seq[::-1])
    return np.array(lower[:-1] + upper[:-1])


def hull_width(hull: ArrayLike, direction: ArrayLike) -> FloatArray:
    """The extent of a convex polygon along the unit vectors at the angles ``direction``,
    shape (...): max − min of the vertices' projections, found in O(log h) per direction.

    ``hull`` is counter-clockwise with no collinear vertices (:func:`convex_hull`). The
    vertex extreme along angle φ is the one between the two edges whose outward normals
    bracket φ (a binary search on the normals' angles); it and its neighbours are
    evaluated, so the result equals the brute-force max − min over all vertices.
    """
    h = np.asarray(hull, dtype=float)
    a = np.asarray(direction, dtype=float)
    if len(h) < 3:
        proj = h[:, 0] * np.cos(a)[..., None] + h[:, 1] * np.sin(a)[..., None]
        return np.asarray(proj.max(axis=-1) - proj.min(axis=-1))
    e = np.roll(h, -1, axis=0) - h
    normal = np.unwrap(np.arctan2(e[:, 1], e[:, 0]) - np.pi / 2)  # increasing, < 2π span
    n = len(h)

    def support(phi: FloatArray) -> FloatArray:
        q = (phi - normal[0]) % (2 * np.pi) + normal[0]
        j = np.searchsorted(normal, q)  # vertex j lies between edges j − 1 and j
        near = (j[..., None] + np.array([-1, 0, 1])) % n
        c, s = np.cos(phi)[..., None], np.sin(phi)[..., None]
        return np.asarray(np.max(h[near, 0] * c + h[near, 1] * s, axis=-1))

    return np.asarray(support(a) + support(a + np.pi))


def point_in_polygon(points: ArrayLike, polygon: ArrayLike) -> NDArray[np.bool_]:
    """Even-odd test of points (..., 2) against polygons (..., n, 2), boolean (...).

    ``points`` may carry extra leading axes before the polygons' batch axes, e.g. points
    (M, P, 2) against polygons (M, 1, n, 2); one polygon (n, 2) serves every point.
    """
    p = np.asarray(points, dtype=float)[..., None, :]
    a = np.asarray(polygon, dtype=float)
    b = np.roll(a, -1, axis=-2)
    ay, by = a[..., 1], b[..., 1]
    py, px = p[..., 1], p[..., 0]
    straddle = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        xcross = a[..., 0] + (py - ay) * (b[..., 0] - a[..., 0]) / (by - ay)
    hits = straddle & (px < xcross)
    return np.asarray(np.count_nonzero(hits, axis=-1) % 2 == 1)


def grid_points(polygon: ArrayLike, spacing: float) -> FloatArray:
    """The centres of the square grid cells of side ``spacing`` (from the bounding box's
    lower left corner) that lie inside the polygon (n, 2), shape (k, 2)."""
    p = np.asarray(polygon, dtype=float)
    lo, hi = p.min(axis=0), p.max(axis=0)
    xs = np.arange(lo[0] + spacing / 2, hi[0], spacing)
    ys = np.arange(lo[1] + spacing / 2, hi[1], spacing)
    gx, gy = np.meshgrid(xs, ys)
    cand = np.stack([gx.ravel(), gy.ravel()], axis=-1)
    return np.asarray(cand[point_in_polygon(cand, p)], dtype=float)


def point_segment_distance(points: ArrayLike, a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Distance from points to the segments a–b, all (..., 2) and broadcast, shape (...).

    A degenerate segment (a = b) is the point a.
    """
    p = np.asarray(points, dtype=float)
    s0 = np.asarray(a, dtype=float)
    d = np.asarray(b, dtype=float) - s0
    dd = np.sum(d * d, axis=-1)
    t = np.clip(np.sum((p - s0) * d, axis=-1) / np.where(dd > 0, dd, 1.0), 0.0, 1.0)
    e = s0 + t[..., None] * d - p
    return np.asarray(np.hypot(e[..., 0], e[..., 1]))


def edge_distances(points: ArrayLike, polygon: ArrayLike) -> FloatArray:
    """Distance from each point (..., 2) to each edge k → k+1 of a polygon (n, 2), shape
    (..., n)."""
    a = np.asarray(polygon, dtype=float)
    q = np.asarray(points, dtype=float)[..., None, :]
    return point_segment_distance(q, a, np.roll(a, -1, axis=0))


def outline_distance(points: ArrayLike, polygon: ArrayLike) -> FloatArray:
    """Distance from each point (..., 2) to the outline of a polygon (n, 2), shape (...)."""
    return np.asarray(np.min(edge_distances(points, polygon), axis=-1))


def signed_outline_distance(points: ArrayLike, polygon: ArrayLike) -> FloatArray:
    """:func:`outline_distance`, negative for points inside the polygon, shape (...)."""
    d = outline_distance(points, polygon)
    return np.asarray(np.where(point_in_polygon(points, polygon), -d, d))


def segment_segment_distance(p0: ArrayLike, p1: ArrayLike, a: ArrayLike, b: ArrayLike,
                             ) -> FloatArray:
    """Distance between segments p0–p1, shape (k, 2) each, and a–b, shape (E, 2) each,
    shape (k, E): 0 where they cross, else the least of the four end-to-segment distances."""
    P0 = np.asarray(p0, dtype=float)[:, None, :]
    P1 = np.asarray(p1, dtype=float)[:, None, :]
    A = np.asarray(a, dtype=float)[None, :, :]
    B = np.asarray(b, dtype=float)[None, :, :]
    dist = np.minimum(np.minimum(point_segment_distance(P0, A, B),
                                 point_segment_distance(P1, A, B)),
                      np.minimum(point_segment_distance(A, P0, P1),
                                 point_segment_distance(B, P0, P1)))
    d1, d2 = cross2(P1 - P0, A - P0), cross2(P1 - P0, B - P0)
    d3, d4 = cross2(B - A, P0 - A), cross2(B - A, P1 - A)
    hit = (d1 * d2 < 0) & (d3 * d4 < 0)
    return np.asarray(np.where(hit, 0.0, dist))


def self_intersection(polygon: ArrayLike, chunk: int = 1 << 19) -> tuple[int, int] | None:
    """The first pair of non-adjacent edges (i, j), i < j, that touch or cross, or None.

    Only pairs whose bounding boxes overlap are tested (edges sorted by their smallest x,
    a sweep), in vectorised blocks of at most ``chunk`` pairs.

    >>> self_intersection([(0, 0), (1, 1), (1, 0), (0, 1)])
    (0, 2)
    """
    p = np.asarray(polygon, dtype=float)
    n = len(p)
    a = p
    b = np.roll(p, -1, axis=0)
    x_lo, x_hi = np.minimum(a[:, 0], b[:, 0]), np.maximum(a[:, 0], b[:, 0])
    y_lo, y_hi = np.minimum(a[:, 1], b[:, 1]), np.maximum(a[:, 1], b[:, 1])
    order = np.argsort(x_lo, kind="stable")
    # For the edge at sorted position s, the candidates are the sorted positions s+1 .. end-1.
    end = np.searchsorted(x_lo[order], x_hi[order], side="right")
    counts = np.maximum(end - np.arange(n) - 1, 0)
    total = np.cumsum(counts)
    best: tuple[int, int] | None = None
    start = 0
    while start < n:
        done = int(total[start - 1]) if start else 0
        stop = max(int(np.searchsorted(total, done + chunk, side="right")), start + 1)
        stop = min(stop, n)
        rep = counts[start:stop]
        s_pos = np.repeat(np.arange(start, stop), rep)
        first = np.repeat(total[start:stop] - rep, rep)
        t_pos = s_pos + 1 + (np.arange(s_pos.size) + done - first)
        start = stop
        if s_pos.size == 0:
            continue
        i, j = order[s_pos], order[t_pos]
        i, j = np.minimum(i, j), np.maximum(i, j)
        keep = ((i + 1) % n != j) & ((j + 1) % n != i)
        keep &= np.maximum(y_lo[i], y_lo[j]) <= np.minimum(y_hi[i], y_hi[j])
        i, j = i[keep], j[keep]
        if i.size == 0:
            continue
        ui, uj = b[i] - a[i], b[j] - a[j]
        d1 = cross2(ui, a[j] - a[i])
        d2 = cross2(ui, b[j] - a[i])
        d3 = cross2(uj, a[i] - a[j])
        d4 = cross2(uj, b[i] - a[j])
        hit = (d1 * d2 <= 0) & (d3 * d4 <= 0)
        # Collinear, separated segments pass the sign test; check their overlap.
        coll = (d1 == 0) & (d2 == 0)
        if np.any(coll):
            uu = np.sum(ui * ui, axis=1)
            s1 = np.sum((a[j] - a[i]) * ui, axis=1) / uu
            s2 = np.sum((b[j] - a[i]) * ui, axis=1) / uu
            overlap = (np.maximum(s1, s2) >= 0) & (np.minimum(s1, s2) <= 1)
            hit = np.where(coll, overlap, hit)
        if np.any(hit):
            k = int(np.lexsort((j[hit], i[hit]))[0])
            pair = (int(i[hit][k]), int(j[hit][k]))
            best = pair if best is None else min(best, pair)
    return best


def is_simple(polygon: ArrayLike) -> bool:
    """Whether no edge of the polygon (n, 2) touches or crosses a non-adjacent edge."""
    return self_intersection(polygon) is None


def convex_pieces(outline: ArrayLike, holes: tuple[ArrayLike, ...] = (), *,
                  rel_tol: float = 1e-12) -> list[FloatArray]:
    """Cut a simple polygon (with holes) into convex pieces.

    shapely's constrained Delaunay triangulation (GEOS, O(n log n)) cuts the polygon into
    triangles on its own vertices; the Hertel–Mehlhorn pass then removes every diagonal whose
    two end vertices stay convex (to ``rel_tol`` of the edge lengths) in the union, which
    leaves at most four times the optimal number of pieces (Hertel & Mehlhorn 1983).

    Parameters
    ----------
    outline : array_like, shape (n, 2)
        A simple polygon of either orientation.
    holes : tuple of array_like, each (m, 2)
        Simple polygons strictly inside the outline, disjoint.

    Returns
    -------
    list of ndarray, each (k, 2), counter-clockwise
        The outline itself (counter-clockwise) when it is convex and has no holes.

    Examples
    --------
    >>> ell = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]
    >>> pieces = convex_pieces(ell)
    >>> len(pieces), sum(float(signed_area(q)) for q in pieces)
    (2, 3.0)
    """
    p = counter_clockwise(outline)
    rings = [counter_clockwise(h)[::-1] for h in holes]  # holes run clockwise
    if not rings and is_convex(p, rel_tol=rel_tol):
        return [p.copy()]
    try:
        import shapely
    except ImportError:
        raise MissingExtraError("sim", "shapely") from None
    if not hasattr(shapely, "constrained_delaunay_triangles"):  # before shapely 2.1
        raise MissingExtraError("sim", "shapely>=2.1")

    verts = np.concatenate([p, *rings]) if rings else p
    index = {(float(x), float(y)): k for k, (x, y) in enumerate(verts.tolist())}
    tris = shapely.get_parts(shapely.constrained_delaunay_triangles(shapely.Polygon(p, rings)))
    coords = shapely.get_coordinates(shapely.get_exterior_ring(tris)).reshape(len(tris), 4, 2)
    try:
        corners = coords[:, :3].reshape(-1, 2).tolist()
        tri = np.array([index[(x, y)] for x, y in corners], dtype=np.int64).reshape(-1, 3)
    except KeyError:  # pragma: no cover - GEOS adds no vertices to a valid polygon
        raise InputError("outline", p.tolist(), "a simple polygon") from None
    if tri.size == 0:
        raise InputError("outline", p.tolist(), "a simple polygon")
    a, b, c = verts[tri[:, 0]], verts[tri[:, 1]], verts[tri[:, 2]]
    cw = cross2(b - a, c - a) < 0
    tri[cw] = tri[cw][:, ::-1]
    # Half-edges: the directed edge (u, v) of a piece, the vertex before u and after v.
    before: dict[tuple[int, int], int] = {}
    after: dict[tuple[int, int], int] = {}
    for i, j, k in tri.tolist():
        for u, v, w in ((i, j, k), (j, k, i), (k, i, j)):
            after[(u, v)] = w
            before[(v, w)] = u

    xy: list[tuple[float, float]] = verts.tolist()  # plain floats: one vertex at a time

    def convex_at(x: int, y: int, z: int, slack: float) -> bool:
        (x0, y0), (x1, y1), (x2, y2) = xy[x], xy[y], xy[z]
        ax, ay, bx, by = x1 - x0, y1 - y0, x2 - x1, y2 - y1
        return ax * by - ay * bx > slack * math.hypot(ax, ay) * math.hypot(bx, by)

    # Two passes: first the merges that leave both ends strictly convex, then those that
    # leave an end straight (a straight end early can block two strict merges later).
    for slack in (rel_tol, -rel_tol):
        for u, v in [e for e in after if e[0] < e[1] and (e[1], e[0]) in after]:
            # Piece P holds u→v, piece Q holds v→u; their union goes pu→u→qu and qv→v→sv.
            pu, sv = before[(u, v)], after[(u, v)]
            qv, qu = before[(v, u)], after[(v, u)]
            if not (convex_at(pu, u, qu, slack) and convex_at(qv, v, sv, slack)):
                continue
            for e in ((u, v), (v, u)):
                del before[e], after[e]
            after[(pu, u)], before[(u, qu)] = qu, pu
            after[(qv, v)], before[(v, sv)] = sv, qv
    pieces: list[FloatArray] = []
    seen: set[tuple[int, int]] = set()
    for start in after:
        if start in seen:
            continue
        ring = [start[0]]
        e = start
        while e not in seen:
            seen.add(e)
            ring.append(e[1])
            e = (e[1], after[e])
        pieces.append(verts[ring[:-1]].copy())
    return pieces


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
