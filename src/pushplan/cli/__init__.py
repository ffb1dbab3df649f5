"""The ``pushplan`` command: a thin layer over the library.

Each subcommand lives in its own module with ``register(subparsers)``; the library does the
work. Errors in the user's input print one line and exit with status 2.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from ..errors import PushplanError
from . import analyze, figures, plan, report, reproduce, simulate

__all__ = ["main"]

_MODULES = (analyze, reproduce, plan, simulate, figures, report)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit with status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="pushplan",
        description="Plan and check sensorless two-finger pushing operations "
                    "(Balorda & Bajd 1994). Files and options use millimetres and degrees.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for module in _MODULES:
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    # The command line uses no pydantic plugins; skipping their entry-point scan saves
    # start-up time (pydantic reads this when it is first imported, by the file loaders).
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2), already printed
        return int(exc.code or 0)
    try:
        status: int = args.func(args)
    except PushplanError as exc:
        sys.stderr.write(f"pushplan {args.command}: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("pushplan: interrupted\n")
        return 130
    except BrokenPipeError:
        return 0
    return status
