"""A corner under consideration by :func:`~pushplan.planning.plan_push`, and the finishing
of one whose uncertainty set is placed (Balorda & Bajd 1994, §II, Fig. 4 and 11).

:class:`_Candidate` is the planner's bookkeeping for one corner: its tool rotation γ
(eq. 16), its stage-3 rest (eqs. 10–15), the tier its capture region comes from and the
placement of the uncertainty set in it. :func:`_finish` works out the rest of a placed
candidate: the sampled start poses and the tool's start behind them, the approach check
(the first edge each finger meets must be its own facet), the guarantee of Fig. 11 over
the stage-3 entry interval, what the stage-3 proof rests on where it does not hold (the
proof gaps of ``docs/planning.md``), and, for the chosen corner only, the push distance
(approach + stage 2 + stage 3, or the capture set's settle distances) and the plan's
fields (path, final pose, spread advice, guarantee and nominal start). The candidates'
statuses are the planner's (:mod:`pushplan.planning`): a finished candidate says only
whether its approach is blocked.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from .capture_set import CaptureSet, rest_contacts_clear
from .geometry import FloatArray, Pose, box_samples, first_hits, rotate, wrap_angle
from .mechanics.guarantee import Guarantee, GuaranteeResult, guaranteed_class
from .mechanics.stage2 import CaptureRegion, SpreadStatus, contact_bound, recommended_spread
from .mechanics.stage3 import Stage3Result, vertex_position
from .mechanics.symmetry import ToolRotationResult
from .part import Part, PartCorner
from .placement import _near_range, _stage_entry
from .push_distance import _set_distance, push_distance_bound, stage2_distance
from .tool import Tool

__all__: list[str] = []


class _Candidate:
    """A corner under consideration (a plain class: the planner's own bookkeeping needs no
    generated methods, which cost start-up time)."""

    __slots__ = ("pc", "rot", "s3", "status", "scale", "margin", "margin_theta", "psi",
                 "shift", "region", "tier", "tier_scales", "analytic", "cset")

    def __init__(self, pc: PartCorner, rot: ToolRotationResult | None, s3: Stage3Result | None,
                 status: str, scale: float = 0.0, margin: float = -math.inf,
                 margin_theta: float = -math.inf, psi: float = math.nan,
                 shift: float = math.nan, region: Any = None) -> None:
        self.pc = pc
        self.rot = rot
        self.s3 = s3
        self.status = status
        self.scale = scale
        self.margin = margin
        self.margin_theta = margin_theta
        self.psi = psi
        self.shift = shift  # A: C_x = c(θ) + lateral + A
        self.region = region  # the tier the placement used (analytic: eqs. 2–7)
        self.tier = "none"
        self.tier_scales: tuple[tuple[str, float], ...] = ()
        self.analytic: CaptureRegion | None = region if isinstance(region, CaptureRegion) \
            else None
        self.cset: CaptureSet | None = None


class _Finished:
    """A candidate's guarantee and approach check (which, with it, rank the candidate:
    ``blocked`` when a finger meets another edge of the outline before the corner's
    facets), and how to work out the rest of its plan: push distance, final pose and
    spread, needed for the chosen corner only."""

    __slots__ = ("guarantee", "blocked", "fields")

    def __init__(self, guarantee: Guarantee, blocked: bool,
                 fields: Callable[[], dict[str, Any]]) -> None:
        self.guarantee = guarantee
        self.blocked = blocked
        self.fields = fields


def _finish(part: Part, c: _Candidate, base: Tool, pose: Pose,
            unc: tuple[float, float, float], mu: float, omega: float | None,
            clearance: float, tol: float, rho: float) -> _Finished:
    """Start pose, approach check and guarantee of a candidate; its push distance and final
    pose when asked (``_Finished.fields``). A blocked approach is for the planner to rank
    (the candidate's status and scale are left as they are)."""
    assert c.region is not None and c.s3 is not None and c.analytic is not None
    assert c.rot is not None
    rot = c.rot
    pc, s3 = c.pc, c.s3
    psi = c.psi
    tool = base.with_rotation(rot.gamma)
    u = np.array([math.sin(psi), -math.cos(psi)])  # x_G in W
    v = np.array([math.cos(psi), math.sin(psi)])  # y_G in W
    warnings: list[str] = []
    samples, world, g = _start(part, c, tool, pose, unc, clearance, u, v)
    tool_start = Pose(float(g[0]), float(g[1]), psi - math.pi / 2)
    blocked, cx, th, gap_m, gap_n = _approach(part, c, tool, samples, world, g, u, v,
                                              warnings)
    m_first, entry, lam0 = _stage_entry(c.analytic, s3, cx, th, gap_m, gap_n,
                                        (pc.reach_m[0], pc.reach_n[0]))
    # Stage 3 passes from the entry (between the start's ϑ0 and the bound) to ϑ_f.
    lo_d, hi_d = s3.domain
    first = np.clip(th, lo_d, hi_d)
    interval = (float(min(np.min(entry), np.min(first), s3.theta_f)),
                float(max(np.max(entry), np.max(first), s3.theta_f)))
    gres, proof_gaps = _stage3_guarantee(pc, tool, interval, c.tier)
    # Only the guaranteed tier proves a plan. The paper's method (eqs. 2–7 with Fig. 11 and
    # the checks above) is not a proof: a drawn plan that passes all of them still failed
    # in the simulator (docs/planning.md).
    verdict = c.tier

    def details() -> dict[str, Any]:
        distance, bound = _distance(c, tool, samples, g, u, th, gap_m, gap_n, m_first, entry,
                                    lam0, interval, mu, rho, tol, warnings)
        warnings.extend(proof_gaps)
        return _fields(part, c, tool, tool_start, pose, unc, mu, omega, g, u, v, distance,
                       bound, gres, verdict, warnings)

    return _Finished(gres.status, blocked, details)


def _start(part: Part, c: _Candidate, tool: Tool, pose: Pose,
           unc: tuple[float, float, float], clearance: float, u: FloatArray, v: FloatArray,
           ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The sampled start poses, the outline at each in W and the tool's start g in W.

    The uncertainty set is sampled at the achieved scale (at least the given one) for the
    checks, strictly inside the region when the given set does not fit: on its boundary
    the rotation sense, and so any distance bound, is undefined.
    """
    n, m = tool.n, tool.m
    r = tool.finger_radius
    s_eval = 1.0 if c.scale >= 1.0 else 0.9 * c.scale
    unc_eval = (unc[0] * s_eval, unc[1] * s_eval, unc[2] * s_eval)
    samples = box_samples(pose, unc_eval)
    outline = part.vertices
    world = rotate(outline[None, :, :], samples[:, None, 2]) + samples[:, None, :2]
    # Start distance: the fingers behind every possible position by ``clearance``.
    along = world @ v
    top_fingers = max(float(n[1]), float(m[1])) + r
    b = float(np.min(along)) - top_fingers - clearance
    a = -c.shift  # u·g
    g = a * u + b * v
    return samples, world, g


def _approach(part: Part, c: _Candidate, tool: Tool, samples: FloatArray, world: FloatArray,
              g: FloatArray, u: FloatArray, v: FloatArray, warnings: list[str],
              ) -> tuple[bool, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The approach check: the first edge each finger meets must be its own facet (or
    none), else the candidate is blocked (the planner's ``approach-blocked``). Returns
    whether it is, each sample's C_x and ϑ of the effective vertex in G, and the fingers'
    M and N travel to the first contact."""
    assert c.region is not None
    pc, reg = c.pc, c.region
    n, m = tool.n, tool.m
    r = tool.finger_radius
    # Each sample in G: the effective vertex's C_x, ϑ, and the outline.
    rel = world - g
    outline_g = np.stack([rel @ u, rel @ v], axis=-1)
    ev = rotate(np.asarray(pc.effective_vertex), samples[:, 2]) + samples[:, :2] - g
    cx = ev @ u
    th = _near_range(samples[:, 2] + pc.frame.theta - (c.psi - math.pi / 2), reg)
    # Approach: the first edge each finger meets must be its own facet (or none).
    fx = np.array([n[0] - r, n[0], n[0] + r, m[0] - r, m[0], m[0] + r])
    edge, yhit = first_hits(outline_g, fx)
    nn = len(part.vertices)
    own_n = (pc.index - 1) % nn
    own_m = pc.index
    hit_n = edge[:, :3]
    hit_m = edge[:, 3:]
    bad_n = np.any((hit_n >= 0) & (hit_n != own_n) & (hit_n != own_m), axis=1)
    bad_m = np.any((hit_m >= 0) & (hit_m != own_m) & (hit_m != own_n), axis=1)
    # (A simulated tier pushed the real outline: a finger that meets another edge there
    # has been simulated.)
    blocked = bool(np.any(bad_n | bad_m)) and c.tier != "simulated"
    if blocked:
        frac = float(np.mean(bad_n | bad_m))
        warnings.append(f"in {100 * frac:.0f}% of the sampled start poses a finger meets "
                        "another edge of the outline before the corner's facets")
    inside = reg.contains(cx, th)
    if c.scale >= 1.0 and not blocked and not np.all(inside):
        # Sampling tolerance of the placement: report honestly.
        warnings.append("a sampled start pose lies on the capture region's boundary")
    # First finger and the stage-3 entry range.
    gap_m = np.min(yhit[:, 3:], axis=1) - (m[1])
    gap_n = np.min(yhit[:, :3], axis=1) - (n[1])
    return blocked, cx, th, gap_m, gap_n


def _stage3_guarantee(pc: PartCorner, tool: Tool, interval: tuple[float, float], tier: str,
                      ) -> tuple[GuaranteeResult, list[str]]:
    """The plan's stage-3 guarantee over the orientations ``interval`` the part can pass
    through in stage 3 (from :func:`~pushplan.placement._stage_entry`'s bound to rest):
    Fig. 11's class (:func:`~pushplan.mechanics.guarantee.guaranteed_class`) with both
    contacts on their facets at every one of them (eq. 10; gap (b) of docs/planning.md),
    else ``may-fail`` with what leaves. A band in a capture set's guaranteed tier is proven
    with its own, narrower entry interval (docs/capture.md, "Stage 3"), so it stays
    ``guaranteed``. Returns the result and the warnings on the contacts."""
    gres = guaranteed_class(pc.corner, tool.n, tool.m, interval)
    if tier == "guaranteed":
        return replace(gres, status=Guarantee.GUARANTEED, leaves=()), []
    passing = np.linspace(interval[0], interval[1], 181)
    # (At a bound's end the first finger lies exactly at its flat part's start: allow the
    # rounding there, 1e-9 of the facet.)
    on = rest_contacts_clear(pc, tool, passing, -1e-9)
    if np.all(on):
        return gres, []
    idx = np.flatnonzero(~on)
    runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
    where = ", ".join(f"{math.degrees(float(passing[r[0]])):.1f} to "
                      f"{math.degrees(float(passing[r[-1]])):.1f} deg" for r in runs)
    return (replace(gres, status=Guarantee.MAY_FAIL),
            [f"a finger leaves its facet in stage 3 at ϑ = {where}"])


def _distance(c: _Candidate, tool: Tool, samples: FloatArray, g: FloatArray, u: FloatArray,
              th: FloatArray, gap_m: FloatArray, gap_n: FloatArray, m_first: np.ndarray,
              entry: FloatArray, lam0: FloatArray, interval: tuple[float, float], mu: float,
              rho: float, tol: float, warnings: list[str]) -> tuple[float, float]:
    """The push distance and the analytic bound: approach + stage 2 + stage 3
    (docs/planning.md); the distance from the capture set's settle distances when the
    plan rests on one."""
    assert c.s3 is not None
    pc, s3 = c.pc, c.s3
    n, m = tool.n, tool.m
    r = tool.finger_radius
    # A start from which neither finger meets the part (possible only when not even the
    # nominal pose fits, scale 0) bounds no distance: said, and left out of the maximum.
    reach = np.minimum(gap_m, gap_n)
    meets = np.isfinite(reach)
    if not np.all(meets):
        warnings.append(f"in {100 * (1 - float(np.mean(meets))):.0f}% of the sampled start "
                        "poses neither finger meets the part")
    approach = float(np.max(reach[meets])) if np.any(meets) else 0.0
    lam_b = np.where(m_first,
                     contact_bound(th, pc.alpha, pc.corner.com, mu, "M", lever_offset=r),
                     contact_bound(th, pc.alpha, pc.corner.com, mu, "N", lever_offset=r))
    tilt = np.where(m_first, th, np.pi - th - pc.alpha)
    xi_n = pc.corner.eta * math.sin(pc.alpha) - pc.corner.xi * math.cos(pc.alpha)
    height = np.where(m_first, pc.corner.xi, xi_n) - r
    stage2 = float(np.max(stage2_distance(lam0 - lam_b, tilt, np.abs(entry - th), height,
                                          rho, mu)))
    stage3 = push_distance_bound(pc.corner, n, m, s3.theta_f, interval, rho, tolerance=tol)
    bound = approach + stage2 + stage3
    distance = bound
    if c.cset is not None and c.tier != "none":
        from_set = _set_distance(c.cset, pc, samples, th, g, u, reach, rho)
        if math.isfinite(from_set):
            distance = from_set
        else:
            warnings.append("the capture set holds no settle distance for some sampled "
                            "start poses: the push distance is the bound")
    return distance, bound


def _fields(part: Part, c: _Candidate, tool: Tool, tool_start: Pose, pose: Pose,
            unc: tuple[float, float, float], mu: float, omega: float | None, g: FloatArray,
            u: FloatArray, v: FloatArray, distance: float, bound: float, gres: GuaranteeResult,
            verdict: str, warnings: list[str]) -> dict[str, Any]:
    """The plan's fields of a candidate pushed ``distance``: the path, the final pose, the
    spread's advice, the guarantee's warning and the nominal start."""
    assert c.region is not None and c.s3 is not None and c.rot is not None
    pc, s3, reg, rot = c.pc, c.s3, c.region, c.rot
    psi = c.psi
    n, m = tool.n, tool.m
    r = tool.finger_radius
    end = g + distance * v
    # Final pose: P' at rest in G, then in W, then B = P' ∘ (P' in B)^-1.
    vert = vertex_position(s3.theta_f, pc.alpha, n, m)
    tool_end = Pose(float(end[0]), float(end[1]), psi - math.pi / 2)
    p_world = tool_end.compose(Pose(float(vert[0]), float(vert[1]), s3.theta_f))
    b_world = p_world.compose(pc.effective_frame.inverse())
    final = Pose(b_world.x, b_world.y, float(wrap_angle(b_world.theta)))
    spread = recommended_spread(part, pc, tool, mu, lateral_uncertainty=unc[0] + unc[1])
    if c.tier not in ("guaranteed", "simulated"):
        warnings.extend(spread.warnings)  # (advice on eqs. 2–7's region)
    if gres.status is Guarantee.MAY_FAIL and gres.leaves:
        leaves = ", ".join(f"{math.degrees(a0):.1f} to {math.degrees(b0):.1f} deg"
                           for a0, b0 in gres.leaves)
        warnings.append(f"not in the guaranteed class (Fig. 11): the CoM leaves the contact "
                        f"normals' inner half-planes at ϑ = {leaves}")
    th0 = float(_near_range(pose.theta + pc.frame.theta - psi + math.pi / 2, reg))
    c0 = float((rotate(np.asarray(pc.effective_vertex), pose.theta)
                + np.array([pose.x, pose.y]) - g) @ u)
    tolerated = (unc[0] * c.scale, unc[1] * c.scale, unc[2] * c.scale)
    fields = {
        "gamma": rot.gamma, "psi": psi, "tool_start": tool_start,
        "finger_n": (float(n[0]), float(n[1])), "finger_m": (float(m[0]), float(m[1])),
        "finger_radius": r, "path_start": (float(g[0]), float(g[1])),
        "path_end": (float(end[0]), float(end[1])), "push_distance": distance,
        "theta_f": s3.theta_f, "final_pose": final,
        "target": omega if omega is not None else math.nan,
        "nominal": (c0, float(th0)), "margin": c.margin, "margin_theta": c.margin_theta,
        "scale": c.scale, "tolerated": tolerated, "guarantee": gres.status,
        "guarantee_interval": gres.interval, "guarantee_leaves": gres.leaves,
        "recommended_spread": spread.recommended, "warnings": tuple(warnings),
        # A tool wider than the part's smallest cross-section may let it slip through:
        # eqs. 2–7 do not cover that, so the paper's method proves nothing then.
        "capture": verdict if not (verdict == "guaranteed" and c.tier == "analytic" and
                                   spread.status is SpreadStatus.TOO_WIDE) else c.tier,
        "tier_scales": c.tier_scales, "push_distance_bound": bound,
        "pressure_models": c.cset.pressure_models if c.cset is not None else (),
        "push_distance_source": "capture-set" if c.cset is not None and
        math.isfinite(distance) and distance != bound else "bound",
    }
    return fields
