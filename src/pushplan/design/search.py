"""The search for the best tool: leximin over the family's scales, by best-first search.

The grid of spreads (:func:`pushplan.design.space.spread_grid`) is evaluated in eqs. 2–7,
the best checked candidate of each spread found exactly by best-first search on the
bounds (the Pareto front), then a compass search with the steps ``REFINE_STEPS`` refines
the grid's best (:func:`design_tool`); :func:`score_tool` scores one tool the same way.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..errors import InputError
from ..mechanics.stage2 import check_friction
from ..part import Part
from ..tool import Tool
from .evaluation import _Candidate, _Engine, _part_design, _scale_task
from .result import DesignResult, ParetoPoint, ToolScore
from .space import REFINE_STEPS, check_bounds, spread_grid, tool_from_m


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
