"""Bounds on the single-contact motion over every support pressure distribution (R1–R3).

The guaranteed tier of the robust capture set (:mod:`pushplan.mechanics.robust`, beyond
Balorda & Bajd 1994, eqs. 2–7) needs, for one finger on its facet, the slide per turn du/dϑ
that any support pressure distribution with centre of pressure at the centre of mass T,
supported in the part's convex hull (radius ρ about T), can give. This module holds those
bounds; the derivation is in ``docs/capture.md`` ("The guaranteed tier"):

* :func:`support_second_moment`: V*, the largest directional second moment of such a
  distribution;
* :func:`cor_radius_bound`: how far from T the centre of rotation can be when the contact
  force's line passes at a given distance (R3);
* :func:`slide_rate_bounds`: the extreme du/dϑ of the contact kinematics (R1) over the
  centres of rotation the parabola (R2) and that radius allow, for each friction mode.
"""

from __future__ import annotations

import math
from itertools import combinations

import numpy as np
from numpy.typing import ArrayLike

from ..geometry import FloatArray
from ..polygon import convex_hull

__all__ = ["slide_rate_bounds", "cor_radius_bound", "support_second_moment"]

#: Beyond this many hull vertices V* is replaced by its bound ρ² (the triangle search
#: grows as the cube of the vertex count).
_MAX_HULL = 40


def support_second_moment(points: ArrayLike, com: ArrayLike) -> float:
    """V*: the largest second moment, along any direction, of a distribution with centroid T.

    A distribution supported in the convex hull of ``points`` with centroid ``com`` can be
    moved to the hull's vertices without lowering its (convex) second moment, and the
    maximum over vertex weights with centroid T is attained with at most three vertices
    (a linear programme with three equality constraints). So V* is the largest principal
    value of Σ λ_i q_i q_iᵀ over the vertex triangles that hold T (barycentric λ_i, q_i =
    v_i − T). It never exceeds ρ², the disk bound, which is returned for large hulls.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The support's outline (any polygon: its hull is taken).
    com : array_like, shape (2,)

    Returns
    -------
    float
    """
    q = np.asarray(points, dtype=float) - np.asarray(com, dtype=float)
    rho2 = float(np.max(np.sum(q * q, axis=1)))
    hull = convex_hull(q)
    if len(hull) > _MAX_HULL:
        return rho2
    tri = np.array(list(combinations(range(len(hull)), 3)))
    if tri.size == 0:
        return rho2
    a, b, c = hull[tri[:, 0]], hull[tri[:, 1]], hull[tri[:, 2]]
    # Barycentric coordinates of the origin (T) in each triangle.
    det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    ok = np.abs(det) > 1e-12 * rho2
    with np.errstate(divide="ignore", invalid="ignore"):
        lb = ((-a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (-a[:, 1])) / det
        lc = ((b[:, 0] - a[:, 0]) * (-a[:, 1]) - (-a[:, 0]) * (b[:, 1] - a[:, 1])) / det
    la = 1.0 - lb - lc
    lam = np.stack([la, lb, lc], axis=1)
    ok &= np.all(lam >= -1e-12, axis=1)
    if not np.any(ok):
        return rho2
    lam = np.clip(lam[ok], 0.0, None)
    pts = np.stack([a[ok], b[ok], c[ok]], axis=1)  # (k, 3, 2)
    s = np.einsum("ki,kia,kib->kab", lam, pts, pts)
    top = np.linalg.eigvalsh(s)[:, -1]
    return float(min(rho2, np.max(top)))


def _radius_table() -> tuple[FloatArray, FloatArray]:
    # F(x) = (2x − 1) / (2 (x − 1)² sqrt(1 − 1/x²)), decreasing from ∞ to 0 on x > 1 (R3 with
    # x = R/ρ and y = dist(T, L) ρ / V*).
    x = 1.0 + np.geomspace(1e-7, 1e9, 6000)
    f = (2 * x - 1) / (2 * (x - 1) ** 2 * np.sqrt(1 - 1 / x ** 2))
    return np.log(f[::-1]), x[::-1]


_LOG_F, _X = _radius_table()


def cor_radius_bound(distance: ArrayLike, rho: float, vstar: float) -> FloatArray:
    """The largest |c − T| a COR can have when the force line passes ``distance`` from T (R3).

    Inverts dist(T, L) <= V* (2R − ρ) / (2 (R − ρ)² sqrt(1 − ρ²/R²)), whose right side falls
    from ∞ to 0 over R > ρ; rounded up to the tabulated value (a bound, never below the
    root). Infinite where ``distance`` is 0.

    Parameters
    ----------
    distance : array_like, shape (...)
    rho, vstar : float
        ρ and V* (:func:`support_second_moment`).

    Returns
    -------
    ndarray, shape (...)
    """
    d = np.asarray(distance, dtype=float)
    with np.errstate(divide="ignore"):
        y = np.log(np.maximum(d, 0.0) * rho / vstar)
    # _LOG_F ascends, _X descends: the upper neighbour in x is the table entry just below y.
    k = np.searchsorted(_LOG_F, y, side="right") - 1
    x = np.where(k < 0, np.inf, _X[np.clip(k, 0, None)])
    return np.asarray(rho * x)


def _parabola_support(la: FloatArray, lb: FloatArray, d: FloatArray,
                      rmax: FloatArray) -> FloatArray:
    """max ℓ·(c − T) over {|c − T| <= d + (c − T)·ν} ∩ {|c − T| <= R_max} (R2 ∩ R3).

    (ℓ_a, ℓ_b) are ℓ's components along ν (the unit normal from L towards T) and along L;
    d = dist(T, L). The set is convex, so the maximum is the circle's or the parabola's own
    stationary point where feasible, else one of the two points where they meet.
    """
    norm = np.hypot(la, lb)
    inf = ~np.isfinite(rmax)
    rm = np.where(inf, 0.0, rmax)
    best = np.zeros_like(norm)
    with np.errstate(divide="ignore", invalid="ignore"):
        # 1. The circle's maximiser R ℓ̂, if inside the parabola (R <= d + R ℓ̂_a).
        feas1 = rm <= d + rm * np.where(norm > 0, la / norm, 0.0)
        best = np.where(feas1, np.maximum(best, rm * norm), best)
        # 2. The parabola's stationary point (ℓ_a < 0): b = −ℓ_b d / ℓ_a, a = (b² − d²)/(2d).
        b2 = -lb * d / la
        a2 = (b2 * b2 - d * d) / (2 * d)
        val2 = d * norm * norm / (2 * np.abs(la))
        feas2 = (la < 0) & (d + a2 <= rm * (1 + 1e-12))
        best = np.where(feas2, np.maximum(best, val2), best)
        # 3. Where circle and parabola meet (R >= d / 2): a = R − d, b = ±sqrt(R² − a²).
        a3 = rm - d
        b3 = np.sqrt(np.maximum(rm * rm - a3 * a3, 0.0))
        feas3 = rm >= d / 2
        best = np.where(feas3, np.maximum(best, la * a3 + np.abs(lb) * b3), best)
    return np.asarray(np.where(inf & (norm > 0), np.inf, best))


def slide_rate_bounds(theta: ArrayLike, u: ArrayLike, sense: ArrayLike, alpha: float,
                      com: ArrayLike, mu_contact: float, rho: float, vstar: float, *,
                      finger_radius: float = 0.0) -> tuple[FloatArray, FloatArray]:
    """Bounds on du/dϑ for the right finger M at position u on its facet (R1–R3).

    Every support pressure distribution with centroid T in a region of radius ρ about T and
    largest directional second moment V* gives a slide rate in [lo, hi]. For each slip sign
    σ the contact force runs along the friction-cone edge n + σ μ_c t through the true
    contact point (u, r) in P'; that mode counts if the force turns the part in the sense
    ``sense`` (Mason) and the rate it allows slides the way σ says; with μ_c > 0 sticking
    (du/dϑ = 0) is added.

    Parameters
    ----------
    theta, u, sense : array_like, broadcast together
        Orientation ϑ, contact position u (from C' along the offset facet), rotation sense
        (+1 counter-clockwise, −1 clockwise).
    alpha : float
    com : array_like, shape (2,)
        (η', ξ') in the effective frame P'.
    mu_contact, rho, vstar : float
    finger_radius : float

    Returns
    -------
    lo, hi : ndarray
        NaN where no mode is possible.
    """
    th, uu, s = np.broadcast_arrays(np.asarray(theta, float), np.asarray(u, float),
                                    np.asarray(sense, float))
    eta, xi = (float(v) for v in np.asarray(com, dtype=float))
    r = finger_radius
    tan = np.tan(th)
    # du/dϑ = k0 + ℓ·c, ℓ = (−tan ϑ, −1), k0 = u tan ϑ; about T: k0 + ℓ·T + ℓ·(c − T).
    lx, ly = -tan, -np.ones_like(tan)
    base = uu * tan + lx * eta + ly * xi
    lo = np.full(th.shape, np.inf)
    hi = np.full(th.shape, -np.inf)
    if mu_contact > 0.0:
        lo = np.zeros(th.shape)
        hi = np.zeros(th.shape)
    for sig in ((1.0,) if mu_contact == 0.0 else (1.0, -1.0)):
        fx, fy = sig * mu_contact, 1.0
        fn = math.hypot(fx, fy)
        fx, fy = fx / fn, fy / fn
        qx, qy = uu - eta, r - xi  # contact point − T
        moment = qx * fy - qy * fx  # (q − T) × F̂: the sense this force gives
        dist = np.abs(moment)
        # ν: unit normal of L pointing from L towards T.
        nx, ny = -fy * np.sign(moment), fx * np.sign(moment)
        # Check: (T − q)·ν = dist > 0.
        rmax = cor_radius_bound(dist, rho, vstar)
        la, lb = lx * nx + ly * ny, lx * (-ny) + ly * nx
        up = _parabola_support(la, lb, dist, rmax)
        down = _parabola_support(-la, -lb, dist, rmax)
        m_lo, m_hi = base - down, base + up
        ok = np.sign(moment) == s
        if mu_contact == 0.0:
            lo = np.where(ok, np.minimum(lo, m_lo), lo)
            hi = np.where(ok, np.maximum(hi, m_hi), hi)
            continue
        # The slip u̇ = ω du/dϑ must have the sign σ: du/dϑ of sign σ s.
        want = sig * s
        c_lo = np.where(want > 0, np.maximum(m_lo, 0.0), m_lo)
        c_hi = np.where(want > 0, m_hi, np.minimum(m_hi, 0.0))
        ok &= c_lo <= c_hi
        lo = np.where(ok, np.minimum(lo, c_lo), lo)
        hi = np.where(ok, np.maximum(hi, c_hi), hi)
    bad = lo > hi
    return (np.asarray(np.where(bad, np.nan, lo)), np.asarray(np.where(bad, np.nan, hi)))
