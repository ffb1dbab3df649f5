"""What a tool design finds: each part's best checked corner with a tool, the tool's score
over the family, the Pareto front of spreads, the MuJoCo checks and the design's result
(frozen dataclasses; :class:`DesignResult` carries the ``schema_version``).
"""

from __future__ import annotations

from dataclasses import dataclass

from .._serialize import SCHEMA_VERSION
from ..planning import PushPlan
from ..tool import Tool


@dataclass(frozen=True)
class CornerScale:
    """One corner of one part for one tool, in eqs. 2–7 (from the planner's ranking).

    Attributes
    ----------
    corner_index : int
    scale : float
        How many times the reference box fits (0: none).
    gamma : float
        Its eq. (16) rotation (radians; NaN when not pushable).
    """

    corner_index: int
    scale: float
    gamma: float


@dataclass(frozen=True)
class PartDesign:
    """A part's line in a design: its best checked corner with the tool.

    Attributes
    ----------
    part : str
    corner_index : int
        -1 when no corner passes.
    gamma : float
    scale : float
        The reference box's scale that the corner tolerates (eqs. 2–7).
    tolerated : (float, float, float)
        scale × REFERENCE_UNCERTAINTY.
    push_distance : float
        The push distance of the checked plan at OPERATING_FRACTION of ``tolerated``
        (the checked pushes' settle distance with margins, at most the bound).
    plan : PushPlan or None
        That plan (verified).
    failed_corners : tuple of int
        Better corners (in eqs. 2–7) whose plan failed the check.
    """

    part: str
    corner_index: int
    gamma: float
    scale: float
    tolerated: tuple[float, float, float]
    push_distance: float
    plan: PushPlan | None
    failed_corners: tuple[int, ...] = ()


@dataclass(frozen=True)
class ToolScore:
    """A tool checked on every part: per part its best passing corner."""

    tool: Tool
    parts: tuple[PartDesign, ...]

    @property
    def worst_scale(self) -> float:
        return min((p.scale for p in self.parts), default=0.0)

    @property
    def worst_part(self) -> str:
        return min(self.parts, key=lambda p: p.scale).part if self.parts else ""


@dataclass(frozen=True)
class ParetoPoint:
    """The best tool of one spread of the grid.

    Attributes
    ----------
    spread : float
        |M − N| (mm).
    height : float
        M_y = −N_y of the best tool of that spread.
    worst_scale : float
        Its worst part's scale (eqs. 2–7, known failing corners left out).
    worst_part : str
    optimal : bool
        The scale is > 0 and no narrower spread of the grid reaches it (the Pareto front
        proper: a narrower tool needs less room beside the part).
    """

    spread: float
    height: float
    worst_scale: float
    worst_part: str
    optimal: bool


@dataclass(frozen=True)
class MujocoCheck:
    """A part's plan pushed in MuJoCo from the corners of its uncertainty box."""

    part: str
    pushes: int
    captured: int
    worst_error: float
    tolerance: float

    @property
    def passed(self) -> bool:
        return self.captured == self.pushes and self.worst_error <= self.tolerance


@dataclass(frozen=True)
class DesignResult:
    """What :func:`design_tool` found.

    Attributes
    ----------
    tool : Tool
        The best tool (γ = 0).
    score : ToolScore
        Its parts, checked.
    pareto : tuple of ParetoPoint
    baseline : ToolScore or None
    spread_bounds : (float, float)
    height_bound : float
    mu_contact : float
    search_scale : float
        The designed tool's worst scale under the search's check (CHECK_MODELS); ``score``
        holds the planner's full check.
    evaluations : int
        Candidate tools × parts evaluated in eqs. 2–7 (one plan_push each).
    checks : int
        Plans checked in the own simulator by the search (24 pushes each).
    final_checks : int
        Plans checked in full (96 pushes) for the designed tool and the baseline.
    """

    tool: Tool
    score: ToolScore
    search_scale: float
    pareto: tuple[ParetoPoint, ...]
    baseline: ToolScore | None
    spread_bounds: tuple[float, float]
    height_bound: float
    mu_contact: float
    evaluations: int
    checks: int
    final_checks: int
    schema_version: int = SCHEMA_VERSION

    @property
    def worst_scale(self) -> float:
        return self.score.worst_scale
