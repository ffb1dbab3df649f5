"""Sweeps over a catalogue of parts on Dask: a local cluster of processes or a real one.

:func:`map_tasks` is the engine: it calls one function on many items, on the workers of a
``distributed`` cluster, and returns one :class:`TaskOutcome` per item in the items' order.
An exception inside a task is data (the outcome's ``error``), never a crash of the sweep.

:func:`run_sweep` is ``pushplan sweep`` (``docs/sweep.md``): one row per part × tool × μ_c
with the best corner, γ (eq. 16), ψ, the tolerated uncertainty scale of each tier
(eqs. 2-7, the guaranteed and the simulated capture sets of ``docs/capture.md``), the
Monte Carlo success rate and part entropy, the push distance and the time taken, stored
in a Parquet file that a later run resumes.

The sweep lives in one module per concept, all re-exported here:

- :mod:`.engine`: :func:`map_tasks` and its :class:`TaskOutcome`;
- :mod:`.catalogue`: the catalogue model, :func:`catalogue_files`, :class:`SweepOptions`,
  :class:`SweepTask`;
- :mod:`.row`: :func:`sweep_row`, the computation of one row;
- :mod:`.table`: :data:`SWEEP_COLUMNS`, the rows and their Parquet files
  (:func:`write_rows`, :func:`read_rows`);
- :mod:`.summary`: the HTML summary (:func:`summary_html`).

This module holds the sweep itself: :func:`plan_sweep` (the rows to compute) and
:func:`run_sweep`, which calls :func:`sweep_row` through this module (``pushplan.sweep``),
where it is looked up when the sweep starts.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import InputError
from .catalogue import DEFAULT_TIER_RESOLUTION as DEFAULT_TIER_RESOLUTION
from .catalogue import PART_SUFFIXES, SweepOptions, SweepTask, _load_tools, _sha256, catalogue_files
from .catalogue import SWEEP_VERSION as SWEEP_VERSION
from .catalogue import TIERS as TIERS
from .catalogue import json_bytes as json_bytes
from .engine import DEFAULT_CONNECT_TIMEOUT, TaskOutcome, map_tasks
from .row import sweep_row
from .summary import html_path, summary_html
from .table import SWEEP_COLUMNS, _base_row, _row_key, _task_row, read_rows, write_rows

__all__ = ["TaskOutcome", "map_tasks", "DEFAULT_CONNECT_TIMEOUT", "SweepOptions",
           "SweepTask", "SWEEP_COLUMNS", "PART_SUFFIXES", "catalogue_files", "sweep_row",
           "plan_sweep", "run_sweep", "SweepResult", "read_rows", "write_rows", "summary_html"]


def plan_sweep(catalogue: str | os.PathLike[str], tool_files: Iterable[str], *,
               mu_contact: Iterable[float] | None = None,
               options: SweepOptions | None = None,
               ) -> tuple[list[SweepTask | dict[str, Any]], list[tuple[str, str, float, str]]]:
    """The rows of a sweep, part × tool × μ_c in that order, and their keys.

    A part file that does not load becomes a row with its ``error`` (data, not a crash);
    every other entry is a :class:`SweepTask`. ``mu_contact`` None takes each tool file's
    μ_c, else 0.
    """
    from ..io import load_part_spec
    from ..mechanics.stage2 import check_friction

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
    from ..output import check_output_path

    start = time.perf_counter()
    items, keys = plan_sweep(catalogue, tool_files, mu_contact=mu_contact, options=options)
    out = Path(output)
    page = html_path(out) if html else None
    exists = out.exists()
    check_output_path(out, force=force or resume, field="output")
    if page is not None:
        check_output_path(page, force=force or resume, field="output")
    done, extra = _earlier_rows(out, keys) if resume and exists else ({}, [])
    rows, todo, reused = _known_rows(items, keys, done)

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
        from ..output import write_atomic

        write_atomic(page, summary_html(final), force=True, field="output")
    return SweepResult(final + extra, len(todo), reused,
                       sum(1 for r in final if r["error"] is not None), str(out), page,
                       time.perf_counter() - start)


_Key = tuple[str, str, float, str]


def _earlier_rows(output: Path, keys: list[_Key],
                  ) -> tuple[dict[_Key, dict[str, Any]], list[dict[str, Any]]]:
    """The rows of an earlier run's ``output`` (``resume``): by key, those this sweep asks
    for that have no error (reused), and the rows of keys it does not ask for (kept in the
    file)."""
    done: dict[_Key, dict[str, Any]] = {}
    extra: list[dict[str, Any]] = []
    wanted = set(keys)
    for row in read_rows(output):
        k = _row_key(row)
        if k in wanted and row["error"] is None:
            done[k] = row
        elif k not in wanted:
            extra.append(row)
    return done, extra


def _known_rows(items: list[SweepTask | dict[str, Any]], keys: list[_Key],
                done: dict[_Key, dict[str, Any]],
                ) -> tuple[list[dict[str, Any] | None], list[int], int]:
    """Each item's row before the computation: a reused row (with this run's file labels),
    the error row of a part file that does not load, or None for a task to compute; the
    indices of those tasks (``todo``) and how many rows were reused."""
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
    return rows, todo, reused
