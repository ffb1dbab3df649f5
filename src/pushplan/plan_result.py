"""The plan as a result: a :class:`PushPlan`, its corners' ranking and its check.

:func:`pushplan.planning.plan_push` returns a :class:`PushPlan` (Balorda & Bajd 1994,
Figs. 1 and 4): its status, the ranking of every convex corner (:class:`CornerRank`, with
a :class:`CornerStatus`), and, once checked in the simulator, a :class:`Verification`.
:func:`final_orientation` gives the plan's final orientation with its rest interval
(eq. 17), and :func:`plan_to_json` the plan in the files' and the command line's units.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _display
from ._serialize import SCHEMA_VERSION, from_dict, to_dict
from .errors import InputError
from .geometry import FloatArray, Pose, check_finite, unit
from .mechanics.guarantee import Guarantee
from .part import Part
from .tool import Tool

__all__ = [
    "PlanStatus",
    "CornerStatus",
    "CaptureTier",
    "CornerRank",
    "Verification",
    "PushPlan",
    "FinalOrientation",
    "final_orientation",
    "plan_to_json",
]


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


class CaptureTier(enum.StrEnum):
    """What a plan rests on (``docs/planning.md``): :attr:`PushPlan.capture`."""

    #: Proven for every support pressure centred at the CoM and every start in the set.
    GUARANTEED = "guaranteed"
    #: In the capture set's simulated tier: captured under every model of the pressure
    #: family, not proven.
    SIMULATED = "simulated"
    #: Planned without capture sets: in eqs. 2–7's region, stage 3 not proven.
    ANALYTIC = "analytic"
    #: No tier holds the set (a ``no-plan``).
    NONE = "none"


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
        if type(self.status) is not CornerStatus:  # a plan has one ranking per corner
            object.__setattr__(self, "status", CornerStatus(self.status))
        if type(self.guarantee) is not Guarantee:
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
    capture : CaptureTier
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
    capture: CaptureTier = CaptureTier.ANALYTIC
    tier_scales: tuple[tuple[str, float], ...] = ()
    push_distance_bound: float = math.nan
    pressure_models: tuple[str, ...] = ()
    verified: Verification | None = None
    push_distance_source: str = "bound"
    schema_version: int = SCHEMA_VERSION

    def __post_init__(self) -> None:
        if type(self.capture) is not CaptureTier:  # the planner's tiers are plain strings
            object.__setattr__(self, "capture", CaptureTier(self.capture))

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
        "capture": plan.capture.value,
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
