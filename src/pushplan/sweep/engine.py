"""The sweeps' engine: one function on many items, on the workers of a Dask cluster.

:func:`map_tasks` calls one function on many items, on the workers of a ``distributed``
cluster (a local cluster of processes or a real one), and returns one :class:`TaskOutcome`
per item in the items' order. An exception inside a task is data (the outcome's
``error``), never a crash of the sweep.
"""

from __future__ import annotations

import math
import os
import time
import traceback
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from ..errors import InputError, MissingExtraError
from ..progress import Progress, progress_enabled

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
