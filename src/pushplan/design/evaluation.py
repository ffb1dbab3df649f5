"""The evaluation of a tool on a part: every corner's scale of the reference box in the
paper's region (eqs. 2–7, :func:`corner_scales`), the check of a corner's plan in the own
simulator (:func:`check_corners`), the tasks that run both (in this process or on Dask
workers) and a candidate tool's bounds and checked scales.

A corner's eqs. 2–7 scale bounds its checked one from above: a check can only move a part
to a worse corner (``docs/design.md``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

from ..errors import InputError
from ..geometry import Pose
from ..part import Part
from ..planning import PushPlan, plan_push
from ..tool import Tool
from .result import CornerScale, PartDesign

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
    the planner's family and the box's corners on the corner supports (with the disc
    ladder for a Fig. 11 may-fail plan); else the box's 8 corners under CHECK_MODELS), all
    pushes in one
    batch (:func:`pushplan.sim.verify.verify_plans`); None where the plan is not ``ok`` or
    fails."""
    from ..sim.pressure import PRESSURE_FAMILY
    from ..sim.verify import VERIFY_SAMPLES, verify_plans

    plans = [_operating_plan(part, tool, mu_contact, corner) for part, tool, corner in items]
    checked = verify_plans(plans, [it[0] for it in items], shorten=True,
                           pressure_models=PRESSURE_FAMILY if full else CHECK_MODELS,
                           samples=VERIFY_SAMPLES if full else 0, speed=REFERENCE_SPEED,
                           extremes=full)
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
            from ..progress import progress

            return [fn(it) for it in progress(items, len(items), self.progress, desc=label)]
        from ..errors import PushplanError
        from ..sweep import map_tasks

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


def _part_design(part: Part, corner: CornerScale | None, plan: PushPlan | None,
                 failed: Sequence[int]) -> PartDesign:
    if corner is None or plan is None:
        return PartDesign(part.name, -1, math.nan, 0.0, (0.0, 0.0, 0.0), math.nan, None,
                          tuple(failed))
    s = corner.scale
    return PartDesign(part.name, corner.corner_index, corner.gamma, s,
                      (REFERENCE_UNCERTAINTY[0] * s, REFERENCE_UNCERTAINTY[1] * s,
                       REFERENCE_UNCERTAINTY[2] * s), plan.push_distance, plan, tuple(failed))
