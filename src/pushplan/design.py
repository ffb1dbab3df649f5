"""The best finger placement for a family of parts (the open question of Balorda & Bajd 1994, §I).

"What is the optimal finger spread? What is the best finger position?" :func:`design_tool`
searches the two finger positions N, M in G for the tool that tolerates the most pose
uncertainty over every part of a family (``docs/design.md``).

**A part's scale.** For a tool and a part, :func:`pushplan.planning.plan_push` plans every
convex corner at its eq. (16) rotation γ in the paper's region (eqs. 2–7), for the part at
the reference pose (0, 0, 0) of its file's frame with the reference uncertainty
``REFERENCE_UNCERTAINTY`` (±1 mm, ±1 mm, ±1°), ψ free; a corner's scale is how many times
that box fits (``PushPlan.scale``, capped at ``SCALE_MAX``). The part's scale is that of its
best corner among those whose plan, at ``OPERATING_FRACTION`` of the tolerated box, **passes
a check in the own simulator** (:func:`pushplan.sim.verify.verify_plan`; in the search the
box's 8 corners under the supports ``CHECK_MODELS``, 24 pushes): eqs. 2–7 alone are not a
proof (``docs/planning.md``; Table I row 8's corner 4 fits 6.7 times with any tool and fails
a third of its pushes even at half of that). The designed tool's and the baseline's parts
are then checked as ``pushplan plan`` checks a plan (96 pushes, six supports). The scale
does not depend on the part's pose: the planner chooses ψ, the tool's lateral offset and
its start, and moving both fingers together changes no scale (translation in G; tested).

**The objective** is leximin: the worst part's scale first, then the next worst, and so on
(several tools often share the worst part's scale).

**The variables.** M = (x, y), N = (−x, −y) in G at γ = 0 on a 0.1 mm grid: the spread
|M − N| within ``spread`` and the heights |N_y| = |M_y| <= ``height``. The lateral offset
(N_x + M_x)/2 and the common height (N_y + M_y)/2 are zero: they change no scale.

**The optimiser** (deterministic, no random numbers): a grid of spreads every
``spread_step``, each at the heights −``height``, 0, +``height``, then a compass search in
(x, y) with steps 1, 0.5, 0.2 and 0.1 mm from the grid's best. Among any set of candidates
the best is found exactly by best-first search: a candidate's eqs. 2–7 scales bound its
checked ones from above (a check can only move a part to a worse corner), so candidates are
checked in the order of their bound until the best checked one is at least every other's
bound. The Pareto front is the best checked tool of each spread of the grid.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ._serialize import SCHEMA_VERSION
from .errors import InputError
from .geometry import Pose, check_finite, wrap_angle
from .mechanics.stage2 import check_friction
from .part import Part
from .planning import PushPlan, plan_push
from .tool import Tool

__all__ = [
    "REFERENCE_UNCERTAINTY",
    "REFERENCE_POSE",
    "OPERATING_FRACTION",
    "CHECK_MODELS",
    "REFINE_STEPS",
    "CornerScale",
    "PartDesign",
    "ToolScore",
    "ParetoPoint",
    "MujocoCheck",
    "DesignResult",
    "design_tool",
    "corner_scales",
    "score_tool",
    "tool_from_m",
    "check_corners",
    "spread_grid",
    "check_bounds",
    "check_mujoco",
]

#: The uncertainty box a scale counts: ±1 mm (x), ±1 mm (y), ±1° (θ about the file's origin).
REFERENCE_UNCERTAINTY = (1.0, 1.0, math.radians(1.0))
#: The part's nominal pose for the scales: its file's frame at the world's origin.
REFERENCE_POSE = Pose(0.0, 0.0, 0.0)
#: The start clearance of the design's plans (mm, as the command line's plans).
REFERENCE_CLEARANCE = 5.0
#: The tool speed of the design's checks in the simulator (mm/s, as the command line's).
REFERENCE_SPEED = 10.0
#: The checks (own simulator, MuJoCo) push at this fraction of a corner's tolerated
#: uncertainty: strictly inside the region (on its boundary the sense of rotation is
#: undefined).
OPERATING_FRACTION = 0.95
#: The supports of the check in the search (the box's 8 corners under each: 24 pushes).
CHECK_MODELS = ("uniform", "com", "rim")
#: The compass search's steps in x and y of M (mm); the spread changes by twice as much.
REFINE_STEPS = (1.0, 0.5, 0.2, 0.1)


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


# ------------------------------------------------------------------------------ the pieces

def tool_from_m(x: float, y: float, finger_radius: float = 0.0) -> Tool:
    """The design's tool: M = (x, y), N = (−x, −y) in G at γ = 0."""
    return Tool((0.0 - x, 0.0 - y), (x, y), 0.0, finger_radius)  # (0.0 - 0.0: no −0.0)


def corner_scales(part: Part, tool: Tool, mu_contact: float = 0.0) -> tuple[CornerScale, ...]:
    """Every corner's scale of the reference box in eqs. 2–7, best first (one plan_push).

    A part of which no corner can be held (every corner fails stage 3) has none.
    """
    try:
        plan = plan_push(part, tool, REFERENCE_POSE, REFERENCE_UNCERTAINTY,
                         mu_contact=mu_contact, clearance=REFERENCE_CLEARANCE)
    except InputError as exc:
        if exc.field in ("part", "finger_radius"):
            return ()
        raise
    return tuple(CornerScale(r.corner_index, r.scale, r.gamma) for r in plan.ranking)


def _best(scales: Sequence[CornerScale], failed: Sequence[int]) -> CornerScale | None:
    """The best corner not known to fail (None when none is left with a scale > 0)."""
    for c in scales:
        if c.corner_index not in failed and c.scale > 0:
            return c
    return None


def _operating_plan(part: Part, tool: Tool, mu: float, corner: CornerScale) -> PushPlan:
    """The corner's plan at OPERATING_FRACTION of its tolerated box."""
    k = OPERATING_FRACTION * corner.scale
    unc = (REFERENCE_UNCERTAINTY[0] * k, REFERENCE_UNCERTAINTY[1] * k,
           REFERENCE_UNCERTAINTY[2] * k)
    return plan_push(part, tool, REFERENCE_POSE, unc, mu_contact=mu,
                     corner=corner.corner_index, clearance=REFERENCE_CLEARANCE)


def check_corners(items: Sequence[tuple[Part, Tool, CornerScale]], *, mu_contact: float = 0.0,
                  full: bool = False) -> list[PushPlan | None]:
    """Each corner's plan at OPERATING_FRACTION of its tolerated box, checked in the own
    simulator (``full``: as ``pushplan plan`` checks, 96 pushes under the six supports of
    the planner's family; else the box's 8 corners under CHECK_MODELS), all pushes in one
    batch (:func:`pushplan.sim.verify.verify_plans`); None where the plan is not ``ok`` or
    fails."""
    from .sim.pressure import PRESSURE_FAMILY
    from .sim.verify import VERIFY_SAMPLES, verify_plans

    plans = [_operating_plan(part, tool, mu_contact, corner) for part, tool, corner in items]
    checked = verify_plans(plans, [it[0] for it in items], shorten=True,
                           pressure_models=PRESSURE_FAMILY if full else CHECK_MODELS,
                           samples=VERIFY_SAMPLES if full else 0, speed=REFERENCE_SPEED)
    return [c if p.ok and c.ok else None for p, c in zip(plans, checked, strict=True)]


def _check_task(item: tuple[list[tuple[Part, Tool, CornerScale]], float, bool],
                ) -> list[PushPlan | None]:
    batch, mu, full = item
    return check_corners(batch, mu_contact=mu, full=full)


def _scale_task(item: tuple[Part, Tool, float]) -> tuple[CornerScale, ...]:
    return corner_scales(item[0], item[1], item[2])


class _Engine:
    """Runs tasks in this process (workers 1) or through :func:`pushplan.sweep.map_tasks`."""

    def __init__(self, workers: int, scheduler: str | None, progress: bool | None) -> None:
        self.workers = workers
        self.scheduler = scheduler
        self.progress = progress

    def map(self, fn: Callable[[Any], Any], items: Sequence[Any], label: str) -> list[Any]:
        if not items:
            return []
        if self.workers == 1 and self.scheduler is None:
            from .progress import progress

            return [fn(it) for it in progress(items, len(items), self.progress, desc=label)]
        from .errors import PushplanError
        from .sweep import map_tasks

        outs = map_tasks(fn, items, workers=self.workers, scheduler=self.scheduler,
                         progress=self.progress is not False, label=label)
        bad = next((o for o in outs if not o.ok), None)
        if bad is not None:
            raise PushplanError(f"a design task failed on a worker: {bad.error}")
        return [o.value for o in outs]

    def check(self, items: Sequence[tuple[Part, Tool, CornerScale]], mu: float,
              full: bool) -> list[PushPlan | None]:
        """:func:`check_corners` in one batch per worker."""
        if not items:
            return []
        n = 1 if self.workers == 1 and self.scheduler is None else self.workers
        out = self.map(_check_task, [(c, mu, full) for c in _chunks(items, n)], "checks")
        return [p for chunk in out for p in chunk]


def _chunks(items: Sequence[Any], n: int) -> list[list[Any]]:
    """``items`` in at most ``n`` contiguous chunks of nearly equal size."""
    n = max(1, min(n, len(items)))
    k, extra = divmod(len(items), n)
    out, at = [], 0
    for i in range(n):
        size = k + (1 if i < extra else 0)
        out.append(list(items[at:at + size]))
        at += size
    return out


class _Candidate:
    """A tool under consideration: its eqs. 2–7 scales per part, the corners that failed
    the check and the plans that passed it."""

    __slots__ = ("q", "tool", "scales", "failed", "passed")

    def __init__(self, q: tuple[float, float], tool: Tool,
                 scales: Sequence[Sequence[CornerScale]]) -> None:
        self.q = q
        self.tool = tool
        self.scales = [tuple(s) for s in scales]
        self.failed: list[list[int]] = [[] for _ in scales]
        self.passed: list[tuple[CornerScale, PushPlan] | None] = [None] * len(scales)

    def pending(self) -> list[tuple[int, CornerScale]]:
        """The parts whose best corner left is not checked yet, with that corner."""
        out = []
        for i, sc in enumerate(self.scales):
            if self.passed[i] is None:
                c = _best(sc, self.failed[i])
                if c is not None:
                    out.append((i, c))
        return out

    @property
    def exact(self) -> bool:
        return not self.pending()

    def bound(self) -> list[float]:
        """Per part: the checked scale, or the bound (the best corner not known to fail)."""
        out = []
        for i, sc in enumerate(self.scales):
            got = self.passed[i]
            c = got[0] if got is not None else _best(sc, self.failed[i])
            out.append(c.scale if c is not None else 0.0)
        return out

    def key(self) -> tuple[float, ...]:
        return _key(self.bound())


def _key(values: Sequence[float]) -> tuple[float, ...]:
    """The leximin key: the scales in ascending order (rounded against float noise)."""
    return tuple(sorted(round(v, 9) for v in values))


class _Search:
    """The candidates, their evaluations and checks (stored: nothing is done twice)."""

    def __init__(self, parts: Sequence[Part], mu: float, radius: float, eng: _Engine) -> None:
        self.parts = list(parts)
        self.mu = mu
        self.radius = radius
        self.eng = eng
        self.cands: dict[tuple[float, float], _Candidate] = {}
        self.checks = 0

    def evaluate(self, points: Sequence[tuple[float, float]], label: str) -> None:
        new = [q for q in dict.fromkeys(points) if q not in self.cands]
        tools = {q: tool_from_m(q[0], q[1], self.radius) for q in new}
        items = [(p, tools[q], self.mu) for q in new for p in self.parts]
        out = self.eng.map(_scale_task, items, label)
        n = len(self.parts)
        for k, q in enumerate(new):
            self.cands[q] = _Candidate(q, tools[q], out[k * n:(k + 1) * n])

    def resolve(self, cands: Sequence[_Candidate], *, full: bool = False) -> None:
        """Check each part's best corner left until one passes (or none is left), for
        every candidate of ``cands``, all pending checks in one batch per round."""
        while True:
            todo = [(cand, i, c) for cand in cands for i, c in cand.pending()]
            if not todo:
                return
            plans = self.eng.check([(self.parts[i], cand.tool, c) for cand, i, c in todo],
                                   self.mu, full)
            self.checks += len(todo)
            for (cand, i, c), plan in zip(todo, plans, strict=True):
                if plan is None:
                    cand.failed[i].append(c.corner_index)
                else:
                    cand.passed[i] = (c, plan)

    def best_of(self, groups: Sequence[Sequence[tuple[float, float]]]) -> list[_Candidate]:
        """The best checked candidate of each group of points (evaluated), by best-first
        search on the bounds; of equal keys the first in its group. Every round checks, in
        one batch, each group's candidates whose bound beats the group's best checked one."""
        pools = [[self.cands[q] for q in dict.fromkeys(g)] for g in groups]
        while True:
            todo: list[_Candidate] = []
            for pool in pools:
                done = [c.key() for c in pool if c.exact]
                floor = max(done) if done else None
                todo += [c for c in pool if not c.exact and (floor is None or c.key() > floor)]
            if not todo:
                return [max((c for c in pool if c.exact), key=lambda c: c.key())
                        for pool in pools]
            self.resolve(todo)

    def score(self, cand: _Candidate) -> ToolScore:
        parts = []
        for i, p in enumerate(self.parts):
            got = cand.passed[i]
            parts.append(_part_design(p, got[0] if got else None, got[1] if got else None,
                                      cand.failed[i]))
        return ToolScore(cand.tool, tuple(parts))


def _part_design(part: Part, corner: CornerScale | None, plan: PushPlan | None,
                 failed: Sequence[int]) -> PartDesign:
    if corner is None or plan is None:
        return PartDesign(part.name, -1, math.nan, 0.0, (0.0, 0.0, 0.0), math.nan, None,
                          tuple(failed))
    s = corner.scale
    return PartDesign(part.name, corner.corner_index, corner.gamma, s,
                      (REFERENCE_UNCERTAINTY[0] * s, REFERENCE_UNCERTAINTY[1] * s,
                       REFERENCE_UNCERTAINTY[2] * s), plan.push_distance, plan, tuple(failed))


def score_tool(parts: Sequence[Part], tool: Tool, *, mu_contact: float = 0.0,
               full: bool = True, workers: int = 1, scheduler: str | None = None,
               progress: bool | None = None) -> ToolScore:
    """Each part's best corner whose plan passes the check (``full``: the planner's)."""
    mu = check_friction("mu_contact", mu_contact)
    search = _Search(parts, mu, tool.finger_radius, _Engine(workers, scheduler, progress))
    return _full_score(search, tool, full)


def _full_score(search: _Search, tool: Tool, full: bool) -> ToolScore:
    scales = search.eng.map(_scale_task, [(p, tool, search.mu) for p in search.parts],
                            "scales")
    cand = _Candidate((math.nan, math.nan), tool, scales)
    search.resolve([cand], full=full)
    return search.score(cand)


# ------------------------------------------------------------------------------ the search

def check_bounds(spread: tuple[float, float], height: float, finger_radius: float,
                 step: float) -> tuple[float, float, float, float, float]:
    """The search's bounds checked: (spread MIN, MAX, height, finger radius, grid step), or
    :class:`InputError` naming the parameter (``spread``, ``height``, ``finger_radius``,
    ``spread_step``)."""
    try:
        lo, hi = spread
    except (TypeError, ValueError):
        raise InputError("spread", spread, "two numbers MIN,MAX (mm)") from None
    lo = check_finite("spread", lo)
    hi = check_finite("spread", hi)
    if not 0 < lo <= hi:
        raise InputError("spread", f"{lo:g},{hi:g}", "0 < MIN <= MAX (mm)")
    h = check_finite("height", height)
    if h < 0:
        raise InputError("height", height, "a height bound >= 0 (mm)")
    r = check_finite("finger_radius", finger_radius)
    if r < 0:
        raise InputError("finger_radius", finger_radius, "a radius >= 0 (mm)")
    if 2 * r > lo:
        raise InputError("finger_radius", finger_radius,
                         f"a radius of at most half the smallest spread ({lo / 2:g} mm)")
    st = check_finite("spread_step", step)
    if st <= 0:
        raise InputError("spread_step", step, "a grid step > 0 (mm)")
    return lo, hi, h, r, st


def spread_grid(spread: tuple[float, float], height: float, step: float,
                ) -> list[list[tuple[float, float]]]:
    """The grid's candidates M = (x, y), one row per spread (every ``step`` from the lower
    bound), at the heights −``height``, 0, +``height`` (x rounded to 0.1 mm)."""
    lo, hi = spread
    rows = []
    for s in np.arange(lo, hi + 1e-9, step):
        row = []
        for y in sorted({-height, 0.0, height}):
            if s / 2 > abs(y):
                q = (round(math.sqrt((s / 2) ** 2 - y * y), 1), round(y, 1))
                if lo - 1e-9 <= 2 * math.hypot(*q) <= hi + 1e-9 and q not in row:
                    row.append(q)
        if row:
            rows.append(row)
    return rows


def design_tool(parts: Sequence[Part], *, spread: tuple[float, float] = (30.0, 120.0),
                height: float = 10.0, finger_radius: float = 0.0, mu_contact: float = 0.0,
                spread_step: float = 5.0, baseline: Tool | None = None, workers: int = 1,
                scheduler: str | None = None, progress: bool | None = None,
                refine_steps: Sequence[float] = REFINE_STEPS) -> DesignResult:
    """The tool whose worst part tolerates the most uncertainty (``docs/design.md``).

    Parameters
    ----------
    parts : sequence of Part
        The family (lengths in mm, as the tool).
    spread : (float, float)
        Bounds of the finger distance |M − N| (mm).
    height : float
        Bound of |N_y| = |M_y| (mm): M = (x, y), N = (−x, −y).
    finger_radius : float
    mu_contact : float
        Finger friction μ_c to plan with (the region only grows with it).
    spread_step : float
        The grid step of the spreads (mm; the Pareto front's resolution).
    baseline : Tool, optional
        Scored the same way, for comparison.
    workers, scheduler
        1 and None: everything in this process; else the tasks go through
        :func:`pushplan.sweep.map_tasks` (``workers`` local processes, or the cluster
        at ``scheduler``).
    progress : bool, optional
        Progress bars (None: on a terminal only).
    refine_steps : sequence of float
        The compass search's steps (mm, multiples of 0.1; empty: the grid's best).

    Returns
    -------
    DesignResult
    """
    lo, hi, hmax, r, step = check_bounds(spread, height, finger_radius, spread_step)
    mu = check_friction("mu_contact", mu_contact)
    if not parts:
        raise InputError("parts", "none", "at least one part")
    if not (isinstance(workers, int) and workers >= 1):
        raise InputError("workers", workers, "a whole number of workers >= 1")
    search = _Search(parts, mu, r, _Engine(workers, scheduler, progress))

    def feasible(q: tuple[float, float]) -> bool:
        return q[0] > 0 and abs(q[1]) <= hmax + 1e-9 and \
            lo - 1e-9 <= 2 * math.hypot(*q) <= hi + 1e-9

    grid = spread_grid((lo, hi), hmax, step)
    search.evaluate([q for row in grid for q in row], "grid")
    front_c = search.best_of(grid)
    best = search.best_of([[c.q for c in front_c]])[0]
    for d in refine_steps:
        for _ in range(200):
            nb = [(round(best.q[0] + dx, 1), round(best.q[1] + dy, 1))
                  for dx, dy in ((d, 0.0), (-d, 0.0), (0.0, d), (0.0, -d))]
            nb = [q for q in nb if feasible(q)]
            search.evaluate(nb, f"refine {d:g} mm")
            top = search.best_of([[best.q, *nb]])[0]
            if top is best:
                break
            best = top
    front: list[ParetoPoint] = []
    reach = -math.inf
    for c in front_c:
        v = c.bound()
        w = min(v)
        front.append(ParetoPoint(2 * math.hypot(*c.q), c.q[1], w,
                                 parts[int(np.argmin(v))].name, w > 0 and w > reach + 1e-9))
        reach = max(reach, w)
    searched = search.checks
    score = _full_score(search, best.tool, True)
    base = _full_score(search, baseline, True) if baseline is not None else None
    return DesignResult(tool=best.tool, score=score, search_scale=min(best.bound()),
                        pareto=tuple(front), baseline=base, spread_bounds=(lo, hi),
                        height_bound=hmax, mu_contact=mu,
                        evaluations=len(search.cands) * len(parts), checks=searched,
                        final_checks=search.checks - searched)


# ------------------------------------------------------------------------------ MuJoCo

def check_mujoco(score: ToolScore, parts: Sequence[Part], *,
                 tolerance: float = math.radians(0.5), speed: float = 100.0,
                 workers: int | None = None, progress: bool | None = None,
                 ) -> tuple[MujocoCheck, ...]:
    """Each part's checked plan pushed in MuJoCo from the 8 corners of its uncertainty box
    (OPERATING_FRACTION of the tolerated one), the plan's push distance, ``speed`` mm/s.

    A push is captured when the planned corner ends between the fingers
    (:func:`pushplan.sim.mujoco.run_pushes`' success) and the part has settled; the worst
    error is the largest |ϑ_end − ϑ_planned| of the captured pushes (inf when one was not).
    """
    from .sim.mujoco import MujocoSettings, run_pushes
    from .sim.plan_scene import scene_from_plan
    from .sim.verify import verification_poses

    by_name = {p.name: p for p in parts}
    scenes = []
    owners = []
    for pd in score.parts:
        if pd.plan is None:
            continue
        part = by_name[pd.part]
        pc = part.corner(pd.plan.corner_index, pd.plan.finger_radius)
        base = replace(scene_from_plan(pd.plan, part, speed=speed), corner_index=pc.index)
        for q in verification_poses(pd.plan, 0):
            scenes.append(replace(base, part_pose=Pose(float(q[0]), float(q[1]),
                                                       float(q[2]))))
            owners.append(pd)
    outs = run_pushes(scenes, MujocoSettings(), workers=workers, progress=progress)
    result = []
    for pd in score.parts:
        mine = [(o, q) for o, q in zip(outs, owners, strict=True) if q is pd]
        captured = 0
        worst = 0.0
        for o, q in mine:
            assert q.plan is not None
            ok = o.success and math.isfinite(o.settle_distance)
            err = abs(float(wrap_angle(o.final_pose.theta - q.plan.final_pose.theta)))
            if ok:
                captured += 1
                worst = max(worst, err)
            else:
                worst = math.inf
        result.append(MujocoCheck(pd.part, len(mine), captured,
                                  worst if mine else math.inf, tolerance))
    return tuple(result)

