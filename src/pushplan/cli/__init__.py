"""The ``pushplan`` command: a thin layer over the library.

Each subcommand lives in its own module with ``register(subparsers)``; the library does the
work. Errors in the user's input print one line and exit with status 2. Only the module of
the command given is imported and registered (the others' imports and argument set-up would
cost start-up time); without a known command, all are, for the full help.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import os
import re
import sys
from collections.abc import Sequence
from typing import Any

from ..errors import PushplanError

__all__ = ["main", "entry"]

#: Every subcommand and the module (in this package) that registers it, in help order.
COMMANDS = {
    "analyze": "analyze",
    "tool-rotation": "analyze",
    "reproduce": "reproduce",
    "capture": "capture",
    "plan": "plan",
    "simulate": "simulate",
    "validate": "simulate",
    "figures": "figures",
    "report": "report",
    "design": "design",
    "import": "cad_import",
    "explore": "explore",
    "sweep": "sweep",
}


class _Formatter(argparse.HelpFormatter):
    """argparse's help layout, with the terminal's width found without importing shutil
    (which argparse imports for it on every argument added: start-up time)."""

    def __init__(self, prog: str, indent_increment: int = 2, max_help_position: int = 24,
                 width: int | None = None) -> None:
        if width is None:
            try:
                width = int(os.environ.get("COLUMNS", "")) or os.get_terminal_size().columns
            except (ValueError, OSError):
                width = 80
            width -= 2
        super().__init__(prog, indent_increment, max_help_position, width)


#: argparse's message for an option whose value is missing, e.g. ``argument -o/--output:
#: expected one argument``; group 1 is the option's last (long) spelling.
_MISSING_VALUE = re.compile(r"^argument (?:\S+/)*(--?[\w-]+): expected one argument$")
#: A value that argparse takes for an option because it starts with '-': a negative number
#: or a comma list starting with one (``-3,3,10``, ``-.5``, ``-1e-9``).
_NEGATIVE = re.compile(r"^-\.?\d")


def equals_hint(message: str, argv: Sequence[str]) -> str:
    """argparse's ``message``, with a hint to write ``--option=VALUE`` when the option's
    missing value is in ``argv`` right after it but starts with '-' (``--uncertainty
    -3,3,10``: argparse reads ``-3,3,10`` as an option)."""
    match = _MISSING_VALUE.match(message)
    if match is None:
        return message
    spellings = message.split(":", 1)[0].removeprefix("argument ").split("/")
    for k, arg in enumerate(argv[:-1]):
        if arg in spellings and _NEGATIVE.match(argv[k + 1]):
            return f"{message}; write {match.group(1)}={argv[k + 1]} for a value that " \
                   "starts with '-'"
    return message


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit with status 2."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", _Formatter)
        super().__init__(*args, **kwargs)
        self._argv: list[str] = []

    def parse_known_args(self, args: Sequence[str] | None = None,  # type: ignore[override]
                         namespace: argparse.Namespace | None = None,
                         ) -> tuple[argparse.Namespace, list[str]]:
        # The words this parser reads (a subcommand's parser gets its own), for error().
        self._argv = list(sys.argv[1:] if args is None else args)
        return super().parse_known_args(args, namespace)

    def error(self, message: str) -> None:  # type: ignore[override]
        message = equals_hint(message, self._argv)
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The command line's parser; with a known ``command``, only that command's module."""
    parser = _Parser(
        prog="pushplan",
        description="Plan and check sensorless two-finger pushing operations "
                    "(Balorda & Bajd 1994). Files and options use millimetres and degrees.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    modules = [COMMANDS[command]] if command in COMMANDS else dict.fromkeys(COMMANDS.values())
    for name in modules:
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status."""
    # The command line uses no pydantic plugins; skipping their entry-point scan saves
    # start-up time (pydantic reads this when it is first imported, by the file loaders).
    os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(argv[0] if argv else None)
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


def entry() -> None:
    """The ``pushplan`` command (and ``python -m pushplan``): :func:`main`, then exit.

    The process ends right after, so every object is first moved to the collector's
    permanent generation (``gc.freeze``): the interpreter's last collection then need not
    walk them all, about 15 ms of a 0.2 s ``pushplan plan``. Files are closed and the
    standard streams flushed as usual.
    """
    # A short-lived process allocates mostly during its imports: collect the youngest
    # generation every 50,000 allocations rather than every 700 (about 6 ms of a plan).
    gc.set_threshold(50_000, 20, 100)
    status = main()
    gc.freeze()
    sys.exit(status)
