"""The guaranteed class of parts (Balorda & Bajd 1994, §II-B, Fig. 11).

While both fingers touch, the contact normals through N and M meet at the instantaneous
centre of rotation. The analysis of stage 3 holds, and the fingers push the part towards one
another, when the centre of mass lies in the intersection of the two normals' inner
half-planes (the shaded region of Fig. 11). In the part frame P that is simply: the CoM's
projection on each facet lies between the vertex and that facet's contact,

    η_T < λ_M(ϑ)   and   T·(α) < λ_N(ϑ),

with the two-contact positions λ_M(ϑ) = (M − C(ϑ))·(ϑ), λ_N(ϑ) = (N − C(ϑ))·(ϑ + α) and C(ϑ)
of eqs. (10)–(11). Outside the class the push *may* fail (it is not known to fail).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..corner import Corner
from ..geometry import FloatArray, unit
from ..roots import illinois
from .stage3 import orientation_domain, vertex_position

__all__ = ["Guarantee", "GuaranteeResult", "two_contact_positions", "inner_margin",
           "guaranteed_class"]


class Guarantee(enum.StrEnum):
    """Whether the CoM stays in the Fig. 11 region over the motion."""

    GUARANTEED = "guaranteed"
    MAY_FAIL = "may-fail"


def two_contact_positions(theta: ArrayLike, alpha: float, finger_n: ArrayLike,
                          finger_m: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The contact positions (λ_M, λ_N) along the two facets while both fingers touch.

    Parameters
    ----------
    theta : array_like, shape (...)
    alpha : float
    finger_n, finger_m : array_like, shape (2,)
        Finger (centres) in G after γ.

    Returns
    -------
    lam_m, lam_n : ndarray, shape (...)
        Distances from the vertex C(ϑ) (eqs. 10–11) to the fingers along the M and N facets.
    """
    th = np.asarray(theta, dtype=float)
    n = np.asarray(finger_n, dtype=float)
    m = np.asarray(finger_m, dtype=float)
    c = vertex_position(th, alpha, n, m)
    lam_m = np.sum((m - c) * unit(th), axis=-1)
    lam_n = np.sum((n - c) * unit(th + alpha), axis=-1)
    return np.asarray(lam_m), np.asarray(lam_n)


def inner_margin(theta: ArrayLike, corner: Corner, finger_n: ArrayLike,
                 finger_m: ArrayLike) -> FloatArray:
    """How far the CoM lies inside both inner half-planes (negative: outside), shape (...).

    ``min(λ_M − η_T, λ_N − T·(α))``: the distance of the CoM from the nearer contact normal.
    """
    lam_m, lam_n = two_contact_positions(theta, corner.alpha, finger_n, finger_m)
    a = corner.alpha
    along_n = corner.eta * math.cos(a) + corner.xi * math.sin(a)
    return np.asarray(np.minimum(lam_m - corner.eta, lam_n - along_n))


@dataclass(frozen=True)
class GuaranteeResult:
    """The Fig. 11 check over an orientation interval of stage 3.

    Attributes
    ----------
    status : Guarantee
    interval : (float, float)
        The stage-3 orientations checked (radians).
    leaves : tuple of (float, float)
        The sub-intervals where the CoM lies outside the inner half-planes.
    margin : float
        The smallest :func:`inner_margin` over the interval.
    """

    status: Guarantee
    interval: tuple[float, float]
    leaves: tuple[tuple[float, float], ...]
    margin: float


def guaranteed_class(corner: Corner, finger_n: ArrayLike, finger_m: ArrayLike,
                     interval: tuple[float, float] | None = None, *,
                     num: int = 721) -> GuaranteeResult:
    """Check the Fig. 11 condition over the stage-3 orientations ``interval``.

    Parameters
    ----------
    corner : Corner
        The (effective) corner.
    finger_n, finger_m : array_like, shape (2,)
        Finger centres in G after γ.
    interval : (float, float), optional
        The orientations the part passes through while both fingers touch (from the
        stage-3 entry to ϑ_f); default the whole domain (ϑ_l, ϑ_h) of eqs. (14)–(15).
    num : int
        Sampling density over the interval; the leaving intervals' ends are refined by the
        Illinois method (:func:`pushplan.roots.illinois`) to 1e-14 rad.

    Returns
    -------
    GuaranteeResult
    """
    n = np.asarray(finger_n, dtype=float)
    m = np.asarray(finger_m, dtype=float)
    if interval is None:
        lo_, hi_ = orientation_domain(corner.alpha, n, m)
        interval = (float(lo_), float(hi_))
    lo, hi = interval
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi < lo:
        return GuaranteeResult(Guarantee.MAY_FAIL, (lo, hi), ((lo, hi),), -math.inf)
    th = np.linspace(lo, hi, num)
    g = inner_margin(th, corner, n, m)
    bad = g <= 0.0

    leaves: list[tuple[float, float]] = []
    if np.any(bad):
        idx = np.flatnonzero(bad)
        runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
        # Each run's ends where the margin crosses 0 (sample i is bad, i − 1 or i + 1 not),
        # all refined at once.
        starts = np.array([int(r[0]) for r in runs])
        stops = np.array([int(r[-1]) for r in runs])
        s_in, e_in = starts > 0, stops < num - 1
        ia = np.concatenate([starts[s_in] - 1, stops[e_in]])
        ends = np.empty(0)
        if ia.size:
            ends = illinois(lambda x: inner_margin(x, corner, n, m), th[ia], th[ia + 1],
                            g[ia], g[ia + 1], xtol=1e-14, maxiter=60).root
        a_all = np.full(len(runs), lo)
        b_all = np.full(len(runs), hi)
        a_all[s_in] = ends[:int(s_in.sum())]
        b_all[e_in] = ends[int(s_in.sum()):]
        leaves = [(float(x), float(y)) for x, y in zip(a_all, b_all, strict=True)]
    status = Guarantee.MAY_FAIL if leaves else Guarantee.GUARANTEED
    return GuaranteeResult(status, (lo, hi), tuple(leaves), float(np.min(g)))
