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
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import _display
from ._serialize import SCHEMA_VERSION, from_dict, to_dict
from .capture_set import REST_MARGIN, CaptureSet, fingers_clear, rest_contacts_clear
from .corner import Corner
from .errors import InputError
from .geometry import (
    FloatArray,
    Pose,
    box_samples,
    check_finite,
    first_hits,
    rotate,
    unit,
    wrap_angle,
)
from .mechanics.guarantee import Guarantee, guaranteed_class, two_contact_positions
from .mechanics.stage2 import (
    CaptureRegion,
    SpreadStatus,
    capture_region,
    check_friction,
    contact_bound,
    recommended_spread,
)
from .mechanics.stage3 import (
    Stage3Result,
    analyze_stage3,
    com_path,
    stable_final_orientations,
    trig_coefficients,
    vertex_position,
)
from .mechanics.symmetry import (
    MIN_DOMAIN,
    RotationStatus,
    ToolRotationResult,
    best_tool_rotations,
    signed_symmetry,
)
from .part import Part, PartCorner
from .tool import Tool

__all__ = [
    "PlanStatus",
    "CornerStatus",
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

#: The largest uncertainty scale the planner reports (the set fits SCALE_MAX times over).
SCALE_MAX = 20.0
#: How the tiers rank when two corners both hold the set (the proven one first).
_TIER_RANK = {"analytic": 3, "guaranteed": 2, "simulated": 1}
#: With a target, capture sets are computed over the band's orientations ϑ0 ± ε_θ widened
#: by this much (radians) on each side: the tolerated scale is measured within it (at most
#: 1 + CAPTURE_WINDOW / ε_θ).
CAPTURE_WINDOW = math.radians(10.0)
#: The push distance from a capture set: its worst settle distance over the uncertainty
#: band, plus this fraction of it, plus this fraction of the part's radius ρ.
DISTANCE_MARGIN_FRACTION = 0.10
DISTANCE_MARGIN_RADIUS = 0.10


#: The default start clearance of :func:`plan_push`, as a fraction of the part's radius ρ.
CLEARANCE_FRACTION = 0.1


def default_clearance(part: Part) -> float:
    """The start clearance :func:`plan_push` uses by default: CLEARANCE_FRACTION · ρ, ρ the
    part's radius (:meth:`Part.radius`), in the part's unit."""
    return CLEARANCE_FRACTION * part.radius()


def distance_with_margin(settle: float, rho: float) -> float:
    """A push distance from a simulated settle distance: + DISTANCE_MARGIN_FRACTION of it
    + DISTANCE_MARGIN_RADIUS ρ (the margins the capture sets' distances carry)."""
    return settle * (1 + DISTANCE_MARGIN_FRACTION) + DISTANCE_MARGIN_RADIUS * rho
#: Orientation tolerance (radians) to which the push distance bound settles the part.
SETTLE_TOLERANCE = math.radians(0.1)
_GAMMA_SAMPLES = 1801


class PlanStatus(enum.StrEnum):
    """Whether the whole uncertainty set fits the capture region of the chosen corner."""

    OK = "ok"
    NO_PLAN = "no-plan"


class CornerStatus(enum.StrEnum):
    """One corner's outcome in the ranking (str-valued: equal to its value, and written as
    it in JSON)."""

    #: The corner holds the whole uncertainty set.
    OK = "ok"
    #: It holds the set at a smaller uncertainty only.
    NO_PLAN = "no-plan"
    #: Its capture region holds none of the set.
    NO_REGION = "no-region"
    #: Stage 3 (eqs. 10–15) has no stable rest for any γ (Fig. 9).
    NO_MINIMUM = "no-minimum"
    #: The two-contact domain of eqs. (14)–(15) is empty.
    EMPTY_DOMAIN = "empty-domain"
    #: M = N, M not to the right of N, or parallel contact normals.
    DEGENERATE_TOOL = "degenerate-tool"
    #: A rest contact lies off its facet (the facet is shorter than the rest needs).
    FACET_TOO_SHORT = "facet-too-short"
    #: The rest hangs on (or next to) a facet's far vertex.
    REST_AT_FACET_END = "rest-at-facet-end"
    #: A finger meets another edge of the outline before the corner's facets.
    APPROACH_BLOCKED = "approach-blocked"
    #: The centre of mass lies outside the corner's wedge (a convex vertex of a non-convex
    #: outline).
    COM_OUTSIDE_WEDGE = "com-outside-wedge"
    #: Not evaluated: another corner's capture set held the uncertainty set first.
    NOT_EVALUATED = "not-evaluated"


@dataclass(frozen=True)
class CornerRank:
    """One corner's line in the ranking.

    Attributes
    ----------
    corner_index : int
        The vertex's index in the part's outline as given (the file's numbering).
    alpha : float
    status : CornerStatus
        ``ok``, ``no-plan`` (fits at a smaller uncertainty), or why the corner cannot be
        pushed: a stage-3 status (``no-minimum``, ``empty-domain``, ``degenerate-tool``),
        ``facet-too-short`` (a rest contact lies off its facet), ``no-region`` and the
        other members of :class:`CornerStatus`.
    scale : float
        The largest uncertainty scale s that fits (0 if none).
    margin : float
        Lateral room (part's length unit) left at the given uncertainty (negative: short).
    gamma, theta_f, psi : float
        γ, ϑ_f and ψ for this corner (NaN if not pushable).
    guarantee : Guarantee
        ``guaranteed`` or ``may-fail`` (Fig. 11).
    """

    corner_index: int
    alpha: float
    status: CornerStatus
    scale: float
    margin: float
    gamma: float
    theta_f: float
    psi: float
    guarantee: Guarantee

    def __post_init__(self) -> None:
        object.__setattr__(self, "status", CornerStatus(self.status))
        object.__setattr__(self, "guarantee", Guarantee(self.guarantee))


@dataclass(frozen=True)
class Verification:
    """A plan pushed in the simulator before it is handed out.

    Attributes
    ----------
    pushes, succeeded : int
        Pushes simulated (the uncertainty box's corners and a seeded sample from inside,
        under every model of ``pressure_models``) and how many ended as planned.
    worst_error : float
        The largest deviation of a final orientation from the plan's (radians; inf when a
        push did not end with the corner between the fingers).
    pressure_models : tuple of str
    tolerance : float
        The deviation a push may have and still count as planned.
    seed : int
    settle_max : float
        The longest travel from the plan's start after which a push had settled (NaN when
        one had not).
    wiggle : (amplitude, frequency) or None
        The pushes wiggled the fingers so (§II-C).
    """

    pushes: int
    succeeded: int
    worst_error: float
    pressure_models: tuple[str, ...]
    tolerance: float
    seed: int
    settle_max: float = math.nan
    wiggle: tuple[float, float] | None = None

    @property
    def passed(self) -> bool:
        return self.succeeded == self.pushes


@dataclass(frozen=True)
class PushPlan:
    """A planned push (Balorda & Bajd 1994, Figs. 1 and 4), in the world frame W.

    Lengths in the part's unit, angles in radians (files and the CLI: mm and degrees).

    Attributes
    ----------
    status : PlanStatus
    part_name : str
    corner_index : int
        The pushed vertex in the part's outline as given.
    alpha : float
        Its vertex angle α.
    gamma : float
        Tool rotation γ (eq. 16), counter-clockwise positive about the origin of G.
    psi : float
        Push direction ψ: the world angle of y_G.
    tool_start : Pose
        The tool frame G in W at the start (``theta = ψ − π/2``).
    finger_n, finger_m : (x, y)
        The finger centres in G after γ.
    finger_radius : float
    path_start, path_end : (x, y)
        The straight path of G's origin in W.
    push_distance : float
        A safe bound on the travel (approach + stage 2 + stage 3 to within
        ``settle_tolerance`` of ϑ_f; see :func:`push_distance_bound`).
    theta_f : float
        The final orientation ϑ_f of the corner in G (eqs. 13–15).
    final_pose : Pose
        The predicted pose of the part's body frame B in W when the tool stops.
    target : float
        The required final orientation ω of B in W (NaN: chosen by the planner).
    nominal : (float, float)
        The nominal (C_x, ϑ_0) of the effective vertex in G at the start (Fig. 4's centre).
    margin : float
        Lateral room: the smallest distance, across the push, from the uncertainty set to
        the capture region's boundary (negative: by how much it sticks out).
    margin_theta : float
        Orientation room: how far the set's ϑ range lies inside the region's (eq. 7).
    scale : float
        The largest s for which s·(ε_x, ε_y, ε_θ) still fits (capped at SCALE_MAX).
    tolerated : (float, float, float)
        s·(ε_x, ε_y, ε_θ): the largest uncertainty this corner tolerates.
    guarantee : Guarantee
    guarantee_interval : (float, float)
        The stage-3 orientations the part may pass through (checked for Fig. 11).
    guarantee_leaves : tuple of (float, float)
        Where in them the CoM leaves the inner half-planes.
    pose, uncertainty : the nominal part pose (x, y, θ) and (ε_x, ε_y, ε_θ) planned for.
    mu_contact : float
    settle_tolerance : float
    recommended_spread : float
        The recommended finger spread (after eq. 7) for this corner.
    warnings : tuple of str
    ranking : tuple of CornerRank
        Every convex corner, best first.
    capture : str
        What the plan rests on (``docs/planning.md``): ``guaranteed`` (proven for every
        support pressure centred at the CoM and every start in the set), ``simulated``
        (the set lies in the capture set's simulated tier: captured under every model of
        ``pressure_models``, not proven), ``analytic`` (planned without capture sets: the
        set lies in eqs. 2–7's region, but stage 3 is not proven) or ``none`` (no-plan).
    tier_scales : tuple of (str, float)
        The largest uncertainty scale each tier holds for this corner.
    push_distance_bound : float
        The analytic bound of :func:`push_distance_bound` (approach + stage 2 + stage 3);
        ``push_distance`` is this bound only when planned without capture sets.
    pressure_models : tuple of str
        The pressure family of the simulated tier (empty without capture sets).
    verified : Verification or None
        The check of the plan in the simulator (:func:`pushplan.sim.verify.verify_plan`),
        None when not checked.
    """

    status: PlanStatus
    part_name: str
    corner_index: int
    alpha: float
    gamma: float
    psi: float
    tool_start: Pose
    finger_n: tuple[float, float]
    finger_m: tuple[float, float]
    finger_radius: float
    path_start: tuple[float, float]
    path_end: tuple[float, float]
    push_distance: float
    theta_f: float
    final_pose: Pose
    target: float
    nominal: tuple[float, float]
    margin: float
    margin_theta: float
    scale: float
    tolerated: tuple[float, float, float]
    guarantee: Guarantee
    guarantee_interval: tuple[float, float]
    guarantee_leaves: tuple[tuple[float, float], ...]
    pose: Pose
    uncertainty: tuple[float, float, float]
    mu_contact: float
    settle_tolerance: float
    recommended_spread: float
    warnings: tuple[str, ...]
    ranking: tuple[CornerRank, ...]
    capture: str = "analytic"
    tier_scales: tuple[tuple[str, float], ...] = ()
    push_distance_bound: float = math.nan
    pressure_models: tuple[str, ...] = ()
    verified: Verification | None = None
    push_distance_source: str = "bound"
    schema_version: int = SCHEMA_VERSION

    @property
    def ok(self) -> bool:
        return self.status is PlanStatus.OK

    def with_push_distance(self, distance: float, source: str) -> PushPlan:
        """The plan pushing ``distance`` instead (``source`` says where it comes from): the
        path's end and the predicted final pose move along ψ with the tool (at rest the
        part goes with the fingers)."""
        d = check_finite("push_distance", distance)
        if d <= 0:
            raise InputError("push_distance", distance, "a push distance > 0")
        v = unit(self.psi)
        shift = (d - self.push_distance) * v
        fp = self.final_pose
        end = np.asarray(self.path_start) + d * v
        from dataclasses import replace

        return replace(self, push_distance=d, path_end=(float(end[0]), float(end[1])),
                       final_pose=Pose(fp.x + float(shift[0]), fp.y + float(shift[1]),
                                       fp.theta), push_distance_source=source)

    @property
    def tool_end(self) -> Pose:
        """The tool frame G in W when the push ends."""
        return Pose(self.path_end[0], self.path_end[1], self.tool_start.theta)

    def fingers_world(self, travelled: float = 0.0) -> FloatArray:
        """The finger centres N, M in W after the tool has travelled ``travelled``, (2, 2)."""
        pts = np.array([self.finger_n, self.finger_m], dtype=float)
        pts[:, 1] += travelled
        return self.tool_start.apply(pts)

    def to_dict(self) -> dict[str, Any]:
        return to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PushPlan:
        return from_dict(cls, data)

    def plot(self, part: Part | None = None, ax: Any = None) -> Any:
        """Draw the push in the world (needs the ``plot`` extra); returns the Axes.

        With ``part`` its outline is drawn at the start and final poses, else its frame.
        """
        return _display.plot(self, part, ax)

    def _repr_html_(self) -> str:
        """The plan's numbers and warnings as an HTML table, for Jupyter."""
        return _display.repr_html(self)


# --------------------------------------------------------------------------- tool rotation

# ------------------------------------------------------------------------- push distance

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


# ------------------------------------------------------------------------------ planning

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
                 gap_m: FloatArray, gap_n: FloatArray,
                 ) -> tuple[np.ndarray, FloatArray, FloatArray, np.ndarray]:
    """First finger, stage-2 rotation and the stage-3 entry bound for sample starts.

    During stage 2 a contact only slides away from the vertex (or sticks), so for M first
    the part enters stage 3 at the latest where the two-contact position λ_M^(2)(ϑ) =
    |D| sin(α + ϑ − β)/sin α falls to the first contact λ_0; for N first, λ_N^(2)(ϑ) =
    |D| sin(ϑ − β)/sin α (``docs/planning.md``).

    Returns
    -------
    m_first : bool array
    entry : the entry-orientation bound per sample
    lam0 : the first contact's distance from C'
    beyond : bool array
        Where the bound lies outside the stage-3 domain: the entry is then cut to the
        domain's end, and the part may turn past it before the second finger strikes.
    """
    a = region.alpha
    n = np.asarray(region.finger_n)
    m = np.asarray(region.finger_m)
    d = m - n
    dd = float(np.hypot(*d))
    beta = math.atan2(float(d[1]), float(d[0]))
    lo, hi = s3.domain
    m_first = gap_m <= gap_n
    lam_m0 = (m[0] - cx) / np.cos(th)
    lam_n0 = (n[0] - cx) / np.cos(th + a)
    q_m = np.clip(lam_m0 * math.sin(a) / dd, -1.0, 1.0)
    q_n = np.clip(lam_n0 * math.sin(a) / dd, -1.0, 1.0)
    raw_m = np.maximum(th, np.pi - np.arcsin(q_m) - a + beta)
    raw_n = np.minimum(th, beta + np.arcsin(q_n))
    raw = np.where(m_first, raw_m, raw_n)
    entry = np.clip(raw, lo, hi)
    lam0 = np.where(m_first, lam_m0, lam_n0)
    return m_first, entry, lam0, np.asarray((raw < lo) | (raw > hi))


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
    # Plan about the part's nominal position and move the result back at the end: the plan
    # then does not depend on where the world's origin lies, and far from it no precision
    # is lost on the part's own scale (translation invariance, tests/property).
    origin = np.array([pose.x, pose.y])
    world_pose = pose
    pose = Pose(0.0, 0.0, pose.theta)
    r = tool.finger_radius
    if corner is not None:
        pcs: tuple[PartCorner, ...] = (part.corner(corner, r),)
    else:
        pcs = part.corners(r)
    base = tool.with_rotation(0.0)
    # A convex vertex of a non-convex outline may not have the CoM inside its wedge: the
    # rotation-sense rules of stage 2 then do not apply, and it is no candidate.
    usable: list[PartCorner] = []
    outside: list[int] = []
    for pc in pcs:
        try:
            pc.corner  # noqa: B018 (validates the wedge)
            usable.append(pc)
        except InputError:
            outside.append(pc.source_index)
    if not usable:
        raise InputError("corner", outside, "a convex corner with the centre of mass inside "
                         "its wedge")
    # Fingers |M − N| apart cannot both rest on facets whose reaches sum to less (the
    # triangle inequality, at every γ): such a corner is "facet-too-short" without the
    # tool-rotation search, which fine outlines (flattened arcs) would pay at every vertex.
    spread = math.dist(base.n, base.m)
    short = [pc.reach_n[1] + pc.reach_m[1] < spread / (1.0 + 1e-9) for pc in usable]
    rotations = iter(best_tool_rotations([pc.corner for pc, s in zip(usable, short, strict=True)
                                      if not s], base))
    rho = part.radius() + r
    cands: list[_Candidate] = []
    for pc, too_short in zip(usable, short, strict=True):
        if too_short:
            cands.append(_Candidate(pc, None, None, "facet-too-short"))
            continue
        rot = next(rotations)
        if rot.status is RotationStatus.NONE or not rot.stage3.stable:
            st = rot.stage3.status.value if not rot.stage3.stable else "no-minimum"
            cands.append(_Candidate(pc, rot, None, st))
            continue
        if not bool(rest_contacts_clear(pc, base.with_rotation(rot.gamma), rot.stage3.theta_f,
                                        REST_MARGIN)):
            rot = clear_rest_rotation(pc, base, rot)
        s3 = rot.stage3
        tool_g = base.with_rotation(rot.gamma)
        lam_m, lam_n = two_contact_positions(s3.theta_f, pc.alpha, s3.finger_n, s3.finger_m)
        if not (pc.reach_m[0] <= lam_m <= pc.reach_m[1] and
                pc.reach_n[0] <= lam_n <= pc.reach_n[1]):
            cands.append(_Candidate(pc, rot, s3, "facet-too-short"))
            continue
        if not bool(rest_contacts_clear(pc, tool_g, s3.theta_f, REST_MARGIN)):
            # A rest on (or next to) a facet's end hangs on a vertex (docs/planning.md).
            cands.append(_Candidate(pc, rot, s3, "rest-at-facet-end"))
            continue
        reg = capture_region(pc, tool_g, mu)
        cand = _Candidate(pc, rot, s3, "no-plan")
        cand.analytic = reg
        _place(cand, {"analytic": reg}, None, pose, unc, omega, psi_samples)
        cands.append(cand)
    if capture is not None:
        # Capture sets cost simulation: evaluate the corners in the order of their
        # analytic fit and stage-3 depth until one holds the set; the rest are not
        # evaluated (docs/planning.md).
        pending = sorted((c for c in cands if c.analytic is not None),
                         key=lambda c: (c.scale, c.s3.depth if c.s3 else 0.0), reverse=True)
        found = False
        for cand in pending:
            if found:
                cand.status, cand.region, cand.tier = "not-evaluated", None, "none"
                continue
            assert cand.s3 is not None and cand.analytic is not None
            window = None
            if omega is not None:
                th0 = cand.s3.theta_f - float(wrap_angle(omega - pose.theta))
                wide = unc[2] + CAPTURE_WINDOW
                window = (th0 - wide, th0 + wide)
            cset = capture(cand.pc.source_index, window)
            _place(cand, {"analytic": cand.analytic,
                          "guaranteed": cset.region("guaranteed", part),
                          "simulated": cset.region("simulated", part)},
                   cset, pose, unc, omega, psi_samples)
            found = cand.status == "ok"
    order = sorted(cands, key=lambda c: (c.region is not None, c.scale, c.margin), reverse=True)
    results = [(c, _finish(part, c, base, pose, unc, mu, omega, clearance, settle_tolerance,
                           rho)) if c.region is not None else (c, None) for c in order]
    # An approach check (another edge struck first) may demote a corner: re-rank.
    results.sort(key=lambda cr: (cr[1] is not None, cr[0].status == "ok",
                                 _TIER_RANK.get(cr[0].tier, 0), cr[0].scale, cr[0].margin),
                 reverse=True)
    ranking = tuple(
        CornerRank(c.pc.source_index, c.pc.alpha, CornerStatus(c.status), c.scale, c.margin,
                   c.rot.gamma if c.s3 and c.rot else math.nan,
                   c.s3.theta_f if c.s3 else math.nan,
                   c.psi, info.guarantee if info else Guarantee.MAY_FAIL)
        for c, info in results) + tuple(
        CornerRank(pc.source_index, pc.alpha, CornerStatus.COM_OUTSIDE_WEDGE, 0.0, -math.inf,
                   math.nan, math.nan, math.nan, Guarantee.MAY_FAIL)
        for pc in pcs if pc.source_index in outside)
    best_c, best_info = results[0] if results else (None, None)
    if best_c is None or best_info is None:
        _check_part_scale(part, base)
        every = _corner_listing([(c.pc.source_index, c.status) for c in cands])
        if r > 0 and all(c.status == "facet-too-short" for c in cands):
            raise InputError("finger_radius", r, "fingers small enough to touch both facets "
                             f"of a corner at rest (every corner: {every})")
        raise InputError("part", part.name, "a part with at least one corner that the tool "
                         f"can hold (every corner: {every})")
    fields = best_info.fields()
    for key in ("tool_start", "final_pose"):
        q = fields[key]
        fields[key] = Pose(q.x + float(origin[0]), q.y + float(origin[1]), q.theta)
    for key in ("path_start", "path_end"):
        fields[key] = (fields[key][0] + float(origin[0]), fields[key][1] + float(origin[1]))
    return PushPlan(
        status=PlanStatus.OK if best_c.status == "ok" else PlanStatus.NO_PLAN,
        part_name=part.name, corner_index=best_c.pc.source_index, alpha=best_c.pc.alpha,
        ranking=ranking, pose=world_pose, uncertainty=unc, mu_contact=mu,
        settle_tolerance=settle_tolerance, **fields,
    )


def _place(cand: _Candidate, tiers: dict[str, Any], cset: CaptureSet | None, pose: Pose,
           unc: tuple[float, float, float], omega: float | None, psi_samples: int) -> None:
    """Place the uncertainty set in each tier of a corner and keep the tier the plan rests
    on: the strongest that holds the set (scale >= 1), else the largest."""
    pc, s3 = cand.pc, cand.s3
    assert s3 is not None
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
            psis = np.array([omega + phi - s3.theta_f + np.pi / 2])
        else:
            th0 = np.linspace(lo, hi, psi_samples + 2)[1:-1]
            psis = pose.theta + phi - th0 + np.pi / 2
        scale, shift, margin, mth = _placement(treg, vb, phi, pose, unc, psis)
        best = int(np.lexsort((margin, scale))[-1])
        fits[name] = (float(scale[best]), float(margin[best]), float(mth[best]),
                      float(wrap_angle(psis[best])), float(shift[best]))
    names = ("analytic",) if cset is None else ("guaranteed", "simulated")
    used = next((t for t in names if fits[t][0] >= 1.0), names[-1])
    sc, mg, mt, ps, sh = fits[used]
    cand.status = "ok" if sc >= 1.0 else ("no-plan" if sc > 0.0 else "no-region")
    cand.scale, cand.margin, cand.margin_theta, cand.psi, cand.shift = sc, mg, mt, ps, sh
    cand.region = tiers[used]
    cand.tier = used if sc >= 1.0 else "none"
    cand.tier_scales = tuple((t, fits[t][0]) for t in tiers)
    cand.cset = cset


def clear_rest_rotation(pc: PartCorner, base: Tool, rot: ToolRotationResult,
                    samples: int = _GAMMA_SAMPLES // 2) -> ToolRotationResult:
    """Eq. (16) under the constraint that the rest stays clear of the facets' ends.

    Where the most symmetric γ puts a rest contact within REST_MARGIN of a facet's end
    (there the part hangs on a vertex: gap (a) of docs/planning.md), the γ with the
    smallest |d| among those whose stable rest keeps both contacts clear, on a grid of
    ``samples`` rotations over (−π/2, π/2); ``rot`` itself when there is none.
    """
    g = np.linspace(-math.pi / 2, math.pi / 2, samples + 2)[1:-1]
    corner = pc.corner
    d, width = signed_symmetry(g, corner.alpha, corner.com, base.n, base.m)
    ok = (width >= MIN_DOMAIN) & np.isfinite(d)
    order = np.flatnonzero(ok)[np.argsort(np.abs(d[ok]))][:200]
    if order.size == 0:
        return rot
    # Every candidate's rest in one closed-form call; a result only for the one chosen.
    ns = rotate(base.finger_n, g[order])
    ms = rotate(base.finger_m, g[order])
    theta = stable_final_orientations(corner, ns, ms)
    stable = np.isfinite(theta)
    clear = np.zeros(order.size, dtype=bool)
    if stable.any():
        clear[stable] = fingers_clear(pc, ns[stable], ms[stable], theta[stable], REST_MARGIN)
    if not clear.any():
        return rot
    k = int(order[np.argmax(clear)])
    s3 = analyze_stage3(corner, base.with_rotation(float(g[k])))
    return ToolRotationResult(RotationStatus.UNBALANCED, float(g[k]), float(d[k]),
                              s3.theta_f, s3, (), MIN_DOMAIN, "symmetry-facet-clear")


class _Finished:
    """A candidate's guarantee after the approach check (which, with it, ranks the
    candidate), and how to work out the rest of its plan: push distance, final pose and
    spread, needed for the chosen corner only."""

    __slots__ = ("guarantee", "fields")

    def __init__(self, guarantee: Guarantee, fields: Callable[[], dict[str, Any]]) -> None:
        self.guarantee = guarantee
        self.fields = fields


def _finish(part: Part, c: _Candidate, base: Tool, pose: Pose,
            unc: tuple[float, float, float], mu: float, omega: float | None,
            clearance: float, tol: float, rho: float) -> _Finished:
    """Start pose, approach check and guarantee of a candidate; its push distance and final
    pose when asked (``_Finished.fields``)."""
    assert c.region is not None and c.s3 is not None and c.analytic is not None
    assert c.rot is not None
    rot = c.rot
    pc, s3, reg = c.pc, c.s3, c.region
    psi = c.psi
    tool = base.with_rotation(rot.gamma)
    n, m = tool.n, tool.m
    r = tool.finger_radius
    u = np.array([math.sin(psi), -math.cos(psi)])  # x_G in W
    v = np.array([math.cos(psi), math.sin(psi)])  # y_G in W
    warnings: list[str] = []
    # The uncertainty set at the achieved scale (at least the given one) for the checks.
    # (strictly inside the region when the given set does not fit: on its boundary the
    # rotation sense, and so any distance bound, is undefined).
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
    tool_start = Pose(float(g[0]), float(g[1]), psi - math.pi / 2)
    # Each sample in G: the effective vertex's C_x, ϑ, and the outline.
    rel = world - g
    outline_g = np.stack([rel @ u, rel @ v], axis=-1)
    ev = rotate(np.asarray(pc.effective_vertex), samples[:, 2]) + samples[:, :2] - g
    cx = ev @ u
    th = _near_range(samples[:, 2] + pc.frame.theta - (psi - math.pi / 2), reg)
    # Approach: the first edge each finger meets must be its own facet (or none).
    fx = np.array([n[0] - r, n[0], n[0] + r, m[0] - r, m[0], m[0] + r])
    edge, yhit = first_hits(outline_g, fx)
    nn = len(outline)
    own_n = (pc.index - 1) % nn
    own_m = pc.index
    hit_n = edge[:, :3]
    hit_m = edge[:, 3:]
    bad_n = np.any((hit_n >= 0) & (hit_n != own_n) & (hit_n != own_m), axis=1)
    bad_m = np.any((hit_m >= 0) & (hit_m != own_m) & (hit_m != own_n), axis=1)
    if np.any(bad_n | bad_m) and c.tier != "simulated":
        # (A simulated tier pushed the real outline: a finger that meets another edge
        # there has been simulated.)
        frac = float(np.mean(bad_n | bad_m))
        warnings.append(f"in {100 * frac:.0f}% of the sampled start poses a finger meets "
                        "another edge of the outline before the corner's facets")
        c.status = "approach-blocked"
        c.scale = 0.0
    inside = reg.contains(cx, th)
    if c.scale >= 1.0 and not np.all(inside):
        # Sampling tolerance of the placement: report honestly.
        warnings.append("a sampled start pose lies on the capture region's boundary")
    # First finger and the stage-3 entry range.
    gap_m = np.min(yhit[:, 3:], axis=1) - (m[1])
    gap_n = np.min(yhit[:, :3], axis=1) - (n[1])
    m_first, entry, lam0, beyond = _stage_entry(c.analytic, s3, cx, th, gap_m, gap_n)
    interval = (float(min(np.min(entry), s3.theta_f)), float(max(np.max(entry), s3.theta_f)))
    gres = guaranteed_class(pc.corner, n, m, interval)
    # What the stage-3 proof rests on besides Fig. 11: the entry bound inside the domain
    # (else the part may turn past it first) and both contacts on their facets at every
    # orientation between entry and rest (gaps (b) and (c) of docs/planning.md).
    proof_gaps: list[str] = []
    if np.any(beyond):
        lo_d, hi_d = s3.domain
        proof_gaps.append(f"in {100 * float(np.mean(beyond)):.0f}% of the sampled start poses "
                          "the stage-2 turn may pass the end of the stage-3 domain "
                          f"({math.degrees(lo_d):.1f} to {math.degrees(hi_d):.1f} deg) before "
                          "the second finger strikes")
    passing = np.linspace(interval[0], interval[1], 181)
    on = rest_contacts_clear(pc, tool, passing, 0.0)
    if not np.all(on):
        off = passing[~on]
        proof_gaps.append("a finger leaves its facet in stage 3 between ϑ = "
                          f"{math.degrees(float(off.min())):.1f} and "
                          f"{math.degrees(float(off.max())):.1f} deg")
    # Only the guaranteed tier proves a plan. The paper's method (eqs. 2–7 with Fig. 11 and
    # the checks above) is not a proof: a drawn plan that passes all of them still failed
    # in the simulator (docs/planning.md).
    verdict = c.tier

    def details() -> dict[str, Any]:
        # Push distance: approach + stage 2 + stage 3 (docs/planning.md).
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
        warnings.extend(proof_gaps if c.tier in ("analytic", "guaranteed") else ())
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
        if gres.status is Guarantee.MAY_FAIL:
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

    return _Finished(gres.status, details)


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


def _finite(x: float) -> float | None:
    return x if math.isfinite(x) else None


@dataclass(frozen=True)
class FinalOrientation:
    """The part's predicted final orientation in the world, with the interval it may end in.

    Attributes
    ----------
    theta : float
        The plan's prediction (frictionless fingers: ϑ_f of eqs. 13–15), world radians.
    interval : (float, float)
        Where the part may come to rest: with finger friction (μ_c > 0) and no wiggle,
        eq. 17's rest interval (Fig. 11) around ϑ_f; else (θ, θ). NaN without a plan.
    basis : str
        ``frictionless`` or ``finger friction (eq. 17)``.
    """

    theta: float
    interval: tuple[float, float]
    basis: str

    def to_json(self) -> dict[str, Any]:
        """In degrees, as every command writes it."""
        deg = math.degrees
        return {"predicted_deg": _finite(deg(self.theta)),
                "interval_deg": [_finite(deg(self.interval[0])), _finite(deg(self.interval[1]))],
                "basis": self.basis}

    def describe(self) -> str:
        """One sentence fragment, the same in every output: ``0.0 deg`` or ``between -6.4
        and 0.0 deg (finger friction (eq. 17); 0.0 deg frictionless)``."""
        deg = math.degrees
        if not math.isfinite(self.theta):
            return "-"
        lo, hi = self.interval
        if not (math.isfinite(lo) and math.isfinite(hi)) or abs(hi - lo) < math.radians(0.05):
            return f"{deg(self.theta):.1f} deg"
        return (f"between {deg(lo):.1f} and {deg(hi):.1f} deg ({self.basis}; "
                f"{deg(self.theta):.1f} deg frictionless)")


def final_orientation(plan: PushPlan, part: Part, *, wiggle: bool = False) -> FinalOrientation:
    """The plan's final orientation with its rest interval (eq. 17, Fig. 11).

    With finger friction the part stops wherever friction can hold it, anywhere in the
    rest interval of :func:`~pushplan.mechanics.friction.friction_ambiguity` about ϑ_f;
    wiggling the fingers (``wiggle``) removes that (§II-C), so the interval closes to ϑ_f.
    The interval is in G; in the world it is shifted by the plan's θ_final − ϑ_f.
    """
    theta = plan.final_pose.theta
    if not math.isfinite(plan.theta_f):
        return FinalOrientation(math.nan, (math.nan, math.nan), "no plan")
    if plan.mu_contact <= 0 or wiggle:
        return FinalOrientation(theta, (theta, theta), "frictionless")
    from .mechanics.friction import friction_ambiguity

    pc = part.corner(plan.corner_index, finger_radius=plan.finger_radius)
    amb = friction_ambiguity(pc.corner, Tool(plan.finger_n, plan.finger_m), plan.mu_contact)
    shift = theta - plan.theta_f
    lo, hi = (float(amb.interval[0]) + shift, float(amb.interval[1]) + shift)
    return FinalOrientation(theta, (min(lo, theta), max(hi, theta)), "finger friction (eq. 17)")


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


def plan_to_json(plan: PushPlan) -> dict[str, Any]:
    """The plan in files' and the command line's units (mm, degrees) with the full plan.

    The top-level keys are those of ``pushplan plan --json``; ``plan`` holds
    :meth:`PushPlan.to_dict` (radians), from which :func:`pushplan.plan_io.load_plan` rebuilds it.
    """
    deg = math.degrees
    fp = plan.final_pose
    return {
        "status": plan.status.value,
        "part": plan.part_name,
        "corner_index": plan.corner_index,
        "alpha_deg": deg(plan.alpha),
        "gamma_deg": deg(plan.gamma),
        "push_direction_deg": deg(plan.psi),
        "tool_start_mm": list(plan.path_start),
        "tool_start_theta_deg": deg(plan.tool_start.theta),
        "tool_end_mm": list(plan.path_end),
        "finger_n_mm": list(plan.finger_n),
        "finger_m_mm": list(plan.finger_m),
        "finger_radius_mm": plan.finger_radius,
        "push_distance_mm": _finite(plan.push_distance),
        "final_pose": {"x_mm": fp.x, "y_mm": fp.y, "theta_deg": deg(fp.theta)},
        "theta_f_deg": deg(plan.theta_f),
        "target_deg": _finite(deg(plan.target)),
        "margin": _finite(plan.margin),
        "margin_theta_deg": _finite(deg(plan.margin_theta)),
        "scale": plan.scale,
        "tolerated_uncertainty": {"x_mm": plan.tolerated[0], "y_mm": plan.tolerated[1],
                                  "theta_deg": deg(plan.tolerated[2])},
        "guarantee": plan.guarantee.value,
        "guarantee_leaves_deg": [[deg(a), deg(b)] for a, b in plan.guarantee_leaves],
        "recommended_spread_mm": plan.recommended_spread,
        "mu_contact": plan.mu_contact,
        "warnings": list(plan.warnings),
        "capture": plan.capture,
        "tiers": {name: {"scale": sc,
                         "tolerated_uncertainty": {"x_mm": plan.uncertainty[0] * sc,
                                                   "y_mm": plan.uncertainty[1] * sc,
                                                   "theta_deg": deg(plan.uncertainty[2] * sc)}}
                  for name, sc in plan.tier_scales},
        "push_distance_bound_mm": _finite(plan.push_distance_bound),
        "push_distance_source": plan.push_distance_source,
        "pressure_models": list(plan.pressure_models),
        "verified": None if plan.verified is None else {
            "pushes": plan.verified.pushes, "succeeded": plan.verified.succeeded,
            "worst_error_deg": _finite(deg(plan.verified.worst_error)),
            "pressure_models": list(plan.verified.pressure_models),
            "tolerance_deg": deg(plan.verified.tolerance), "seed": plan.verified.seed,
            "settle_max_mm": _finite(plan.verified.settle_max),
            "wiggle": None if plan.verified.wiggle is None else {
                "amplitude_mm": plan.verified.wiggle[0],
                "frequency_hz": plan.verified.wiggle[1]}},
        "corners": [
            {"corner_index": r.corner_index, "alpha_deg": deg(r.alpha), "status": r.status,
             "scale": r.scale, "margin": _finite(r.margin), "gamma_deg": _finite(deg(r.gamma)),
             "theta_f_deg": _finite(deg(r.theta_f)), "push_direction_deg": _finite(deg(r.psi)),
             "guarantee": r.guarantee}
            for r in plan.ranking],
        "plan": plan.to_dict(),
        "schema_version": plan.schema_version,
    }
