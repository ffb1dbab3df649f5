"""A progress bar for long work, drawn on a terminal only.

The bar goes to standard error, and only when standard error is a terminal: piped output,
``--json`` runs and tests see nothing. It redraws at most ten times a second.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Iterable, Iterator
from types import TracebackType
from typing import TextIO, TypeVar

__all__ = ["Progress", "progress", "progress_enabled"]

T = TypeVar("T")


def progress_enabled(stream: TextIO | None = None) -> bool:
    """Whether a progress bar should be shown: the stream (stderr) is a terminal."""
    s = stream if stream is not None else sys.stderr
    try:
        return bool(s.isatty())
    except (AttributeError, ValueError):
        return False


class Progress:
    """A context manager that draws ``label [#####     ]  42/100`` on stderr.

    Parameters
    ----------
    total : int
        The amount of work.
    label : str
        Text before the bar.
    enabled : bool, optional
        Draw the bar; default: when stderr is a terminal.
    stream : file, optional
        Where to draw (default ``sys.stderr``).

    Examples
    --------
    >>> with Progress(3, "work", enabled=False) as bar:
    ...     for _ in range(3):
    ...         bar.advance()
    >>> bar.done
    3
    """

    def __init__(self, total: int, label: str = "", *, enabled: bool | None = None,
                 stream: TextIO | None = None) -> None:
        self.total = max(int(total), 0)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        if enabled is None:
            enabled = progress_enabled(self.stream)
        self.enabled = enabled
        self.done = 0
        self._last = 0.0
        self._start = time.monotonic()

    def __enter__(self) -> Progress:
        self._draw(force=True)
        return self

    def advance(self, amount: int = 1) -> None:
        """Count ``amount`` more units of work as done."""
        self.done = min(self.done + amount, self.total) if self.total else self.done + amount
        self._draw()

    def _draw(self, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self._last < 0.1 and self.done < self.total:
            return
        self._last = now
        width = 30
        frac = self.done / self.total if self.total else 1.0
        fill = int(round(frac * width))
        elapsed = now - self._start
        self.stream.write(f"\r{self.label} [{'#' * fill}{' ' * (width - fill)}] "
                          f"{self.done}/{self.total}  {elapsed:5.1f} s")
        self.stream.flush()

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self.enabled:
            self._draw(force=True)
            self.stream.write("\n")
            self.stream.flush()


def progress(iterable: Iterable[T], total: int | None = None, enabled: bool | None = None, *,
             desc: str = "", stream: TextIO | None = None) -> Iterator[T]:
    """Yield the items of ``iterable`` while a :class:`Progress` bar counts them.

    ``total`` defaults to ``len(iterable)`` where it has one; ``enabled`` as in
    :class:`Progress`.
    """
    if total is None:
        try:
            total = len(iterable)  # type: ignore[arg-type]
        except TypeError:
            total = 0
    with Progress(total, desc, enabled=enabled, stream=stream) as bar:
        for item in iterable:
            yield item
            bar.advance()
