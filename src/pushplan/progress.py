"""A minimal progress bar for long work (simulations, Monte Carlo runs).

The bar goes to stderr, and only when stderr is a terminal (or when asked); in a pipe, in CI
or under ``--json`` nothing is printed.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterable, Iterator
from typing import TextIO, TypeVar

__all__ = ["progress", "progress_enabled"]

T = TypeVar("T")


def progress_enabled(stream: TextIO | None = None) -> bool:
    """Whether a progress bar should be shown: the stream (stderr) is a terminal."""
    s = stream if stream is not None else sys.stderr
    try:
        return bool(s.isatty())
    except (AttributeError, ValueError):
        return False


def progress(iterable: Iterable[T], total: int | None = None, enabled: bool | None = None, *,
             desc: str = "", stream: TextIO | None = None, width: int = 30) -> Iterator[T]:
    """Yield the items of ``iterable``, drawing a bar on ``stream`` (stderr) as they come.

    Parameters
    ----------
    iterable : iterable
    total : int, optional
        The number of items (taken from ``len(iterable)`` where it has one).
    enabled : bool, optional
        Draw the bar; None draws it only when the stream is a terminal.
    desc : str
        A short label before the bar.
    """
    out = stream if stream is not None else sys.stderr
    show = progress_enabled(out) if enabled is None else enabled
    if not show:
        yield from iterable
        return
    if total is None:
        try:
            total = len(iterable)  # type: ignore[arg-type]
        except TypeError:
            total = None
    start = time.monotonic()
    label = f"{desc} " if desc else ""

    def draw(done: int) -> None:
        el = time.monotonic() - start
        if total:
            frac = min(done / total, 1.0)
            bar = "#" * int(round(frac * width))
            out.write(f"\r{label}[{bar:<{width}}] {done}/{total} {el:5.1f}s")
        else:
            out.write(f"\r{label}{done} {el:5.1f}s")
        out.flush()

    done = 0
    draw(0)
    try:
        for item in iterable:
            yield item
            done += 1
            draw(done)
    finally:
        out.write("\n")
        out.flush()
