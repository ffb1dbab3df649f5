"""Sweeps over a catalogue of parts on Dask: a local cluster of processes or a real one.

:func:`map_tasks` is the engine: it calls one function on many items, on the workers of a
``distributed`` cluster, and returns one :class:`TaskOutcome` per item in the items' order.
An exception inside a task is data (the outcome's ``error``), never a crash of the sweep.

:func:`run_sweep` is ``pushplan sweep`` (``docs/sweep.md``): one row per part × tool × μ_c
with the best corner, γ (eq. 16), ψ, the tolerated uncertainty scale of each tier
(eqs. 2-7, the guaranteed and the simulated capture sets of ``docs/capture.md``), the
Monte Carlo success rate and part entropy, the push distance and the time taken, stored
in a Parquet file that a later run resumes.
"""

from __future__ import annotations

import math
import os
import time
import traceback
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from .errors import InputError, MissingExtraError
from .progress import Progress, progress_enabled

__all__ = ["TaskOutcome", "map_tasks", "DEFAULT_CONNECT_TIMEOUT", "SweepOptions",
           "SweepTask", "SWEEP_COLUMNS", "PART_SUFFIXES", "catalogue_files", "sweep_row",
           "plan_sweep", "run_sweep", "SweepResult", "read_rows", "write_rows", "summary_html"]

T = TypeVar("T")
R = TypeVar("R")

#: Seconds :func:`map_tasks` waits for a scheduler given by address before it gives up.
DEFAULT_CONNECT_TIMEOUT = 5.0


@dataclass(frozen=True)
class TaskOutcome(Generic[R]):
    """What one task gave: its value, or the error it raised, and the seconds it took.

    Attributes
    ----------
    value : object or None
        The function's return value; None when it raised.
    error : str or None
        ``"ExceptionType: message"`` when the function raised, else None.
    seconds : float
        Wall-clock seconds of the call on its worker.
    traceback : str or None
        The formatted traceback of the error, for a log.
    """

    value: R | None
    error: str | None
    seconds: float
    traceback: str | None = None

    @property
    def ok(self) -> bool:
        """Whether the task returned (rather than raised)."""
        return self.error is None


def _guarded(fn: Callable[[T], R], item: T) -> TaskOutcome[R]:
    """Call ``fn(item)`` and return its outcome; an exception becomes the outcome's error."""
    start = time.perf_counter()
    try:
        value = fn(item)
    except Exception as exc:  # noqa: BLE001 - the error is the task's result, as data
        text = str(exc).splitlines()[0] if str(exc) else ""
        return TaskOutcome(None, f"{type(exc).__name__}: {text}".rstrip(": ").rstrip(),
                           time.perf_counter() - start, traceback.format_exc())
    return TaskOutcome(value, None, time.perf_counter() - start)


def _distributed() -> Any:
    """The ``distributed`` package (imported on first use: start-up time), or an error
    naming the extra that installs it."""
    import importlib

    try:
        return importlib.import_module("distributed")
    except ImportError:
        raise MissingExtraError("sweep", "distributed") from None


def _connect(scheduler: str, timeout: float) -> Any:
    """A ``distributed.Client`` of the scheduler at ``scheduler``, or :class:`InputError`."""
    try:
        return _distributed().Client(scheduler, timeout=f"{timeout}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        reason = type(exc).__name__ if isinstance(exc, TimeoutError | OSError) else str(exc)
        raise InputError("scheduler", scheduler,
                         "the address of a running Dask scheduler, e.g. tcp://HOST:8786 "
                         f"(none answered within {timeout:g} s: {reason})") from None


def map_tasks(fn: Callable[[T], R], items: Iterable[T], *, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True, label: str = "tasks",
              timeout: float = DEFAULT_CONNECT_TIMEOUT,
              on_result: Callable[[int, TaskOutcome[R]], None] | None = None,
              ) -> list[TaskOutcome[R]]:
    """Call ``fn`` on every item on a Dask cluster; one outcome per item, in the items' order.

    Parameters
    ----------
    fn : callable
        A function of one item; it must be picklable (defined at a module's top level), and
        so must the items and its return values. It runs in the workers' processes.
    items : iterable
        The tasks' inputs.
    workers : int, optional
        The number of worker processes of the local cluster (one thread each); default: the
        machine's CPU count. ``0`` runs the tasks one after the other in this process,
        without Dask. Ignored when ``scheduler`` is given.
    scheduler : str, optional
        The address of a running ``distributed`` scheduler (``tcp://host:8786``): the tasks
        run on its workers. Default: a :class:`distributed.LocalCluster` of processes on the
        loopback address, started for this call and closed after it.
    progress : bool
        Draw a progress bar while the tasks finish (on a terminal only; see
        :mod:`pushplan.progress`).
    label : str
        The progress bar's label.
    timeout : float
        Seconds to wait for ``scheduler`` to answer.
    on_result : callable, optional
        Called as ``on_result(index, outcome)`` in this process as each task finishes (in
        the order they finish), e.g. to store results as they come.

    Returns
    -------
    list of TaskOutcome
        ``outcomes[i]`` is the outcome of ``items[i]``: its value, or the exception it raised
        as ``error`` text (the sweep goes on).

    Raises
    ------
    InputError
        ``workers`` is negative, or no scheduler answers at ``scheduler``.

    Examples
    --------
    >>> out = map_tasks(math.sqrt, [4.0, -1.0], workers=0, progress=False)
    >>> out[0].value, out[1].error
    (2.0, 'ValueError: math domain error')
    """
    todo = list(items)
    if workers is not None and (not isinstance(workers, int) or workers < 0):
        raise InputError("workers", workers, "a whole number of worker processes >= 0")
    if not math.isfinite(timeout) or timeout <= 0:
        raise InputError("timeout", timeout, "a positive number of seconds")
    results: list[TaskOutcome[R] | None] = [None] * len(todo)
    enabled = progress and progress_enabled()
    with Progress(len(todo), label, enabled=enabled) as bar:
        def store(i: int, outcome: TaskOutcome[R]) -> None:
            results[i] = outcome
            if on_result is not None:
                on_result(i, outcome)
            bar.advance()

        if scheduler is None and workers == 0:
            for i, item in enumerate(todo):
                store(i, _guarded(fn, item))
        elif todo:
            _run_dask(fn, todo, workers, scheduler, timeout, store)
    return [r for r in results if r is not None]


def _run_dask(fn: Callable[[T], R], todo: list[T], workers: int | None, scheduler: str | None,
              timeout: float, store: Callable[[int, TaskOutcome[R]], None]) -> None:
    """Submit every task to a cluster and ``store`` the outcomes as they finish."""
    import logging

    dist = _distributed()
    cluster = None
    client = None
    try:
        if scheduler is None:
            n = workers if workers is not None else (os.cpu_count() or 1)
            cluster = dist.LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                        host="127.0.0.1", dashboard_address="127.0.0.1:0",
                                        silence_logs=logging.ERROR)
            client = _connect(cluster.scheduler_address, timeout)
        else:
            client = _connect(scheduler, timeout)
            try:
                client.wait_for_workers(1, timeout=timeout)
            except TimeoutError:
                raise InputError("scheduler", scheduler, "a Dask scheduler with at least one "
                                 f"worker (none joined within {timeout:g} s)") from None
        futures = client.map(_guarded, [fn] * len(todo), todo, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for fut in dist.as_completed(futures, loop=client.loop):
            try:
                outcome: TaskOutcome[R] = fut.result()
            except Exception as exc:  # noqa: BLE001 - a lost worker: the task's error
                outcome = TaskOutcome(None, f"{type(exc).__name__}: {exc}", math.nan)
            store(index[fut.key], outcome)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


# --- the catalogue sweep (``pushplan sweep``) -------------------------------------------

#: Bumped whenever what a row holds changes: rows of another version are computed again.
SWEEP_VERSION = 1
#: The file formats a catalogue folder's parts may have (what :func:`pushplan.io.load_part_spec`
#: reads); other files in the folder are ignored.
PART_SUFFIXES = (".yaml", ".yml", ".json", ".dxf", ".svg", ".stl", ".obj", ".ply")
#: The tiers a sweep can compute, cheapest first.
TIERS = ("guaranteed", "simulated")
#: The default capture-set grid of each tier (mm, degrees): the simulated tier costs a push
#: per start and model, so its grid is coarser.
DEFAULT_TIER_RESOLUTION = {"guaranteed": (5.0, 5.0), "simulated": (10.0, 10.0)}

#: The Parquet columns, in order, with their Arrow type names (docs/sweep.md says what each
#: holds). A null is a value that was not computed (the tier was not asked for, no Monte
#: Carlo, or the row's ``error``); NaN is a computed value that is undefined.
SWEEP_COLUMNS: tuple[tuple[str, str], ...] = (
    ("part", "string"), ("tool", "string"), ("mu_contact", "float64"),
    ("corner_index", "int64"), ("gamma_deg", "float64"),
    ("scale_guaranteed", "float64"), ("scale_simulated", "float64"),
    ("success_rate", "float64"), ("entropy_bits", "float64"),
    ("push_distance_mm", "float64"), ("seconds", "float64"), ("error", "string"),
    ("psi_deg", "float64"), ("alpha_deg", "float64"), ("theta_f_deg", "float64"),
    ("status", "string"), ("scale_analytic", "float64"), ("capture", "string"),
    ("guarantee", "string"), ("tolerated_x_mm", "float64"), ("tolerated_y_mm", "float64"),
    ("tolerated_theta_deg", "float64"), ("push_distance_capture_mm", "float64"),
    ("push_distance_mc_mm", "float64"), ("push_distance_mc_travel_mm", "float64"),
    ("settled_rate", "float64"),
    ("recommended_spread_mm", "float64"), ("part_name", "string"), ("tool_name", "string"),
    ("uncertainty_x_mm", "float64"), ("uncertainty_y_mm", "float64"),
    ("uncertainty_theta_deg", "float64"), ("tier", "string"), ("trials", "int64"),
    ("part_sha256", "string"), ("tool_sha256", "string"), ("options_sha256", "string"),
)
_COLUMN_NAMES = tuple(name for name, _ in SWEEP_COLUMNS)


@dataclass(frozen=True)
class SweepOptions:
    """What every row of a sweep is computed with (files' units: mm and degrees).

    Attributes
    ----------
    uncertainty : (ε_x mm, ε_y mm, ε_θ deg)
        The pose uncertainty each part is planned for (at the nominal pose (0, 0, 0)).
    trials : int
        Monte Carlo pushes per row (0: none; ``success_rate`` is then null).
    seed : int
        The Monte Carlo's seed (the same draws for every row).
    pressure : str
        The Monte Carlo's support pressure (:func:`pushplan.sim.montecarlo.monte_carlo`).
    tier : {"guaranteed", "simulated"}
        The most expensive tier computed: ``guaranteed`` (eqs. 2-7 and the guaranteed
        capture set) or ``simulated`` (also the simulated capture set).
    resolution : (mm, deg)
        The guaranteed capture set's grid spacing.
    sim_resolution : (mm, deg)
        The simulated capture set's grid spacing (a push per start and model: coarser).
    """

    uncertainty: tuple[float, float, float] = (2.0, 2.0, 5.0)
    trials: int = 50
    seed: int = 0
    pressure: str = "random"
    tier: str = "guaranteed"
    resolution: tuple[float, float] = DEFAULT_TIER_RESOLUTION["guaranteed"]
    sim_resolution: tuple[float, float] = DEFAULT_TIER_RESOLUTION["simulated"]

    def __post_init__(self) -> None:
        if self.tier not in TIERS:
            raise InputError("tier", self.tier, " or ".join(TIERS))
        ex, ey, et = (float(v) for v in self.uncertainty)
        if not all(math.isfinite(v) and v >= 0 for v in (ex, ey, et)) or et >= 90:
            raise InputError("uncertainty", self.uncertainty,
                             "three half-widths >= 0 (mm, mm, degrees below 90)")
        for field in ("resolution", "sim_resolution"):
            dx, dth = (float(v) for v in getattr(self, field))
            if not (math.isfinite(dx) and math.isfinite(dth) and dx > 0 and dth > 0):
                raise InputError(field, getattr(self, field), "two grid spacings > 0 (mm,deg)")
            object.__setattr__(self, field, (dx, dth))
        if not isinstance(self.trials, int) or self.trials < 0:
            raise InputError("trials", self.trials, "a number of pushes >= 0")
        object.__setattr__(self, "uncertainty", (ex, ey, et))

    def digest(self) -> str:
        """A hash of the options and of the versions of what the rows depend on."""
        from ._version import __version__
        from .sim.capture import CAPTURE_VERSION

        doc = {"options": [list(self.uncertainty), self.trials, self.seed, self.pressure,
                           self.tier, list(self.resolution), list(self.sim_resolution)],
               "sweep": SWEEP_VERSION, "capture": CAPTURE_VERSION, "pushplan": __version__}
        return _sha256(json_bytes(doc))


def json_bytes(doc: Any) -> bytes:
    """``doc`` as canonical JSON bytes (sorted keys), for hashing."""
    import json

    return json.dumps(doc, sort_keys=True, separators=(",", ":")).encode()


def _sha256(data: bytes) -> str:
    import hashlib

    return hashlib.sha256(data).hexdigest()


@dataclass(frozen=True)
class SweepTask:
    """One row to compute: a part (with the corner its file names), a tool and μ_c."""

    part_label: str
    part: Any  # Part
    corner: int | None
    tool_label: str
    tool_name: str
    tool: Any  # Tool
    mu_contact: float
    options: SweepOptions
    keys: tuple[str, str, str]  # part, tool and options sha256

    @property
    def key(self) -> tuple[str, str, float, str]:
        """What identifies the row for a resumed run."""
        return (self.keys[0], self.keys[1], float(self.mu_contact), self.keys[2])


def catalogue_files(catalogue: str | os.PathLike[str]) -> list[str]:
    """The part files of a catalogue: a folder (its files of :data:`PART_SUFFIXES`, in
    sub-folders too, sorted), a list file (one path a line, relative to the list's folder;
    blank lines and ``#`` comments skipped) or one part file.

    Raises
    ------
    InputError
        The catalogue does not exist, holds no part file, or lists a missing file.
    """
    from pathlib import Path

    root = Path(catalogue)
    field = "CATALOGUE"
    if root.is_dir():
        files = sorted(str(p) for p in root.rglob("*")
                       if p.is_file() and p.suffix.lower() in PART_SUFFIXES
                       and not any(q.startswith(".") for q in p.relative_to(root).parts))
        if not files:
            raise InputError(field, str(root), "a folder with at least one part file ("
                             + ", ".join(PART_SUFFIXES) + ")")
        return files
    if not root.is_file():
        raise InputError(field, str(root), "a folder of part files or a list file of parts "
                         "(no such file or folder)")
    if root.suffix.lower() in PART_SUFFIXES:
        return [str(root)]
    try:
        text = root.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(field, str(root), f"a readable list file of parts ({exc})") from None
    files = []
    for number, line in enumerate(text.splitlines(), 1):
        entry = line.split("#", 1)[0].strip()
        if not entry:
            continue
        path = Path(entry) if Path(entry).is_absolute() else root.parent / entry
        if not path.is_file():
            raise InputError(f"{root}:{number}", entry, "the path of an existing part file")
        files.append(str(path))
    if not files:
        raise InputError(field, str(root), "a list file naming at least one part file")
    return files


def _deg(x: float) -> float:
    return math.degrees(x)


def _or_none(x: float) -> float | None:
    """None for NaN (not computed), else the float."""
    return None if x is None or (isinstance(x, float) and math.isnan(x)) else float(x)


def sweep_row(task: SweepTask) -> dict[str, Any]:
    """Compute one row of a sweep: plan the part with the tool and μ_c, measure each tier's
    tolerated uncertainty at the plan's corner and run the Monte Carlo.

    The plan is :func:`pushplan.planning.plan_push`'s at the nominal pose (0, 0, 0) with
    the options' uncertainty and ψ chosen by the planner (eqs. 2-7, eq. 16 for γ): the plan
    of ``pushplan plan --analytic --no-verify``. At its corner the guaranteed capture set
    (:func:`pushplan.mechanics.robust.guaranteed_capture`, proven for every support
    pressure) and, with ``tier="simulated"``, the simulated capture set
    (:func:`pushplan.sim.capture.capture_set` under the pressure family, cached on disk)
    give ``scale_guaranteed`` and ``scale_simulated``. The Monte Carlo
    (:func:`pushplan.sim.montecarlo.monte_carlo`, one process) pushes the plan from
    ``trials`` poses drawn in the uncertainty box: ``pushplan simulate --analytic
    --no-verify``.

    Returns
    -------
    dict
        The row's computed columns (mm, degrees); :data:`SWEEP_COLUMNS` names them.
    """
    from .planning import plan_push
    from .sim.capture import CaptureCache, capture_set
    from .sim.montecarlo import monte_carlo
    from .sim.plan_scene import scene_from_plan

    opt = task.options
    ex, ey, et = opt.uncertainty
    unc = (ex, ey, math.radians(et))
    part, tool, mu = task.part, task.tool, task.mu_contact
    plan = plan_push(part, tool, (0.0, 0.0, 0.0), unc, mu_contact=mu, corner=task.corner,
                     clearance=5.0)  # mm, as ``pushplan plan``
    fine = (opt.resolution[0], math.radians(opt.resolution[1]))
    coarse = (opt.sim_resolution[0], math.radians(opt.sim_resolution[1]))

    def guaranteed(k: int, window: tuple[float, float] | None) -> Any:
        # No pressure model: no simulation (the set's simulated tier is not used).
        return capture_set(part, tool, corner=k, mu_contact=mu, resolution=fine,
                           pressure_models=(), theta_window=window, workers=1,
                           progress=False)

    def simulated_set(k: int, window: tuple[float, float] | None) -> Any:
        # The options of ``pushplan plan --capture-sets``: the same cache entries.
        return CaptureCache().get(part, tool, corner=k, mu_contact=mu, resolution=coarse,
                                  clearance=5.0, theta_window=window, progress=False,
                                  workers=1)

    def tier_plan(provider: Callable[[int, tuple[float, float] | None], Any]) -> Any:
        return plan_push(part, tool, (0.0, 0.0, 0.0), unc, mu_contact=mu,
                         corner=plan.corner_index, capture=provider, clearance=5.0)

    scales = dict(tier_plan(guaranteed).tier_scales)
    simulated = opt.tier == "simulated"
    tiered = tier_plan(simulated_set) if simulated else None
    row: dict[str, Any] = {
        "corner_index": plan.corner_index, "gamma_deg": _deg(plan.gamma),
        "psi_deg": _deg(plan.psi), "alpha_deg": _deg(plan.alpha),
        "theta_f_deg": _deg(plan.theta_f), "status": plan.status.value,
        "scale_analytic": plan.scale, "guarantee": plan.guarantee.value,
        "scale_guaranteed": scales.get("guaranteed", 0.0),
        "scale_simulated": dict(tiered.tier_scales).get("simulated", 0.0)
        if tiered is not None else None,
        "push_distance_mm": _or_none(plan.push_distance),
        # The simulated capture set's settle distances (the guaranteed tier has none).
        "push_distance_capture_mm": _or_none(tiered.push_distance)
        if tiered is not None and tiered.capture in ("guaranteed", "simulated") else None,
        "recommended_spread_mm": plan.recommended_spread,
    }
    best = max(("analytic", plan.scale), ("guaranteed", row["scale_guaranteed"]),
               ("simulated", row["scale_simulated"] or 0.0), key=lambda t: t[1])
    row["capture"] = best[0] if best[1] >= 1.0 else "none"
    row["tolerated_x_mm"], row["tolerated_y_mm"] = ex * best[1], ey * best[1]
    row["tolerated_theta_deg"] = et * best[1]
    if opt.trials:
        # The travel of the capture sets' pushes caps the bound (huge for a no-plan).
        spread = math.dist(plan.finger_n, plan.finger_m)
        travel = min(plan.push_distance, 4.0 * (part.radius() + spread))
        row["push_distance_mc_travel_mm"] = travel
        mc = monte_carlo(scene_from_plan(plan, part, push_distance=travel, speed=10.0),
                         plan.uncertainty,
                         trials=opt.trials,
                         seed=opt.seed, pressure=opt.pressure, workers=1, progress=False)
        row.update(success_rate=mc.success_rate, entropy_bits=mc.entropy_bits,
                   settled_rate=mc.settled_rate,
                   push_distance_mc_mm=_or_none(mc.push_distance.max))
    return row


def _load_tools(tool_files: Iterable[str]) -> list[tuple[str, Any, str]]:
    """(label, ToolSpec, sha256 of the file) of each tool file; bad files raise."""
    from pathlib import Path

    from .io import load_tool

    out = []
    for f in tool_files:
        spec = load_tool(f)
        out.append((str(f), spec, _sha256(Path(f).read_bytes())))
    if not out:
        raise InputError("tool", [], "at least one tool file")
    return out


def plan_sweep(catalogue: str | os.PathLike[str], tool_files: Iterable[str], *,
               mu_contact: Iterable[float] | None = None,
               options: SweepOptions | None = None,
               ) -> tuple[list[SweepTask | dict[str, Any]], list[tuple[str, str, float, str]]]:
    """The rows of a sweep, part × tool × μ_c in that order, and their keys.

    A part file that does not load becomes a row with its ``error`` (data, not a crash);
    every other entry is a :class:`SweepTask`. ``mu_contact`` None takes each tool file's
    μ_c, else 0.
    """
    from pathlib import Path

    from .io import load_part_spec
    from .mechanics.stage2 import check_friction

    opt = options if options is not None else SweepOptions()
    files = catalogue_files(catalogue)
    tools = _load_tools(tool_files)
    mus = None if mu_contact is None else [check_friction("mu_contact", m)
                                           for m in mu_contact]
    if mus is not None and not mus:
        raise InputError("mu_contact", [], "at least one finger friction μ_c")
    odigest = opt.digest()
    items: list[SweepTask | dict[str, Any]] = []
    keys: list[tuple[str, str, float, str]] = []
    for f in files:
        psha = _sha256(Path(f).read_bytes())
        try:
            spec: Any = load_part_spec(f)
            failed = None
        except Exception as exc:  # noqa: BLE001 - a part that does not load is a row's error
            spec, failed = None, f"{type(exc).__name__}: {exc}"
        for label, tool, tsha in tools:
            for mu in (mus if mus is not None else [tool.mu_contact or 0.0]):
                keys.append((psha, tsha, float(mu), odigest))
                if spec is None:
                    items.append(_base_row(f, label, tool.name, "", mu, opt, keys[-1])
                                 | {"error": failed, "seconds": 0.0})
                    continue
                items.append(SweepTask(f, spec.part, spec.corner, label, tool.name, tool.tool,
                                       float(mu), opt, (psha, tsha, odigest)))
    return items, keys


def _base_row(part: str, tool: str, tool_name: str, part_name: str, mu: float,
              opt: SweepOptions, key: tuple[str, str, float, str]) -> dict[str, Any]:
    """A row with its identifying columns and every computed column null."""
    row: dict[str, Any] = dict.fromkeys(_COLUMN_NAMES)
    ex, ey, et = opt.uncertainty
    row.update(part=part, tool=tool, mu_contact=float(mu), part_name=part_name,
               tool_name=tool_name, uncertainty_x_mm=ex, uncertainty_y_mm=ey,
               uncertainty_theta_deg=et, tier=opt.tier, trials=opt.trials,
               part_sha256=key[0], tool_sha256=key[1], options_sha256=key[3])
    return row


def _task_row(task: SweepTask, outcome: TaskOutcome[dict[str, Any]]) -> dict[str, Any]:
    """The row of a finished task: its identifying columns, its values or its error."""
    row = _base_row(task.part_label, task.tool_label, task.tool_name, task.part.name,
                    task.mu_contact, task.options, task.key)
    if outcome.value is not None:
        row.update(outcome.value)
    row["error"] = outcome.error
    row["seconds"] = outcome.seconds
    return row


def _row_key(row: dict[str, Any]) -> tuple[str, str, float, str]:
    return (str(row["part_sha256"]), str(row["tool_sha256"]), float(row["mu_contact"]),
            str(row["options_sha256"]))


def _arrow() -> tuple[Any, Any]:
    import importlib

    try:
        return importlib.import_module("pyarrow"), importlib.import_module("pyarrow.parquet")
    except ImportError:
        raise MissingExtraError("sweep", "pyarrow") from None


def write_rows(rows: list[dict[str, Any]], path: str | os.PathLike[str], *,
               force: bool = False, field: str = "output") -> None:
    """Write sweep rows to a Parquet file (atomically; :data:`SWEEP_COLUMNS`' types)."""
    from .output import write_with

    pa, pq = _arrow()
    schema = pa.schema([(name, getattr(pa, kind)()) for name, kind in SWEEP_COLUMNS],
                       metadata={"pushplan.sweep_version": str(SWEEP_VERSION)})
    table = pa.Table.from_pylist([{k: r.get(k) for k in _COLUMN_NAMES} for r in rows],
                                 schema=schema)
    write_with(path, lambda tmp: pq.write_table(table, tmp), force=force, field=field)


def read_rows(path: str | os.PathLike[str], *, field: str = "output") -> list[dict[str, Any]]:
    """The rows of a sweep's Parquet file, or :class:`InputError` when it is not one."""
    pa, pq = _arrow()
    try:
        table = pq.read_table(path)
    except (OSError, pa.ArrowException) as exc:
        raise InputError(field, str(path), f"a Parquet file of pushplan sweep ({exc})") \
            from None
    missing = [c for c in _COLUMN_NAMES if c not in table.column_names]
    if missing:
        raise InputError(field, str(path), "a Parquet file of pushplan sweep (no column "
                         f"{missing[0]!r})")
    rows: list[dict[str, Any]] = table.select(list(_COLUMN_NAMES)).to_pylist()
    return rows


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did.

    Attributes
    ----------
    rows : list of dict
        Every row of the output file (the sweep's, then rows of an earlier run not asked
        for this time).
    computed : int
        Rows computed by this run (sent to the workers).
    reused : int
        Rows taken from the output file of an earlier run (``resume``).
    errors : int
        Rows of this sweep with an ``error``.
    output : str
    html : str or None
        The HTML summary's path.
    seconds : float
        The run's wall-clock time.
    """

    rows: list[dict[str, Any]]
    computed: int
    reused: int
    errors: int
    output: str
    html: str | None
    seconds: float


def html_path(output: str | os.PathLike[str]) -> str:
    """The HTML summary next to the Parquet file: the same name ending in ``.html``."""
    from pathlib import Path

    return str(Path(output).with_suffix(".html"))


def run_sweep(catalogue: str | os.PathLike[str], tool_files: Iterable[str],
              output: str | os.PathLike[str], *, mu_contact: Iterable[float] | None = None,
              options: SweepOptions | None = None, resume: bool = False,
              force: bool = False, workers: int | None = None, scheduler: str | None = None,
              timeout: float = DEFAULT_CONNECT_TIMEOUT, progress: bool = True,
              html: bool = True, save_every: float = 30.0) -> SweepResult:
    """Sweep a catalogue: one row per part × tool × μ_c, on Dask, into a Parquet file.

    Parameters
    ----------
    catalogue : path
        A folder of part files or a list file (:func:`catalogue_files`).
    tool_files : paths
        Tool files (YAML or JSON).
    output : path
        The Parquet file; the HTML summary goes next to it (:func:`html_path`).
    mu_contact : floats, optional
        The finger frictions μ_c; default each tool file's, else 0.
    options : SweepOptions, optional
    resume : bool
        Take the rows of an existing ``output`` whose part file content, tool file content,
        μ_c and options are the same (and that have no error) instead of computing them.
    force : bool
        Overwrite an existing ``output`` (without ``resume``: computing every row).
    workers, scheduler, timeout, progress : see :func:`map_tasks`.
    html : bool
        Write the HTML summary.
    save_every : float
        Seconds between saves of the rows done so far (an interrupted sweep resumes from
        the last save).

    Returns
    -------
    SweepResult
    """
    from pathlib import Path

    from .output import check_output_path

    start = time.perf_counter()
    items, keys = plan_sweep(catalogue, tool_files, mu_contact=mu_contact, options=options)
    out = Path(output)
    page = html_path(out) if html else None
    exists = out.exists()
    check_output_path(out, force=force or resume, field="output")
    if page is not None:
        check_output_path(page, force=force or resume, field="output")
    done: dict[tuple[str, str, float, str], dict[str, Any]] = {}
    extra: list[dict[str, Any]] = []
    if resume and exists:
        wanted = set(keys)
        for row in read_rows(out):
            k = _row_key(row)
            if k in wanted and row["error"] is None:
                done[k] = row
            elif k not in wanted:
                extra.append(row)
    rows: list[dict[str, Any] | None] = [None] * len(items)
    todo: list[int] = []
    reused = 0
    for i, (item, key) in enumerate(zip(items, keys, strict=True)):
        if key in done:
            assert isinstance(item, SweepTask)
            rows[i] = done[key] | {"part": item.part_label, "tool": item.tool_label}
            reused += 1
        elif isinstance(item, SweepTask):
            todo.append(i)
        else:
            rows[i] = item

    def save() -> None:
        write_rows([r for r in rows if r is not None] + extra, out, force=True)

    last = [time.monotonic()]

    def finished(j: int, outcome: TaskOutcome[dict[str, Any]]) -> None:
        task = items[todo[j]]
        assert isinstance(task, SweepTask)
        rows[todo[j]] = _task_row(task, outcome)
        if time.monotonic() - last[0] >= save_every:
            save()
            last[0] = time.monotonic()

    tasks = [t for t in (items[i] for i in todo) if isinstance(t, SweepTask)]
    try:
        map_tasks(sweep_row, tasks, workers=workers, scheduler=scheduler, progress=progress,
                  label="sweep", timeout=timeout, on_result=finished)
    except BaseException:
        if any(rows[i] is not None for i in todo):
            save()  # interrupted: keep what is done for --resume
        raise
    final = [r for r in rows if r is not None]
    write_rows(final + extra, out, force=True)
    if page is not None:
        from .output import write_atomic

        write_atomic(page, summary_html(final), force=True, field="output")
    return SweepResult(final + extra, len(todo), reused,
                       sum(1 for r in final if r["error"] is not None), str(out), page,
                       time.perf_counter() - start)


def _label(row: dict[str, Any]) -> str:
    return f"{row['tool_name'] or row['tool']}, μ_c = {row['mu_contact']:g}"


def _success_figure(rows: list[dict[str, Any]]) -> bytes:
    """The Monte Carlo success rate of every part, one marker per tool × μ_c."""
    from .plotting import figure_png, pyplot

    plt = pyplot()
    parts = list(dict.fromkeys(r["part_name"] or r["part"] for r in rows))
    fig, ax = plt.subplots(figsize=(7.5, 1.2 + 0.22 * len(parts)))
    for n, lab in enumerate(dict.fromkeys(_label(r) for r in rows)):
        pts = [(r["success_rate"], parts.index(r["part_name"] or r["part"])) for r in rows
               if _label(r) == lab and r["success_rate"] is not None]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "os^vDx"[n % 6], label=lab,
                    alpha=0.8, linestyle="none")
    ax.set_yticks(range(len(parts)), parts, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(-0.03, 1.03)
    ax.set_xlabel("Monte Carlo success rate")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    return figure_png(fig)


def _scale_figure(rows: list[dict[str, Any]]) -> bytes:
    """Each tier's tolerated uncertainty scale against the pushed corner's angle α."""
    from .plotting import figure_png, pyplot

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for tier, marker in (("analytic", "o"), ("guaranteed", "s"), ("simulated", "^")):
        pts = [(r["alpha_deg"], r[f"scale_{tier}"]) for r in rows
               if r["alpha_deg"] is not None and r[f"scale_{tier}"] is not None]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker, alpha=0.7,
                    label=f"{tier} ({len(pts)} rows)", linestyle="none")
    ax.axhline(1.0, color="k", linewidth=0.8, linestyle="--")
    ax.set_xlabel("corner angle α (deg)")
    ax.set_ylabel("tolerated uncertainty scale s")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return figure_png(fig)


def summary_html(rows: list[dict[str, Any]]) -> str:
    """One self-contained HTML page of a sweep: the two figures (PNG, base64) and a table."""
    import html as _html

    from .report import _CSS, _figure

    def cell(v: Any, digits: int = 3) -> str:
        if v is None:
            return "<td>–</td>"
        if isinstance(v, float):
            return f'<td class="num">{v:.{digits}g}</td>' if math.isfinite(v) else \
                '<td class="num">NaN</td>'
        return f"<td>{_html.escape(str(v))}</td>"

    cols = ("part_name", "tool_name", "mu_contact", "corner_index", "alpha_deg", "gamma_deg",
            "psi_deg", "scale_analytic", "scale_guaranteed", "scale_simulated",
            "success_rate", "entropy_bits", "push_distance_mm", "seconds", "error")
    good = [r for r in rows if r["error"] is None]
    errors = len(rows) - len(good)
    head = "".join(f"<th>{c}</th>" for c in cols)
    body = "".join("<tr>" + "".join(cell(r[c]) for c in cols) + "</tr>" for r in rows)
    figs = ""
    if good:
        success = [r for r in good if r["success_rate"] is not None]
        figs = ('<div class="grid">'
                + (_figure(_success_figure(success), "success rate per part",
                           "Monte Carlo success rate of each part (one marker per tool × "
                           "μ_c).") if success else "")
                + _figure(_scale_figure(good), "tolerated uncertainty against corner angle",
                          "Tolerated uncertainty scale s of each tier at the pushed corner "
                          "against its angle α (s >= 1: the uncertainty set fits).")
                + "</div>")
    ok = sum(1 for r in good if r["status"] == "ok")
    total = sum(r["seconds"] or 0.0 for r in rows)
    return ("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>pushplan sweep</title><style>{_CSS}</style></head><body>"
            "<h1>pushplan sweep</h1>"
            f'<p class="lead">{len(rows)} rows (part × tool × μ_c): {ok} planned ok, '
            f"{len(good) - ok} no-plan, {errors} with an error; {total:.1f} s of work.</p>"
            f"{figs}<h2>Rows</h2><div class=\"wide\"><table><tr>{head}</tr>{body}</table>"
            "</div><footer>docs/sweep.md explains every column.</footer></body></html>")
