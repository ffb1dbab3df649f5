"""The push distance: how far the tool travels until the part has settled.

:func:`push_distance_bound` bounds the travel of stage 3 (two contacts, eqs. 10–15) and
:func:`stage2_distance` that of stage 2 (one finger, eqs. 2–7), both for the slowest
support (an ellipsoidal limit surface of radius of gyration ρ, ``docs/planning.md``); a
capture set's simulated settle distances give the distance with the margins of
:func:`distance_with_margin`.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from .capture_set import CaptureSet
from .corner import Corner
from .geometry import FloatArray, rotate, unit
from .mechanics.stage3 import com_path, trig_coefficients
from .part import PartCorner

__all__ = [
    "push_distance_bound",
    "stage2_distance",
    "distance_with_margin",
    "SETTLE_TOLERANCE",
    "DISTANCE_MARGIN_FRACTION",
    "DISTANCE_MARGIN_RADIUS",
]

#: The push distance from a capture set: its worst settle distance over the uncertainty
#: band, plus this fraction of it, plus this fraction of the part's radius ρ.
DISTANCE_MARGIN_FRACTION = 0.10
DISTANCE_MARGIN_RADIUS = 0.10


def distance_with_margin(settle: float, rho: float) -> float:
    """A push distance from a simulated settle distance: + DISTANCE_MARGIN_FRACTION of it
    + DISTANCE_MARGIN_RADIUS ρ (the margins the capture sets' distances carry)."""
    return settle * (1 + DISTANCE_MARGIN_FRACTION) + DISTANCE_MARGIN_RADIUS * rho
#: Orientation tolerance (radians) to which the push distance bound settles the part.
SETTLE_TOLERANCE = math.radians(0.1)


def _icr(theta: FloatArray, alpha: float, n: FloatArray, m: FloatArray) -> FloatArray:
    """The instantaneous centre of rotation (normals through M and N meet), shape (..., 2)."""
    um = unit(theta + np.pi / 2)  # y_P: the M facet's inward normal
    un = unit(theta + alpha - np.pi / 2)  # the N facet's inward normal
    d = n - m
    den = um[..., 0] * un[..., 1] - um[..., 1] * un[..., 0]
    s = (d[..., 0] * un[..., 1] - d[..., 1] * un[..., 0]) / den
    return np.asarray(m + s[..., None] * um)


def push_distance_bound(corner: Corner, finger_n: ArrayLike, finger_m: ArrayLike,
                        theta_f: float, entry: tuple[float, float], radius: float, *,
                        tolerance: float = SETTLE_TOLERANCE, num: int = 400) -> float:
    """Tool travel in stage 3 to bring ϑ from the farthest entry to within ``tolerance`` of ϑ_f.

    Quasi-statically, with the support's friction modelled by an ellipsoidal limit surface
    of radius of gyration c (moment = c² × rotation rate), the zero-moment condition about
    the ICR gives dϑ/ds = −ᴳT_y'(ϑ) / (c² + |T − ICR|²) (``docs/planning.md``): the part
    slides down ᴳT_y (eq. 13) at a rate that vanishes at ϑ_f. The slowest support is all
    pressure at the distance ``radius`` ρ from the CoM (c = ρ), so

        s = ∫ (ρ² + |T − ICR|²) / |ᴳT_y'(ϑ)| dϑ

    from the entry orientation farthest from ϑ_f to ϑ_f ∓ tolerance bounds the travel.

    Parameters
    ----------
    corner : Corner
    finger_n, finger_m : array_like, shape (2,)
    theta_f : float
    entry : (float, float)
        The lowest and highest orientation at which the part can enter stage 3.
    radius : float
        ρ, the largest distance from the CoM to the part's outline.
    """
    n = np.asarray(finger_n, dtype=float)
    m = np.asarray(finger_m, dtype=float)
    k = trig_coefficients(corner.alpha, corner.com, n, m)
    a1, b1, a2, b2 = (float(k[i]) for i in range(4))

    def integral(lo: float, hi: float, towards_hi: bool) -> float:
        if not hi > lo:
            return 0.0
        # Geometric spacing towards the end nearest ϑ_f, where the integrand grows like 1/x.
        x = np.geomspace(1.0, 1.0 + (hi - lo) / tolerance, num) - 1.0
        th = hi - x * tolerance if towards_hi else lo + x * tolerance
        th = np.clip(th, lo, hi)
        dty = a1 * np.cos(th) - b1 * np.sin(th) + 2 * a2 * np.cos(2 * th) - 2 * b2 * np.sin(2 * th)
        t = com_path(th, corner.alpha, corner.com, n, m)
        ic = _icr(th, corner.alpha, n, m)
        rr = np.sum((t - ic) ** 2, axis=-1)
        with np.errstate(divide="ignore"):
            f = (radius ** 2 + rr) / np.maximum(np.abs(dty), 1e-12)
        return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.abs(np.diff(th))))

    lo_e, hi_e = entry
    below = integral(lo_e, theta_f - tolerance, True) if lo_e < theta_f - tolerance else 0.0
    above = integral(theta_f + tolerance, hi_e, False) if hi_e > theta_f + tolerance else 0.0
    return max(below, above)


def stage2_distance(excess: ArrayLike, tilt: ArrayLike, turn: ArrayLike, height: ArrayLike,
                    radius: float, mu_contact: float) -> FloatArray:
    """A bound on the tool travel of stage 2 (one finger) for a turn of ``turn`` radians.

    Same support model as :func:`push_distance_bound` (ellipsoidal limit surface, c = ρ):
    a contact force whose line passes the CoM at the lever d turns the part at
    dϑ/ds = cos(τ) d / (ρ² + d²), τ the angle between the push and the facet normal. The
    force lies on the critical line of eqs. (2)–(5) or beyond it, so d >= d_0 =
    (λ_0 − λ_b) cos δ. A sliding contact (τ > arctan μ_c) slides away from the vertex at
    least at the rate sin(τ − arctan μ_c) per unit travel, which lengthens the lever at that
    rate: integrating gives s = (d_1 − d_0)/κ with d_1² = (ρ² + d_0²) e^{2κΔϑ/cos τ} − ρ²
    (and the rest of the turn at the lever ρ). A sticking contact lengthens the lever only
    by turning (dd/dϑ = the CoM's height ξ over the facet): s = ρ²/(ξ cos τ) ln(1 + ξΔϑ/d_0).

    Parameters
    ----------
    excess : array_like
        λ_0 − λ_b: how far the first contact lies beyond the bound of eq. (3) or (5).
    tilt : array_like
        τ (eq. 2 or 4's argument: ϑ for M, π − ϑ − α for N).
    turn : array_like
        The rotation Δϑ to the stage-3 entry.
    height : array_like
        The CoM's height over the touched facet (less the finger radius).
    radius : float
        ρ.
    mu_contact : float

    Returns
    -------
    ndarray
    """
    cone = math.atan(mu_contact)
    t = np.asarray(tilt, dtype=float)
    dth = np.asarray(turn, dtype=float)
    rho2 = radius * radius
    delta = np.minimum(t, cone)
    d0 = np.clip(np.asarray(excess, dtype=float) * np.cos(delta), 1e-6 * radius, radius)
    c = np.maximum(np.cos(t), 1e-3)
    kappa = np.sin(t - cone)
    sliding = kappa > 1e-9
    k = np.where(sliding, kappa, 1.0)
    with np.errstate(over="ignore"):
        d1 = np.sqrt(np.maximum((rho2 + d0 ** 2) * np.exp(np.minimum(2 * k * dth / c, 50.0))
                                - rho2, 0.0))
    # Past d = ρ the rate is at least c / (2ρ).
    reach = np.minimum(d1, radius)
    used = np.log((rho2 + reach ** 2) / (rho2 + d0 ** 2)) / (2 * k) * c
    s_slide = (reach - d0) / k + np.maximum(dth - used, 0.0) * 2 * radius / c
    h = np.maximum(np.asarray(height, dtype=float), 1e-6 * radius)
    s_stick = rho2 / (h * c) * np.log1p(h * dth / d0)
    return np.asarray(np.where(sliding, s_slide, s_stick))



def _set_distance(cset: CaptureSet, pc: PartCorner, samples: FloatArray, th: FloatArray,
                  g: FloatArray, u: FloatArray, reach: FloatArray, rho: float) -> float:
    """The push distance from a capture set's settle distances over the sampled starts.

    Each sample's start (C_x of the real vertex, and ϑ0 = ``th``) takes the worst settle
    distance of the grid points around it (NaN ones ignored), less the set's approach
    clearance, plus its own approach; the worst sample, with DISTANCE_MARGIN_FRACTION of
    the settle distance and DISTANCE_MARGIN_RADIUS ρ added, is the distance (NaN when a
    sample has none).
    """
    d = cset.distances()
    vx = np.asarray(cset.vertex_x)
    tg = np.asarray(cset.theta)
    cv = rotate(np.asarray(pc.vertex), samples[:, 2]) + samples[:, :2] - g
    cx = cv @ u
    i0 = np.clip(np.searchsorted(tg, th, side="right") - 1, 0, len(tg) - 1)
    j0 = np.clip(np.searchsorted(vx, cx, side="right") - 1, 0, len(vx) - 1)
    i1 = np.clip(i0 + 1, 0, len(tg) - 1)
    j1 = np.clip(j0 + 1, 0, len(vx) - 1)
    near = np.stack([d[i0, j0], d[i0, j1], d[i1, j0], d[i1, j1]], axis=1)
    if np.any(np.all(np.isnan(near), axis=1)):
        return math.nan
    settle = np.nanmax(near, axis=1)
    travel = reach - cset.clearance + settle * (1 + DISTANCE_MARGIN_FRACTION)
    meets = np.isfinite(travel)
    if not np.any(meets):
        return math.nan
    return float(np.max(travel[meets]) + DISTANCE_MARGIN_RADIUS * rho)
