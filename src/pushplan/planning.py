"""Planning a push under pose uncertainty (Balorda & Bajd 1994, §II and §III, Fig. 4).

Given a part, its nominal pose in the world and the uncertainty ±ε_x, ±ε_y, ±ε_θ of that
pose, a two-finger tool and the finger friction μ_c, :func:`plan_push` ranks every convex
corner of the part and, for the best, returns a :class:`PushPlan`: the tool rotation γ
(eq. 16), the push direction ψ (§III: ψ = ω − ϑ_f + π/2), the tool's start pose and straight
path in the world, a safe push distance, the final part pose, the margins and whether the
push is in the guaranteed class (Fig. 11).

What is free, and what the planner decides (``docs/planning.md``):

* γ is chosen by eq. (16) for each corner (the most symmetric, most stable rest) and is not
  traded for capture margin.
* With a required final orientation ω of the part (of its body frame B; the corner's x_P,
  at the angle φ in B, then ends at ω + φ), ψ = ω + φ − ϑ_f + π/2 is fixed by (corner, γ),
  and so is the nominal orientation ϑ_0 = θ + φ − ψ + π/2 = ϑ_f − (ω − θ) of the corner in
  the tool frame: the part must turn by ω − θ, and that turn must lie in eq. (7). The only
  freedom left is the tool's lateral offset across the pushing direction (it slides the
  uncertainty set along C_x in Fig. 4) and its start distance (any, behind the part).
* Without ω (``target=None``), ψ is free as well: it places the uncertainty set in ϑ, and
  the final orientation follows as ω = ψ + ϑ_f − π/2 − φ.

The uncertainty set is mapped exactly into each corner's (C_x, ϑ) plane: ϑ = θ + φ − ψ + π/2
and C_x = x_G·(R(θ) C'_B + p) − x_G·g, so a rotation of the part about its reference point
(the origin of its body frame B, the pose's position) also moves the vertex across the push.
The planner maximises the scale s by which (ε_x, ε_y, ε_θ) can grow with the set still
inside the capture region; ``status`` is ``ok`` when s >= 1.

This module evaluates, ranks and refuses the corners and gives each its status; the
finishing of a placed candidate (start pose, approach check, proof gaps, push distance,
plan fields) is in :mod:`pushplan.plan_candidate`, eq. (16)'s tool rotations in
:mod:`pushplan.rest_rotation`, the placement in :mod:`pushplan.placement`, the push
distance in :mod:`pushplan.push_distance` and the result in :mod:`pushplan.plan_result`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, NoReturn

import numpy as np

from .capture_set import REST_MARGIN, CaptureSet, rest_contacts_clear
from .errors import InputError
from .geometry import FloatArray, Pose, check_finite, wrap_angle
from .mechanics.guarantee import Guarantee, two_contact_positions
from .mechanics.stage2 import capture_region, check_friction
from .mechanics.symmetry import RotationStatus, ToolRotationResult
from .part import Part, PartCorner
from .placement import SCALE_MAX, _fit_tiers, uncertainty_band
from .plan_candidate import _Candidate, _finish, _Finished
from .plan_result import (
    CaptureTier,
    CornerRank,
    CornerStatus,
    FinalOrientation,
    PlanStatus,
    PushPlan,
    Verification,
    final_orientation,
    plan_to_json,
)
from .push_distance import (
    DISTANCE_MARGIN_FRACTION as DISTANCE_MARGIN_FRACTION,
)
from .push_distance import (
    DISTANCE_MARGIN_RADIUS as DISTANCE_MARGIN_RADIUS,
)
from .push_distance import (
    SETTLE_TOLERANCE,
    distance_with_margin,
    push_distance_bound,
    stage2_distance,
)
from .push_distance import (
    _icr as _icr,
)
from .rest_rotation import _rotations, clear_rest_rotation
from .tool import Tool

__all__ = [
    "PlanStatus",
    "CornerStatus",
    "CaptureTier",
    "CornerRank",
    "PushPlan",
    "Verification",
    "plan_push",
    "push_distance_bound",
    "FinalOrientation",
    "distance_with_margin",
    "default_clearance",
    "CLEARANCE_FRACTION",
    "final_orientation",
    "stage2_distance",
    "check_uncertainty",
    "plan_to_json",
    "uncertainty_band",
    "clear_rest_rotation",
    "SCALE_MAX",
]

#: How the tiers rank when two corners both hold the set (the proven one first).
_TIER_RANK = {"analytic": 3, "guaranteed": 2, "simulated": 1}
#: With a target, capture sets are computed over the band's orientations ϑ0 ± ε_θ widened
#: by this much (radians) on each side: the tolerated scale is measured within it (at most
#: 1 + CAPTURE_WINDOW / ε_θ).
CAPTURE_WINDOW = math.radians(10.0)


#: The default start clearance of :func:`plan_push`, as a fraction of the part's radius ρ.
CLEARANCE_FRACTION = 0.1


def default_clearance(part: Part) -> float:
    """The start clearance :func:`plan_push` uses by default: CLEARANCE_FRACTION · ρ, ρ the
    part's radius (:meth:`Part.radius`), in the part's unit."""
    return CLEARANCE_FRACTION * part.radius()


def check_uncertainty(uncertainty: Any) -> tuple[float, float, float]:
    """(ε_x, ε_y, ε_θ), each finite and >= 0, or :class:`InputError`."""
    try:
        ex, ey, et = uncertainty
    except (TypeError, ValueError):
        raise InputError("uncertainty", uncertainty, "three numbers (ε_x, ε_y, ε_θ)") from None
    out = []
    for name, v in (("uncertainty.x", ex), ("uncertainty.y", ey), ("uncertainty.theta", et)):
        x = check_finite(name, v)
        if x < 0:
            raise InputError(name, v, "an uncertainty >= 0")
        out.append(x)
    if out[2] >= math.pi / 2:
        raise InputError("uncertainty.theta", et, "an orientation uncertainty below 90 degrees")
    return (out[0], out[1], out[2])


#: No plan for a part whose bounding-box diagonal (which bounds the distance of any two of
#: its points) is this many times smaller than the fingers' distance: it was given in
#: another unit than the tool.
_SCALE_MISMATCH = 10.0


def _check_part_scale(part: Part, tool: Tool) -> None:
    """When no corner can be planned: refuse a part far smaller than the tool in words that
    name the likely cause, a part in metres (or inches) with a tool in millimetres, as the
    files expect (without it the message blames the finger radius or the facets).

    Raises :class:`InputError` (field ``part``) saying how large the part is, or returns.
    """
    ext = np.ptp(part.vertices, axis=0)
    apart = float(np.hypot(*(np.asarray(tool.m) - np.asarray(tool.n))))
    if _SCALE_MISMATCH * float(np.hypot(*ext)) > apart:
        return
    def mm(x: float) -> str:  # 3 significant digits, no exponent (2000, 0.06)
        return np.format_float_positional(x, precision=3, unique=False, fractional=False,
                                          trim="-")

    across = float(np.max(ext))
    guess = "metres" if across * 200.0 <= apart else "centimetres or inches"
    raise InputError("part", f"{mm(across)} mm across", f"a part in millimetres like the "
                     f"tool (the part is {mm(across)} mm across, the fingers {mm(apart)} mm "
                     f"apart: {guess}? give millimetres)")


#: The most corners an error message lists one by one (the rest are counted).
_LISTED_CORNERS = 5


def _corner_listing(items: list[tuple[int, str]]) -> str:
    """``"0: no-minimum, 3: facet-too-short, … and 996 more (998 facet-too-short, 2
    no-minimum)"``: at most _LISTED_CORNERS corners by name, the rest counted by reason, so
    the message stays short for outlines of thousands of vertices."""
    shown = ", ".join(f"{k}: {status}" for k, status in items[:_LISTED_CORNERS])
    if len(items) <= _LISTED_CORNERS:
        return shown
    counts: dict[str, int] = {}
    for _, status in items:
        counts[status] = counts.get(status, 0) + 1
    tally = ", ".join(f"{n} {status}" for status, n in sorted(counts.items(),
                                                               key=lambda kv: -kv[1]))
    return f"{shown}, … and {len(items) - _LISTED_CORNERS} more ({tally})"


def plan_push(part: Part, tool: Tool, pose: Pose | tuple[float, float, float],
              uncertainty: tuple[float, float, float], *, mu_contact: float = 0.0,
              target: float | None = None, corner: int | None = None,
              clearance: float | None = None, settle_tolerance: float = SETTLE_TOLERANCE,
              psi_samples: int = 181,
              capture: Callable[[int, tuple[float, float] | None], CaptureSet] | None = None,
              ) -> PushPlan:
    """Plan a push of ``part`` from ``pose`` (± ``uncertainty``) with ``tool``.

    Parameters
    ----------
    part : Part
    tool : Tool
        Fingers at γ = 0 and the finger radius (its ``rotation`` is replaced by γ).
    pose : Pose or (x, y, θ)
        The nominal pose of the part's body frame B in the world (radians).
    uncertainty : (ε_x, ε_y, ε_θ)
        Half-widths of the pose uncertainty (world x, y and θ about B's origin).
    mu_contact : float
        Finger friction μ_c (plan with the lowest value you trust: the region only grows
        with μ_c).
    target : float or None
        The required world orientation ω of the part's body frame B after the push (the
        pushed corner's x_P then lies at ω + φ, φ its angle in B; for a part whose B is the
        corner's P this is the paper's ω). None lets the planner choose ψ.
    corner : int or None
        Push only this vertex (its index in the outline as given).
    clearance : float, optional
        Gap between the fingers and the nearest possible part position at the start, in
        the part's unit. Default :func:`default_clearance`: CLEARANCE_FRACTION of the
        part's radius ρ (so a part given in metres plans in metres).
    settle_tolerance : float
        The push distance bound settles ϑ to within this of ϑ_f.
    psi_samples : int
        ψ candidates per corner when ``target`` is None.
    capture : callable, optional
        ``capture(corner_index, theta_window)`` gives the corner's
        :class:`~pushplan.capture_set.CaptureSet` (for this tool and μ_c; e.g. through
        :class:`pushplan.sim.capture.CaptureCache`), over the orientations ϑ0 of
        ``theta_window`` (None: all; with ``target`` the band widened by CAPTURE_WINDOW).
        The set is then placed in its ``guaranteed`` tier if it fits, else in its
        ``simulated`` tier, and the push distance comes from the tier's settle
        distances. Corners are evaluated in the order of their analytic fit until one
        holds the set. Without it, the planner uses the paper's region (eqs. 2–7),
        ``capture`` is ``analytic`` and the push distance is the bound of
        :func:`push_distance_bound`.

    Returns
    -------
    PushPlan
        ``status`` is ``no-plan`` when no corner holds the whole uncertainty set; the plan
        then describes the best corner at its largest tolerated uncertainty (``tolerated``).

    Raises
    ------
    InputError
        For input no plan can be made of (``docs/api.md``): an invalid value, a ``corner``
        that is no convex vertex, a part far smaller than the tool (another unit), or a
        part and tool of which no corner can be held at any uncertainty (no corner has a
        capture region: the message gives the first corners' reasons and counts the rest).
        Whenever some corner can be held, a plan is returned, ``no-plan`` if the
        uncertainty does not fit.

    Examples
    --------
    >>> part = Part([(0, 0), (60, 0), (60, 50), (0, 50)], (28, 24))
    >>> plan = plan_push(part, Tool((-28.5, -2.5), (29.4, -2.5)), (0, 0, 0), (2, 2, 0.1),
    ...                  target=0.0)
    >>> plan.status.value
    'ok'
    """
    pose, unc, mu, omega, clearance = _check_inputs(part, pose, uncertainty, mu_contact,
                                                    target, clearance)
    # Plan about the part's nominal position and move the result back at the end: the plan
    # then does not depend on where the world's origin lies, and far from it no precision
    # is lost on the part's own scale (translation invariance, tests/property).
    origin = np.array([pose.x, pose.y])
    world_pose = pose
    pose = Pose(0.0, 0.0, pose.theta)
    r = tool.finger_radius
    pcs = (part.corner(corner, r),) if corner is not None else part.corners(r)
    base = tool.with_rotation(0.0)
    usable, outside = _usable_corners(pcs)
    rotations = _rotations(usable, base)
    cands = [_evaluate(pc, rot, base, mu, pose, unc, omega, psi_samples)
             for pc, rot in zip(usable, rotations, strict=True)]
    if capture is not None:
        _capture_pass(cands, capture, part, pose, unc, omega, psi_samples)
    results = _ranked(part, cands, base, pose, unc, mu, omega, clearance, settle_tolerance)
    ranking = _ranking(results, pcs, outside)
    best_c, best_info = results[0] if results else (None, None)
    if best_c is None or best_info is None:
        _refuse(part, base, r, cands)
    fields = _moved(best_info.fields(), origin)
    return PushPlan(
        status=PlanStatus.OK if best_c.status == "ok" else PlanStatus.NO_PLAN,
        part_name=part.name, corner_index=best_c.pc.source_index, alpha=best_c.pc.alpha,
        ranking=ranking, pose=world_pose, uncertainty=unc, mu_contact=mu,
        settle_tolerance=settle_tolerance, **fields,
    )


def _check_inputs(part: Part, pose: Pose | tuple[float, float, float], uncertainty: Any,
                  mu_contact: float, target: float | None, clearance: float | None,
                  ) -> tuple[Pose, tuple[float, float, float], float, float | None, float]:
    """:func:`plan_push`'s pose, uncertainty, μ_c, ω and clearance, checked (the clearance
    defaulted), or :class:`InputError`."""
    try:
        px, py, pt = (pose.x, pose.y, pose.theta) if isinstance(pose, Pose) else pose
    except (TypeError, ValueError):
        raise InputError("pose", pose, "three numbers (x, y, θ)") from None
    pose = Pose(check_finite("pose.x", px), check_finite("pose.y", py),
                check_finite("pose.theta", pt))
    unc = check_uncertainty(uncertainty)
    mu = check_friction("mu_contact", mu_contact)
    omega = None if target is None else check_finite("target", target)
    if clearance is None:
        clearance = default_clearance(part)
    elif not check_finite("clearance", clearance) > 0:
        raise InputError("clearance", clearance, "a clearance > 0")
    return pose, unc, mu, omega, clearance


def _usable_corners(pcs: tuple[PartCorner, ...]) -> tuple[list[PartCorner], list[int]]:
    """The corners with the CoM inside their wedge, and the others' indices (as given).

    A convex vertex of a non-convex outline may not have the CoM inside its wedge: the
    rotation-sense rules of stage 2 then do not apply, and it is no candidate. Raises
    :class:`InputError` when no corner is left.
    """
    usable: list[PartCorner] = []
    outside: list[int] = []
    for pc in pcs:
        if pc.com_inside_wedge:
            usable.append(pc)
        else:
            outside.append(pc.source_index)
    if not usable:
        raise InputError("corner", outside, "a convex corner with the centre of mass inside "
                         "its wedge")
    return usable, outside


def _evaluate(pc: PartCorner, rot: ToolRotationResult | None, base: Tool, mu: float,
              pose: Pose, unc: tuple[float, float, float], omega: float | None,
              psi_samples: int) -> _Candidate:
    """One corner by the paper's method: its stage-3 rest at γ (eqs. 10–16), the rest's
    contacts on their facets, and the uncertainty set placed in eqs. 2–7's region."""
    if rot is None:
        return _Candidate(pc, None, None, "facet-too-short")
    if rot.status is RotationStatus.NONE or not rot.stage3.stable:
        st = rot.stage3.status.value if not rot.stage3.stable else "no-minimum"
        return _Candidate(pc, rot, None, st)
    if not bool(rest_contacts_clear(pc, base.with_rotation(rot.gamma), rot.stage3.theta_f,
                                    REST_MARGIN)):
        rot = clear_rest_rotation(pc, base, rot)
    s3 = rot.stage3
    tool_g = base.with_rotation(rot.gamma)
    lam_m, lam_n = two_contact_positions(s3.theta_f, pc.alpha, s3.finger_n, s3.finger_m)
    if not (pc.reach_m[0] <= lam_m <= pc.reach_m[1] and
            pc.reach_n[0] <= lam_n <= pc.reach_n[1]):
        return _Candidate(pc, rot, s3, "facet-too-short")
    if not bool(rest_contacts_clear(pc, tool_g, s3.theta_f, REST_MARGIN)):
        # A rest on (or next to) a facet's end hangs on a vertex (docs/planning.md).
        return _Candidate(pc, rot, s3, "rest-at-facet-end")
    reg = capture_region(pc, tool_g, mu)
    cand = _Candidate(pc, rot, s3, "no-plan")
    cand.analytic = reg
    _place(cand, {"analytic": reg}, None, pose, unc, omega, psi_samples)
    return cand


def capture_window(theta_f: float, theta: float, eps_theta: float,
                   omega: float | None) -> tuple[float, float] | None:
    """The orientations ϑ0 of a corner's capture set the planner computes: with a target ω
    the band's ϑ0 = ϑ_f − (ω − θ) widened by ε_θ + :data:`CAPTURE_WINDOW` each side, else
    None (every orientation)."""
    if omega is None:
        return None
    th0 = theta_f - float(wrap_angle(omega - theta))
    wide = eps_theta + CAPTURE_WINDOW
    return (th0 - wide, th0 + wide)


def _capture_pass(cands: list[_Candidate],
                  capture: Callable[[int, tuple[float, float] | None], CaptureSet],
                  part: Part, pose: Pose, unc: tuple[float, float, float],
                  omega: float | None, psi_samples: int) -> None:
    """Place the uncertainty set in the corners' capture sets.

    Capture sets cost simulation: evaluate the corners in the order of their analytic fit
    and stage-3 depth until one holds the set; the rest are not evaluated
    (docs/planning.md).
    """
    pending = sorted((c for c in cands if c.analytic is not None),
                     key=lambda c: (c.scale, c.s3.depth if c.s3 else 0.0), reverse=True)
    found = False
    for cand in pending:
        if found:
            cand.status, cand.region, cand.tier = "not-evaluated", None, "none"
            continue
        assert cand.s3 is not None and cand.analytic is not None
        window = capture_window(cand.s3.theta_f, pose.theta, unc[2], omega)
        cset = capture(cand.pc.source_index, window)
        _place(cand, {"analytic": cand.analytic,
                      "guaranteed": cset.region("guaranteed", part),
                      "simulated": cset.region("simulated", part)},
               cset, pose, unc, omega, psi_samples)
        found = cand.status == "ok"


def _ranked(part: Part, cands: list[_Candidate], base: Tool, pose: Pose,
            unc: tuple[float, float, float], mu: float, omega: float | None,
            clearance: float, tol: float) -> list[tuple[_Candidate, _Finished | None]]:
    """The candidates best first, each held one with its approach check and guarantee (ρ,
    the part's radius plus the finger radius, for the push distance)."""
    rho = part.radius() + base.finger_radius
    order = sorted(cands, key=lambda c: (c.region is not None, c.scale, c.margin), reverse=True)
    results: list[tuple[_Candidate, _Finished | None]] = [
        (c, _finish(part, c, base, pose, unc, mu, omega, clearance, tol, rho))
        if c.region is not None else (c, None) for c in order]
    for c, info in results:
        if info is not None and info.blocked:
            # A finger meets another edge of the outline before the corner's facets.
            c.status, c.scale = "approach-blocked", 0.0
    # An approach check (another edge struck first) may demote a corner: re-rank.
    results.sort(key=lambda cr: (cr[1] is not None, cr[0].status == "ok",
                                 _TIER_RANK.get(cr[0].tier, 0), cr[0].scale, cr[0].margin),
                 reverse=True)
    return results


def _ranking(results: Sequence[tuple[_Candidate, _Finished | None]],
             pcs: tuple[PartCorner, ...], outside: list[int]) -> tuple[CornerRank, ...]:
    """Every corner's line, in the order of ``results``, then those outside their wedge."""
    return tuple(
        CornerRank(c.pc.source_index, c.pc.alpha, CornerStatus(c.status), c.scale, c.margin,
                   c.rot.gamma if c.s3 and c.rot else math.nan,
                   c.s3.theta_f if c.s3 else math.nan,
                   c.psi, info.guarantee if info else Guarantee.MAY_FAIL)
        for c, info in results) + tuple(
        CornerRank(pc.source_index, pc.alpha, CornerStatus.COM_OUTSIDE_WEDGE, 0.0, -math.inf,
                   math.nan, math.nan, math.nan, Guarantee.MAY_FAIL)
        for pc in pcs if pc.source_index in outside)


def _refuse(part: Part, base: Tool, r: float, cands: list[_Candidate]) -> NoReturn:
    """No corner can be held at any uncertainty: raise :class:`InputError` saying why."""
    _check_part_scale(part, base)
    every = _corner_listing([(c.pc.source_index, c.status) for c in cands])
    if r > 0 and all(c.status == "facet-too-short" for c in cands):
        raise InputError("finger_radius", r, "fingers small enough to touch both facets "
                         f"of a corner at rest (every corner: {every})")
    raise InputError("part", part.name, "a part with at least one corner that the tool "
                     f"can hold (every corner: {every})")


def _moved(fields: dict[str, Any], origin: FloatArray) -> dict[str, Any]:
    """The plan's poses and path, planned about the part's nominal position, in the world."""
    for key in ("tool_start", "final_pose"):
        q = fields[key]
        fields[key] = Pose(q.x + float(origin[0]), q.y + float(origin[1]), q.theta)
    for key in ("path_start", "path_end"):
        fields[key] = (fields[key][0] + float(origin[0]), fields[key][1] + float(origin[1]))
    return fields


def _place(cand: _Candidate, tiers: dict[str, Any], cset: CaptureSet | None, pose: Pose,
           unc: tuple[float, float, float], omega: float | None, psi_samples: int) -> None:
    """Place the uncertainty set in each tier of a corner and keep the tier the plan rests
    on: the strongest that holds the set (scale >= 1), else the largest."""
    pc, s3 = cand.pc, cand.s3
    assert s3 is not None
    names = ("analytic",) if cset is None else ("guaranteed", "simulated")
    used, fits = _fit_tiers(pc, s3.theta_f, tiers, names, pose, unc, omega, psi_samples)
    sc, mg, mt, ps, sh = fits[used]
    cand.status = "ok" if sc >= 1.0 else ("no-plan" if sc > 0.0 else "no-region")
    cand.scale, cand.margin, cand.margin_theta, cand.psi, cand.shift = sc, mg, mt, ps, sh
    cand.region = tiers[used]
    cand.tier = used if sc >= 1.0 else "none"
    cand.tier_scales = tuple((t, fits[t][0]) for t in tiers)
    cand.cset = cset
