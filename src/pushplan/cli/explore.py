"""``pushplan explore``: a local web page to explore a push (docs/explore.md)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..errors import InputError
from ._common import parse_count

__all__ = ["register", "run", "example_files"]

#: Where the pickers look when no file is given: the examples of the current folder.
EXAMPLE_PARTS = Path("examples") / "parts"
EXAMPLE_TOOLS = Path("examples") / "tools"


def register(sub: Any) -> None:
    p = sub.add_parser(
        "explore", help="open a local page to explore a push (part, tool, uncertainty)",
        description="Serve a page on http://127.0.0.1:PORT/ to pick or upload a part and a "
                    "tool, set the pose, its uncertainty, μ_c and the target ω, and see the "
                    "plan (the paper's region, eqs. 2-7), Fig. 4's capture map, the push in "
                    "the own simulator and a check in MuJoCo. Ctrl-C stops it.")
    p.add_argument("part", nargs="?", metavar="PART",
                   help="part file (YAML, JSON or a drawing); default: the first of "
                        "examples/parts; the picker offers the files of its folder")
    p.add_argument("--tool", metavar="TOOL",
                   help="tool file (YAML or JSON); default: the first of examples/tools; the "
                        "picker offers the files of its folder")
    p.add_argument("--port", metavar="P", default="8050",
                   help="the port on 127.0.0.1 (default 8050)")
    p.set_defaults(func=run)


def example_files(given: str | None, folder: Path, suffixes: tuple[str, ...],
                  option: str) -> list[str]:
    """The picker's files: ``given`` first, then the other files of its folder (or of
    ``folder`` without it) that end in one of ``suffixes``, by name."""
    where = Path(given).parent if given is not None else folder
    found = sorted(str(p) for p in where.glob("*")
                   if p.is_file() and p.suffix.lower() in suffixes) if where.is_dir() else []
    if given is not None:
        return [given] + [f for f in found if Path(f).resolve() != Path(given).resolve()]
    if not found:
        raise InputError(option, None, f"a file (there is no {folder} folder here to pick "
                                       "from)")
    return found


def run(args: argparse.Namespace) -> int:
    from ..explore import PART_SUFFIXES, TOOL_SUFFIXES
    from ..io import load_part_spec, load_tool

    port = parse_count("--port", args.port, 1, 65535)
    parts = example_files(args.part, EXAMPLE_PARTS, PART_SUFFIXES, "PART")
    tools = example_files(args.tool, EXAMPLE_TOOLS, TOOL_SUFFIXES, "--tool")
    # The files given are read before the page starts: a bad one is an error here.
    load_part_spec(parts[0])
    load_tool(tools[0])
    from ..explore import Explorer, create_app, serve

    explorer = Explorer(parts, tools)
    try:
        serve(create_app(explorer), port)
    finally:
        explorer.close()
    return 0
