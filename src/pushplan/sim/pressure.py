"""Support pressure distributions for the simulator (Balorda & Bajd 1994, §II, conditions 3–4).

The paper holds the pressure distribution under the part unknown (condition 4), but its
centroid is the centre of mass (condition 3: it follows from the vertical force and moment
balance of a part lying on a plane). pushplan samples the distribution as weighted points
(:class:`~pushplan.sim.scene.SupportPressure`, in the part's body frame B) and every
constructor here puts the centroid exactly on the CoM:

``uniform``
    The part on a uniform elastic (Winkler) support: the pressure is an affine function of
    position over the outline, the tilt being whatever moves its centroid from the area
    centroid to the CoM (the pressure of a rigid plate on uniform springs; where it would turn
    negative the part lifts off and the fit is repeated on the rest).
``com``
    Concentrated at the CoM: a small ring of points around it. (A single point exactly at the
    CoM resists no rotation at all, and the quasi-static rotation in stage 2 becomes
    instantaneous and undetermined; a ring of radius ρ is the limit that stays defined.)
``points``
    A few weighted points, e.g. three feet of a warped part: the weights closest to equal
    that put the centroid on the CoM (unique for three points: barycentric coordinates).
``random``
    Random points inside the outline with random (Dirichlet) weights, then refitted the same
    way.
``rim``
    On the outline only (a part that is dished, or rests on a raised rim): points spaced
    evenly along the boundary, weighted as above. Of all distributions it resists rotation
    most for its translation (the largest moments of inertia about the CoM).
``tripod``
    Three random points on the outline (a warped part on three feet at its edge) with the
    barycentric weights of the CoM, drawn again until every weight is at least 0.05.
``hub``
    Random points in a disc of radius 0.1 L about the CoM, inside the outline, with random
    (Dirichlet) weights, refitted (a part on a small boss or pad near its CoM). Less
    concentrated than ``com``, but of the same kind: the part turns much faster for its
    translation than on its whole face.
``disc``
    Evenly spread over a disc about the CoM (the centre and two rings), inside the outline,
    refitted; ``disc-P`` has the radius P % of L (``disc-10``, ``disc-25``): a ladder between
    ``com``'s ring and the whole face. Deterministic.

A *pressure family* (:func:`pressure_family`) names several of them, a seeded kind with its
seed after a dash: ``("uniform", "com", "rim", "tripod-1", "tripod-2", "tripod-3")`` is the
family the capture sets are built with (:data:`PRESSURE_FAMILY`), and
:data:`VALIDATION_FAMILY` a larger one, disjoint from it, that checks them.

The refit of base weights ``w0`` to a centroid ``c`` is the smallest change in the
χ²-sense, ``min Σ (w − w0)² / w0`` subject to ``Σ w = 1`` and ``Σ w p = c``, whose
solution is ``w = w0 (1 + a + b·p)``: the same affine law as the elastic support.
"""

from __future__ import annotations

import math
from itertools import combinations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..geometry import FloatArray, check_finite, check_point, cross2
from ..polygon import convex_hull, counter_clockwise, grid_points, point_in_polygon, signed_area
from .scene import SupportPressure

__all__ = [
    "PRESSURE_KINDS",
    "fit_weights",
    "uniform_pressure",
    "com_pressure",
    "point_pressure",
    "random_pressure",
    "make_pressure",
    "part_size",
    "rim_pressure",
    "tripod_pressure",
    "hub_pressure",
    "hull_tripods",
    "disc_pressure",
    "PRESSURE_FAMILY",
    "VALIDATION_FAMILY",
    "pressure_family",
]

#: The pressure kinds :func:`make_pressure` knows.
PRESSURE_KINDS = ("uniform", "com", "points", "random", "rim", "tripod", "hub", "disc")

#: The pressure models the capture sets and the plan check are built with: a bracket of the
#: support's behaviour from all pressure at the CoM (the fastest turning) to all on the rim
#: (the slowest), the elastic support, and three feet at the edge.
PRESSURE_FAMILY = ("uniform", "com", "rim", "tripod-1", "tripod-2", "tripod-3")

#: A second, larger family, disjoint from :data:`PRESSURE_FAMILY`, for checking it. Like the
#: first it spans the support's behaviour from concentrated near the CoM (``hub``) to spread
#: over the face (``random``) and to feet at the edge (``points``, ``tripod``).
VALIDATION_FAMILY = ("points", "random-1", "random-2", "random-3", "random-4", "tripod-11",
                     "tripod-12", "tripod-13", "tripod-14", "tripod-15", "hub-1", "hub-2")

#: The least weight of a foot of :func:`hull_tripods` (as the ``tripod`` kind's): a foot
#: nearly unloaded leaves a two-point support, on which the part balances on a line.
HULL_TRIPOD_WEIGHT = 0.05

#: The radius of the ``hub`` kind's disc, as a fraction of the part size L.
HUB_RADIUS = 0.1
#: The radius of the ``disc`` kind made by :func:`make_pressure`, as a fraction of L.
DISC_RADIUS = 0.1

#: Default number of support points of the ``uniform`` and ``random`` kinds.
DEFAULT_COUNT = 24


def _outline(outline: ArrayLike) -> FloatArray:
    p = np.asarray(outline, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 3 or not np.all(np.isfinite(p)):
        raise InputError("outline", outline, "at least 3 finite (x, y) vertices")
    return counter_clockwise(p)


def part_size(outline: ArrayLike, com: ArrayLike) -> float:
    """The part's size L: the largest distance from the CoM to a vertex of the outline."""
    p = np.asarray(outline, dtype=float)
    return float(np.max(np.hypot(*(p - np.asarray(com, dtype=float)).T)))


def fit_weights(points: ArrayLike, com: ArrayLike, base: ArrayLike | None = None,
                ) -> FloatArray:
    """Weights ``w >= 0`` summing to 1 with ``Σ w p = com``, closest to ``base``.

    ``w = base max(0, 1 + a + b·(p − com))``: the affine law, cut off where it would turn
    negative (the part lifts off there).

    Parameters
    ----------
    points : array_like, shape (K, 2)
    com : array_like, shape (2,)
    base : array_like, shape (K,), optional
        Base weights (default equal).

    Returns
    -------
    ndarray, shape (K,)

    Raises
    ------
    InputError
        If the CoM is not inside the convex hull of the points.
    """
    p = np.asarray(points, dtype=float)
    c = np.asarray(com, dtype=float)
    k = p.shape[0]
    w0 = np.full(k, 1.0 / k) if base is None else np.asarray(base, dtype=float)
    w0 = w0 / w0.sum()
    scale = max(float(np.max(np.abs(p - c))), 1e-300)
    phi = np.hstack([np.ones((k, 1)), (p - c) / scale])  # (K, 3)
    e = np.array([1.0, 0.0, 0.0])
    # The KKT solution is w = w0 max(0, 1 + ν·φ) for the multipliers ν of the equality
    # constraints; ν maximises the concave dual g(ν) = ν·e − ½ Σ w0 max(0, 1 + ν·φ)²,
    # found by Newton's method with backtracking (the dual is piecewise quadratic).

    def dual(nu: FloatArray) -> tuple[float, FloatArray, FloatArray]:
        z = np.maximum(0.0, 1.0 + phi @ nu)
        w = w0 * z
        return float(nu @ e - 0.5 * np.sum(w0 * z * z)), e - w @ phi, w

    def solve_on(act: np.ndarray) -> FloatArray | None:
        # The exact linear solve on the points ``act`` that keep a weight: 1 + ν·φ for
        # every point (None for a singular system).
        m = (w0[act, None] * phi[act]).T @ phi[act]
        try:
            return np.asarray(1.0 + phi @ np.linalg.solve(m, e - w0[act] @ phi[act]))
        except np.linalg.LinAlgError:
            return None

    def exact(act: np.ndarray) -> FloatArray | None:
        # :func:`solve_on`'s weights when they satisfy the KKT conditions (no weight
        # negative, no other point that would take one), else None.
        lin = solve_on(act)
        if lin is None:
            return None
        # (A weight of rounding's size, 1e-12 of its base, is a point that lifts off.)
        w2 = np.where(act & (lin > 1e-12), w0 * lin, 0.0)
        if np.any(lin[act] < 0) or np.any(lin[~act] > 1e-12) or \
                not np.max(np.abs(e - w2 @ phi)) < 1e-9:
            return None
        return np.asarray(w2)

    nu = np.zeros(3)
    g, grad, w = dual(nu)
    for _ in range(200):
        # Newton's iterates find the active set long before the gradient vanishes to
        # rounding; the exact solve on it is the answer (the dual's optimum is unique).
        done = exact(w > 0)
        if done is not None:
            return np.asarray(done / done.sum())
        if np.max(np.abs(grad)) < 1e-15:
            break
        act = w > 0
        hess = (w0[act, None] * phi[act]).T @ phi[act] + 1e-14 * np.eye(3)
        step = np.linalg.solve(hess, grad)
        t = 1.0
        while t > 1e-12:
            g2, grad2, w2 = dual(nu + t * step)
            if g2 >= g + 1e-4 * t * float(grad @ step) - 1e-18:
                break
            t *= 0.5
        nu, g, grad, w = nu + t * step, g2, grad2, w2
        if np.linalg.norm(nu) > 1e12:
            break
    if not np.max(np.abs(grad)) < 1e-9:
        raise InputError("pressure.com", tuple(c.tolist()),
                         "a centre of mass inside the convex hull of the support points")
    # Polish: the exact linear solve on the points that keep a weight.
    act = w > 0
    lin = solve_on(act)
    if lin is not None:
        w2 = np.where(act, w0 * lin, 0.0)
        if np.all(w2 >= 0):
            w = w2
    return np.asarray(w / w.sum())


def _check_com(com: ArrayLike) -> FloatArray:
    return np.asarray(check_point("com", com))


def _grid_inside(poly: FloatArray, count: int) -> FloatArray:
    area = abs(float(signed_area(poly)))
    spacing = math.sqrt(area / count)
    pts = np.empty((0, 2))
    for _ in range(30):
        pts = grid_points(poly, spacing)
        if 0.8 * count <= len(pts) <= 1.25 * count:
            break
        spacing *= math.sqrt(max(len(pts), 1) / count)
    return pts


def uniform_pressure(outline: ArrayLike, com: ArrayLike, *,
                     count: int = DEFAULT_COUNT) -> SupportPressure:
    """The pressure of the part on a uniform elastic support (affine, centroid at the CoM).

    About ``count`` points on a square grid inside the outline (each standing for an equal
    area), weighted by the affine law that moves the centroid to the CoM.
    """
    poly = _outline(outline)
    c = _check_com(com)
    if count < 3:
        raise InputError("count", count, "at least 3 support points")
    pts = _grid_inside(poly, count)
    pts, w = _fit_inside(pts, np.ones(len(pts)), poly, c)
    return _pressure(pts, w, "uniform")


def _fit_inside(pts: FloatArray, base: FloatArray, poly: FloatArray, com: FloatArray,
                ) -> tuple[FloatArray, FloatArray]:
    """:func:`fit_weights`; for a CoM outside the points' hull (close to the outline) the
    outline's vertices join in, each with a tenth of the mean base weight."""
    try:
        if len(pts) >= 3:
            return pts, fit_weights(pts, com, base)
    except InputError:
        pass
    extra = np.full(len(poly), 0.1 * (float(base.mean()) if len(base) else 1.0))
    pts2 = np.vstack([pts, poly])
    return pts2, fit_weights(pts2, com, np.concatenate([base, extra]))


def com_pressure(com: ArrayLike, *, radius: float, count: int = 8) -> SupportPressure:
    """Pressure concentrated at the CoM: ``count`` equal points on a ring of ``radius``."""
    c = _check_com(com)
    r = check_finite("radius", radius)
    if r <= 0:
        raise InputError("radius", radius, "a ring radius > 0")
    if count < 3:
        raise InputError("count", count, "at least 3 points on the ring")
    ang = 2 * np.pi * np.arange(count) / count
    pts = c + r * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    w = fit_weights(pts, c)
    return _pressure(pts, w, "com")


def point_pressure(points: ArrayLike, com: ArrayLike) -> SupportPressure:
    """A few weighted support points, weighted so that their centroid is the CoM."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 1 or not np.all(np.isfinite(p)):
        raise InputError("pressure.points", points, "a list of finite (x, y) points")
    c = _check_com(com)
    w = fit_weights(p, c)
    return _pressure(p, w, "points")


def _barycentric(tri: FloatArray, com: FloatArray) -> FloatArray | None:
    """The barycentric coordinates of the CoM in the triangle ``tri`` (3, 2): the weights of
    three feet whose centroid is the CoM; None for a degenerate triangle."""
    m = np.vstack([np.ones(3), tri.T])
    try:
        return np.asarray(np.linalg.solve(m, np.array([1.0, com[0], com[1]])))
    except np.linalg.LinAlgError:
        return None


def hull_tripods(outline: ArrayLike, com: ArrayLike, *,
                 min_weight: float = HULL_TRIPOD_WEIGHT) -> tuple[SupportPressure, ...]:
    """Every triangle of the part's convex-hull vertices that holds the CoM, with the CoM's
    barycentric weights (each at least ``min_weight``): the part standing on three of its
    corners.

    Of all distributions with centroid T in the hull these attain the extreme second
    moments (the maximum of the convex second moment over weights with centroid T lies at
    three hull vertices, :func:`~pushplan.mechanics.single_contact.support_second_moment`),
    so they turn the part the slowest for the slide they allow, the end of the support's
    range opposite to ``com``. The plan check pushes them from the uncertainty box's
    corners (``docs/planning.md``, "The hull tripods"). Hull vertices are vertices of
    the outline, so every foot lies on the part. Ordered by the vertices' indices in the
    counter-clockwise hull; empty when no triangle qualifies.
    """
    poly = _outline(outline)
    c = _check_com(com)
    hull = convex_hull(poly)
    out = []
    for i, j, k in combinations(range(len(hull)), 3):
        tri = hull[[i, j, k]]
        w = _barycentric(tri, c)
        if w is not None and float(w.min()) >= min_weight:
            out.append(_pressure(tri, w, "tripod"))
    return tuple(out)


def _feet(poly: FloatArray, com: FloatArray) -> FloatArray:
    """Three feet: the outline's vertices pulled 15 % towards the CoM, the triangle of the
    largest area that holds the CoM well inside."""
    v = com + 0.85 * (poly - com)
    best: tuple[float, FloatArray] | None = None
    n = len(v)
    for i in range(n):
        for j in range(i + 1, n):
            for k in range(j + 1, n):
                tri = v[[i, j, k]]
                d = tri - com
                w = _barycentric(tri, com)
                if w is None or w.min() <= 0.05:
                    continue
                score = float(w.min()) * abs(float(cross2(d[1] - d[0], d[2] - d[0])))
                if best is None or score > best[0]:
                    best = (score, tri)
    if best is None:
        return v
    return best[1]


def random_pressure(outline: ArrayLike, com: ArrayLike, *, rng: np.random.Generator,
                    count: int = DEFAULT_COUNT) -> SupportPressure:
    """Random support points inside the outline with random weights, refitted to the CoM."""
    poly = _outline(outline)
    c = _check_com(com)
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    pts = np.empty((0, 2))
    while len(pts) < count:
        cand = rng.uniform(lo, hi, size=(4 * count, 2))
        pts = np.vstack([pts, cand[point_in_polygon(cand, poly)]])
    pts = pts[:count]
    pts, w = _fit_inside(pts, rng.dirichlet(np.ones(count)), poly, c)
    return _pressure(pts, w, "random")


def hub_pressure(outline: ArrayLike, com: ArrayLike, *, rng: np.random.Generator,
                 radius: float, count: int = 12) -> SupportPressure:
    """Random points in the disc of ``radius`` about the CoM (inside the outline) with
    random weights, refitted to the CoM. Where the outline leaves too little of the disc
    (a CoM in a notch) the disc grows until ``count`` points fit."""
    poly = _outline(outline)
    c = _check_com(com)
    r = check_finite("radius", radius)
    if r <= 0:
        raise InputError("radius", radius, "a disc radius > 0")
    pts = np.empty((0, 2))
    for attempt in range(400):
        if len(pts) >= count:
            break
        rad = r * 2.0 ** (attempt // 20)
        a = rng.uniform(0.0, 2 * np.pi, 4 * count)
        d = rad * np.sqrt(rng.uniform(0.0, 1.0, 4 * count))
        cand = c + np.stack([d * np.cos(a), d * np.sin(a)], axis=-1)
        pts = np.vstack([pts, cand[point_in_polygon(cand, poly)]])
    pts = pts[:count]
    pts, w = _fit_inside(pts, rng.dirichlet(np.ones(len(pts))), poly, c)
    return _pressure(pts, w, "hub")


def disc_pressure(outline: ArrayLike, com: ArrayLike, *, radius: float) -> SupportPressure:
    """Pressure spread evenly over the disc of ``radius`` about the CoM: the centre, 8 points
    at half the radius and 16 on it, those inside the outline, refitted to the CoM (where
    the outline leaves fewer than three, its vertices join in as for ``random``)."""
    r = check_finite("radius", radius)
    if r <= 0:
        raise InputError("radius", radius, "a disc radius > 0")
    return _disc(_outline(outline), _check_com(com), r)


#: The unit directions of the ``disc`` kind's rings of 8 and 16 points.
_RING8, _RING16 = (np.stack([np.cos(a), np.sin(a)], axis=-1) for a in (
    2 * np.pi * np.arange(8) / 8, 2 * np.pi * (np.arange(16) + 0.5) / 16))


def _disc(poly: FloatArray, c: FloatArray, r: float) -> SupportPressure:
    """:func:`disc_pressure` on the counter-clockwise outline ``poly`` (validated)."""
    ring = np.concatenate([[[0.0, 0.0]], 0.5 * r * _RING8, r * _RING16])
    pts = c + ring
    pts = pts[point_in_polygon(pts, poly)]
    pts, w = _fit_inside(pts, np.ones(len(pts)), poly, c)
    return _pressure(pts, w, "disc")


def _boundary_points(poly: FloatArray, t: FloatArray) -> FloatArray:
    """Points on the closed outline at the arc-length fractions ``t`` (in [0, 1))."""
    q = np.roll(poly, -1, axis=0)
    seg = np.hypot(*(q - poly).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = np.asarray(t, dtype=float) * cum[-1]
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(poly) - 1)
    f = (s - cum[k]) / np.maximum(seg[k], 1e-300)
    return np.asarray(poly[k] + f[:, None] * (q[k] - poly[k]))


def rim_pressure(outline: ArrayLike, com: ArrayLike, *,
                 count: int = DEFAULT_COUNT) -> SupportPressure:
    """Pressure on the outline only: the vertices and points evenly spaced along it."""
    poly = _outline(outline)
    c = _check_com(com)
    pts = np.vstack([poly, _boundary_points(poly, (np.arange(count) + 0.5) / count)])
    return _pressure(pts, fit_weights(pts, c), "rim")


def _least_weights(tri: FloatArray, com: FloatArray) -> FloatArray:
    """The least barycentric coordinate of the CoM in each triangle of ``tri`` (n, 3, 2),
    from cross products (NaN or ±inf for a degenerate triangle): a screen for
    :func:`_barycentric`, equal to it to rounding."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        det = cross2(b - a, c - a)
        s = cross2(com - a, c - a) / det
        t = cross2(b - a, com - a) / det
        return np.asarray(np.minimum(np.minimum(s, t), 1.0 - s - t))


#: The draws of three feet that :func:`tripod_pressure` screens at once.
TRIPOD_CHUNK = 64


def tripod_pressure(outline: ArrayLike, com: ArrayLike, *,
                    rng: np.random.Generator) -> SupportPressure:
    """Three random feet on the outline, weighted by the CoM's barycentric coordinates.

    Feet are drawn uniformly by arc length until the CoM lies inside their triangle with
    every weight at least 0.05 (at most 10,000 draws, then the best draw is taken). The
    draws are screened :data:`TRIPOD_CHUNK` at a time; the first that passes is the one
    drawing them one by one would take.
    """
    return _draw_tripod(_outline(outline), _check_com(com), rng, None)


def _tripods(poly: FloatArray, c: FloatArray, seeds: list[int]) -> list[SupportPressure]:
    """:func:`tripod_pressure` with the generators seeded ``seeds``, their first
    :data:`TRIPOD_CHUNK` draws screened together (element by element as one by one, so
    the same supports)."""
    rngs = [np.random.default_rng(seed) for seed in seeds]
    u = np.concatenate([rng.uniform(0.0, 1.0, 3 * TRIPOD_CHUNK) for rng in rngs])
    tris = _boundary_points(poly, u).reshape(len(rngs), TRIPOD_CHUNK, 3, 2)
    least = _least_weights(tris.reshape(-1, 3, 2), c).reshape(len(rngs), TRIPOD_CHUNK)
    return [_draw_tripod(poly, c, rng, (tris[j], least[j])) for j, rng in enumerate(rngs)]


def _draw_tripod(poly: FloatArray, c: FloatArray, rng: np.random.Generator,
                 first: tuple[FloatArray, FloatArray] | None) -> SupportPressure:
    """The draws of :func:`tripod_pressure` on the counter-clockwise outline ``poly``;
    ``first`` the first chunk's triangles and their least weights where drawn already."""
    drawn = []
    for start in range(0, 10_000, TRIPOD_CHUNK):
        if start == 0 and first is not None:
            tris, least = first
        else:
            n = min(TRIPOD_CHUNK, 10_000 - start)
            tris = _boundary_points(poly, rng.uniform(0.0, 1.0, 3 * n)).reshape(n, 3, 2)
            least = _least_weights(tris, c)
        for i in np.flatnonzero(least >= 0.05 - 1e-9):
            w = _barycentric(tris[i], c)
            if w is not None and w.min() >= 0.05:
                return _pressure(tris[i], w, "tripod")
        drawn.append(tris)
    best: tuple[float, FloatArray, FloatArray] | None = None
    for tri in np.concatenate(drawn):
        w = _barycentric(tri, c)
        if w is not None and (best is None or w.min() > best[0]):
            best = (float(w.min()), tri, w)
    if best is None or best[0] <= 0:
        raise InputError("pressure.com", tuple(c.tolist()),
                         "a centre of mass inside a triangle of points on the outline")
    return _pressure(best[1], best[2], "tripod")


def pressure_family(names: tuple[str, ...] | list[str], outline: ArrayLike, com: ArrayLike,
                    ) -> tuple[SupportPressure, ...]:
    """The named pressure models for one part, e.g. ``("uniform", "tripod-2")``.

    A kind that draws at random (``random``, ``tripod``) takes its seed after a dash
    (default 0); the same name gives the same distribution for the same part.

    Examples
    --------
    >>> sq = [(0, 0), (10, 0), (10, 10), (0, 10)]
    >>> fam = pressure_family(("rim", "tripod-1"), sq, (4.0, 5.0))
    >>> [p.kind for p in fam], [bool(np.allclose(p.centroid, (4.0, 5.0))) for p in fam]
    (['rim', 'tripod'], [True, True])
    """
    out: list[SupportPressure | None] = []
    tripods: list[tuple[int, int]] = []
    poly: FloatArray | None = None  # the outline and CoM, validated where first needed
    c = np.zeros(2)
    for name in names:
        kind, _, seed = str(name).partition("-")
        if kind not in PRESSURE_KINDS or (seed and not seed.isdigit()):
            raise InputError("pressure", name, f"one of {', '.join(PRESSURE_KINDS)}, a seeded "
                             "kind optionally with '-SEED' (e.g. tripod-3)")
        if kind == "tripod":
            # Drawn together below (the same supports as one at a time).
            tripods.append((len(out), int(seed) if seed else 0))
            out.append(None)
            continue
        if kind == "disc":
            # The number after the dash is the radius in per cent of L (default 10).
            if poly is None:
                poly, c = _outline(outline), _check_com(com)
            radius = (int(seed) if seed else 10) / 100 * part_size(poly, c)
            if radius <= 0:
                raise InputError("pressure", name, "a disc radius of at least 1 % (disc-10)")
            out.append(_disc(poly, c, radius))
            continue
        rng = np.random.default_rng(int(seed) if seed else 0)
        out.append(make_pressure(kind, outline, com, rng=rng))
    if tripods:
        if poly is None:
            poly, c = _outline(outline), _check_com(com)
        drawn = _tripods(poly, c, [seed for _, seed in tripods])
        for (at, _), support in zip(tripods, drawn, strict=True):
            out[at] = support
    return tuple(p for p in out if p is not None)


def _pressure(points: FloatArray, weights: FloatArray, kind: str) -> SupportPressure:
    keep = weights > 0
    pts = points[keep]
    w = weights[keep]
    return SupportPressure(tuple(map(tuple, pts.tolist())), tuple((w / w.sum()).tolist()),
                           kind)


def make_pressure(kind: str, outline: ArrayLike, com: ArrayLike, *,
                  rng: np.random.Generator | None = None, count: int | None = None,
                  ) -> SupportPressure:
    """A pressure distribution of one of :data:`PRESSURE_KINDS` for a part.

    Parameters
    ----------
    kind : {"uniform", "com", "points", "random", "rim", "tripod", "hub", "disc"}
    outline, com : the part in its body frame.
    rng : numpy.random.Generator, optional
        For ``random`` (default: seeded with 0).
    count : int, optional
        Number of points (``uniform``, ``random``; default 24).

    Examples
    --------
    >>> sq = [(0, 0), (10, 0), (10, 10), (0, 10)]
    >>> p = make_pressure("uniform", sq, (4.0, 5.0))
    >>> np.allclose(p.centroid, (4.0, 5.0))
    True
    """
    n = DEFAULT_COUNT if count is None else int(count)
    if kind == "uniform":
        return uniform_pressure(outline, com, count=n)
    if kind == "com":
        poly = _outline(outline)
        return com_pressure(com, radius=0.02 * part_size(poly, com))
    if kind == "points":
        poly = _outline(outline)
        c = _check_com(com)
        return point_pressure(_feet(poly, c), c)
    if kind == "random":
        return random_pressure(outline, com, rng=rng or np.random.default_rng(0), count=n)
    if kind == "rim":
        return rim_pressure(outline, com, count=n)
    if kind == "tripod":
        return tripod_pressure(outline, com, rng=rng or np.random.default_rng(0))
    if kind == "hub":
        poly = _outline(outline)
        return hub_pressure(poly, com, rng=rng or np.random.default_rng(0),
                            radius=HUB_RADIUS * part_size(poly, com))
    if kind == "disc":
        poly = _outline(outline)
        return disc_pressure(poly, com, radius=DISC_RADIUS * part_size(poly, com))
    raise InputError("pressure", kind, f"one of {', '.join(PRESSURE_KINDS)}")

