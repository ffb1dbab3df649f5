"""Shared pieces of the subcommands: parsing numbers, writing outputs, printing tables."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from .._serialize import _plain
from ..errors import InputError
from ..output import json_text, write_atomic

__all__ = ["parse_number", "parse_pair", "parse_numbers", "parse_count", "emit", "fmt",
           "add_output_options", "MAX_TRIALS", "MAX_SEED"]

#: The most Monte Carlo pushes one command runs (``--trials``, ``--mujoco-trials``, ...).
MAX_TRIALS = 1_000_000
#: The largest random seed the commands accept (``--seed``).
MAX_SEED = 2**32 - 1


def parse_number(option: str, text: str) -> float:
    """A finite number from an option's text, or :class:`InputError` naming the option."""
    try:
        x = float(text)
    except (TypeError, ValueError):
        raise InputError(option, text, "a number") from None
    if not math.isfinite(x):
        raise InputError(option, text, "a finite number")
    return x


def parse_count(option: str, text: str, low: int, high: int) -> int:
    """An integer from ``low`` to ``high`` from an option's text, or :class:`InputError`."""
    try:
        n = int(text)
    except (TypeError, ValueError):
        raise InputError(option, text, "an integer") from None
    if not low <= n <= high:
        raise InputError(option, text, f"an integer from {low} to {high}")
    return n


def parse_numbers(option: str, text: str, count: int, what: str) -> tuple[float, ...]:
    """``count`` comma-separated finite numbers, or :class:`InputError` naming the option."""
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) != count:
        raise InputError(option, text, f"{count} comma-separated numbers {what}")
    out = []
    for p in parts:
        try:
            x = float(p)
        except ValueError:
            raise InputError(option, text, f"{count} comma-separated numbers {what}") from None
        if not math.isfinite(x):
            raise InputError(option, text, f"{count} finite numbers {what}")
        out.append(x)
    return tuple(out)


def parse_pair(option: str, text: str) -> tuple[float, float]:
    """Two comma-separated finite numbers ``x,y``."""
    x, y = parse_numbers(option, text, 2, "x,y")
    return (x, y)


def add_output_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    p.add_argument("-o", "--output", metavar="FILE", help="write the output to FILE")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")


def emit(args: argparse.Namespace, data: dict[str, Any], table: str) -> None:
    """Print ``table`` (or ``data`` as JSON with ``--json``), or write it to ``--output``."""
    text = json_text(_plain(data)) if args.json else table
    if getattr(args, "output", None):
        write_atomic(args.output, text, force=args.force, field="--output")
    else:
        sys.stdout.write(text)


def fmt(x: float, digits: int = 3) -> str:
    """A number for a table; ``-`` for NaN."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.{digits}f}"
