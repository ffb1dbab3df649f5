"""The result table of a sweep: its Parquet columns, its rows and their files.

:data:`SWEEP_COLUMNS` names and types every column (docs/sweep.md says what each holds); a
row is a dict of them, made from a finished task's outcome (or from a part file that does
not load), keyed for a resumed run by its part, tool and options hashes and μ_c, and
written to and read from a Parquet file (:func:`write_rows`, :func:`read_rows`).
"""

from __future__ import annotations

import os
from typing import Any

from ..errors import InputError, MissingExtraError
from .catalogue import SWEEP_VERSION, SweepOptions, SweepTask
from .engine import TaskOutcome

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
    from ..output import write_with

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
