"""Placing the uncertainty set in a corner's capture region (Balorda & Bajd 1994, Fig. 4).

The box (±ε_x, ±ε_y, ±ε_θ) about the nominal pose maps into the corner's (C_x, ϑ) plane
as a band; :func:`_placement` finds, for each push direction ψ, the largest scale s by
which the box still fits a region and the tool's lateral offset that fits it best;
:func:`_fit_tiers` does so in each tier of a corner (the paper's region, a capture set's
guaranteed and simulated tiers). :func:`_stage_entry` bounds where the part enters stage 3,
and :func:`uncertainty_band` draws a plan's band.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .geometry import FloatArray, Pose, rotate, wrap_angle
from .mechanics.stage2 import CaptureRegion
from .mechanics.stage3 import Stage3Result
from .part import Part, PartCorner
from .plan_result import PushPlan

__all__ = ["uncertainty_band", "SCALE_MAX"]

#: The largest uncertainty scale the planner reports (the set fits SCALE_MAX times over).
SCALE_MAX = 20.0


def _near_range(theta: ArrayLike, region: CaptureRegion) -> FloatArray:
    """Orientations ϑ in G, taken modulo 2π to the turn nearest eq. (7)'s range: a pose at
    θ = 170° and ω = −170° needs a turn of 20°, not 340°."""
    lo, hi = region.theta_range
    mid = 0.5 * (lo + hi)
    return np.asarray(wrap_angle(np.asarray(theta, dtype=float) - mid) + mid)


def _placement(region: CaptureRegion, vertex_b: FloatArray, phi: float, pose: Pose,
               unc: tuple[float, float, float], psis: FloatArray, k: int = 120,
               ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """For each ψ: the largest scale s, the best shift A, the margins at s = 1.

    The band of orientations at scale s is θ_0 ± s ε_θ; the lateral half-width is
    s (ε_x |sin ψ| + ε_y |cos ψ|). Samples ±s_j ε_θ for s_j on a grid, accumulated outwards,
    give the feasibility of every scale at once.
    """
    ex, ey, et = unc
    lo, hi = region.theta_range
    wmax = region.max_width()
    w = ex * np.abs(np.sin(psis)) + ey * np.abs(np.cos(psis))  # (P,)
    caps = [SCALE_MAX]
    if et > 0:
        caps.append((hi - lo) / (2 * et))
    smax_psi = np.full(psis.shape, min(caps))
    with np.errstate(divide="ignore"):
        smax_psi = np.where(w > 0, np.minimum(smax_psi, wmax / np.maximum(2 * w, 1e-300)),
                            smax_psi)
    smax_psi = np.maximum(smax_psi, 1.0) * 1.0001
    sj = np.linspace(0.0, 1.0, k + 1)[None, :] * smax_psi[:, None]  # (P, k+1)
    # Include s = 1 exactly for the margins.
    sj = np.sort(np.concatenate([sj, np.ones((len(psis), 1))], axis=1), axis=1)
    offs = np.stack([sj * et, -sj * et], axis=-1)  # (P, K, 2)
    theta = pose.theta + offs
    ux, uy = np.sin(psis), -np.cos(psis)  # x_G in W
    # C_x = x_G · (R(θ) b + p) = a cos θ + b sin θ + const = amp cos(θ − δ) + const.
    vx, vy = float(vertex_b[0]), float(vertex_b[1])
    ca, cb = ux * vx + uy * vy, uy * vx - ux * vy
    amp, delta = np.hypot(ca, cb), np.arctan2(cb, ca)
    c = amp[:, None, None] * np.cos(theta - delta[:, None, None]) \
        + (ux * pose.x + uy * pose.y)[:, None, None]  # (P, K, 2)
    vt = _near_range(theta + phi - psis[:, None, None] + np.pi / 2, region)
    left, right = region.bounds(vt)
    left = np.where(np.isnan(left), np.inf, left) - c
    right = np.where(np.isnan(right), -np.inf, right) - c
    gl = np.maximum(left[..., 0], left[..., 1])  # (P, K): the worse of ±s ε_θ
    gr = np.minimum(right[..., 0], right[..., 1])
    gl = np.maximum.accumulate(gl, axis=1)
    gr = np.minimum.accumulate(gr, axis=1)
    room = gr - gl - 2 * sj * w[:, None]
    feas = room > 0
    # The largest feasible scale: the last index of the leading run of feasible samples.
    first_bad = np.where(np.all(feas, axis=1), feas.shape[1], np.argmin(feas, axis=1))
    idx = np.clip(first_bad - 1, 0, feas.shape[1] - 1)
    rows = np.arange(len(psis))
    scale = np.where(first_bad > 0, sj[rows, idx], 0.0)
    # Refine linearly between the last feasible and the first infeasible sample.
    nxt = np.clip(first_bad, 0, feas.shape[1] - 1)
    r0, r1 = room[rows, idx], room[rows, nxt]
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where((first_bad > 0) & (first_bad < feas.shape[1]) & (r0 > r1),
                        r0 / (r0 - r1), 0.0)
    scale = np.minimum(scale + frac * (sj[rows, nxt] - sj[rows, idx]), SCALE_MAX)
    shift_idx = np.where(first_bad > 0, idx, 0)
    with np.errstate(invalid="ignore"):
        shift = 0.5 * (gl[rows, shift_idx] + gr[rows, shift_idx])
    shift = np.where(np.isfinite(shift), shift, 0.0)
    # Margins at s = 1 for that shift.
    one = np.argmin(np.abs(sj - 1.0), axis=1)
    with np.errstate(invalid="ignore"):
        margin = np.minimum(shift - gl[rows, one], gr[rows, one] - shift) - w
    margin = np.where(np.isfinite(margin), margin, -np.inf)
    th0 = _near_range(pose.theta + phi - psis + np.pi / 2, region)
    margin_theta = np.minimum(th0 - et - lo, hi - th0 - et)
    return scale, shift, margin, margin_theta


def _stage_entry(region: CaptureRegion, s3: Stage3Result, cx: FloatArray, th: FloatArray,
                 gap_m: FloatArray, gap_n: FloatArray, floor: tuple[float, float],
                 ) -> tuple[np.ndarray, FloatArray, FloatArray]:
    """First finger and the stage-3 entry bound for sample starts, on no premise about the
    stage-2 slide (``docs/planning.md``, "The stage-3 entry bound").

    The part enters stage 3 where the first contact λ(ϑ) meets the two-contact position
    λ^(2)(ϑ) (eq. 10): λ_M^(2)(ϑ) = |D| sin(α + ϑ − β)/sin α for M first, λ_N^(2)(ϑ) =
    |D| sin(ϑ − β)/sin α for N first (D = M − N, β its angle). The paper's §II has the
    contact slide only away from the vertex, so that λ >= λ_0 and the part enters before
    λ^(2) falls to λ_0; that premise fails for supports that turn the part fast (the slide
    runs towards C), and drawn parts enter stage 3 beyond that bound. Without it the first
    finger still lies on its facet while the push can succeed (λ >= λ_min, the start of the
    facet's flat part: 0 for a point finger, r cot(α/2) for a round one; ``floor`` holds it
    for M and N), so the part enters no later than where λ^(2) falls to λ_min: for a point
    finger the end of the stage-3 domain (eqs. 14–15) on the side the part turns to (ϑ
    rises for M first, falls for N first). The bound is cut to the domain, in which two
    fingers can touch the facets at all.

    Returns
    -------
    m_first : bool array
    entry : the entry-orientation bound per sample, inside the domain
    lam0 : the first contact's distance from C'
    """
    a = region.alpha
    n = np.asarray(region.finger_n)
    m = np.asarray(region.finger_m)
    d = m - n
    beta = math.atan2(float(d[1]), float(d[0]))
    lo, hi = s3.domain
    m_first = gap_m <= gap_n
    lam_m0 = (m[0] - cx) / np.cos(th)
    lam_n0 = (n[0] - cx) / np.cos(th + a)
    dd = float(np.hypot(*d))
    q_m = min(1.0, max(-1.0, floor[0] * math.sin(a) / dd))
    q_n = min(1.0, max(-1.0, floor[1] * math.sin(a) / dd))
    # λ_M^(2) = λ_min at ϑ = π − arcsin(λ_min sin α/|D|) − α + β (0: π − α + β), and
    # λ_N^(2) = λ_min at ϑ = β + arcsin(λ_min sin α/|D|).
    raw = np.where(m_first, np.maximum(th, np.pi - math.asin(q_m) - a + beta),
                   np.minimum(th, beta + math.asin(q_n)))
    entry = np.clip(raw, lo, hi)
    lam0 = np.where(m_first, lam_m0, lam_n0)
    return m_first, entry, lam0


def _fit_tiers(pc: PartCorner, theta_f: float, tiers: dict[str, Any], names: tuple[str, ...],
               pose: Pose, unc: tuple[float, float, float], omega: float | None,
               psi_samples: int) -> tuple[str, dict[str, tuple[float, float, float, float, float]]]:
    """Place the uncertainty set in each tier of a corner (ϑ_f ``theta_f``): for each tier
    its (scale, margin, margin_theta, ψ, shift) at the best ψ, and the tier of ``names``
    the plan rests on: the first that holds the set (scale >= 1), else the last."""
    phi = pc.frame.theta
    vb = np.asarray(pc.effective_vertex)
    fits: dict[str, tuple[float, float, float, float, float]] = {}
    for name, treg in tiers.items():
        if getattr(treg, "empty", False):
            fits[name] = (0.0, -math.inf, -math.inf, math.nan, math.nan)
            continue
        lo, hi = treg.theta_range
        if omega is not None:
            # x_P must end at the world angle ω + φ (B at ω): ψ = ω + φ − ϑ_f + π/2 (§III).
            psis = np.array([omega + phi - theta_f + np.pi / 2])
        else:
            th0 = np.linspace(lo, hi, psi_samples + 2)[1:-1]
            psis = pose.theta + phi - th0 + np.pi / 2
        scale, shift, margin, mth = _placement(treg, vb, phi, pose, unc, psis)
        best = int(np.lexsort((margin, scale))[-1])
        fits[name] = (float(scale[best]), float(margin[best]), float(mth[best]),
                      float(wrap_angle(psis[best])), float(shift[best]))
    used = next((t for t in names if fits[t][0] >= 1.0), names[-1])
    return used, fits


def uncertainty_band(plan: PushPlan, part: Part, num: int = 61) -> tuple[FloatArray, FloatArray]:
    """The plan's uncertainty set mapped into (C_x, ϑ) of its corner, as a closed outline.

    The box (±ε_x, ±ε_y, ±ε_θ) about the nominal pose puts the effective vertex C' at
    C_x = (R(θ) C' + p − g)·u ± (ε_x |u_x| + ε_y |u_y|), u = (sin ψ, −cos ψ) the tool's x_G in
    the world and g the tool's start, with ϑ = θ + φ − ψ + π/2 (φ the corner's x_P in the
    body frame): the band of Fig. 4 (docs/planning.md), drawn by
    :func:`pushplan.plotting.plot_uncertainty_set` and the explorer. Returns (C_x, ϑ in
    degrees), each shape (2 num + 1,).
    """
    pc = part.corner(plan.corner_index, plan.finger_radius)
    ex, ey, et = plan.uncertainty
    u = np.array([math.sin(plan.psi), -math.cos(plan.psi)])
    th = plan.pose.theta + np.linspace(-et, et, num)
    c = (rotate(np.asarray(pc.effective_vertex), th) + np.array([plan.pose.x, plan.pose.y])
         - np.asarray(plan.path_start)) @ u
    w = ex * abs(u[0]) + ey * abs(u[1])
    vt = np.degrees(th + pc.frame.theta - plan.psi + math.pi / 2)
    return (np.concatenate([c - w, (c + w)[::-1], [c[0] - w]]),
            np.concatenate([vt, vt[::-1], [vt[0]]]))
