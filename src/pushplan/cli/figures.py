"""``pushplan figures``: redraw the paper's figures from the shipped example parts."""

from __future__ import annotations

import argparse
import sys
from typing import Any

__all__ = ["register", "run"]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "figures", help="redraw the paper's figures (4, 7-14) from the example parts",
        description="Compute and draw every figure of Balorda & Bajd (1994) that pushplan can "
                    "compute, from the example parts; each figure is written as NAME.png with "
                    "its numbers in NAME.json beside it.")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="folder to write the figures to (made if missing; the folder it lies "
                        "in must exist)")
    p.add_argument("--examples", metavar="DIR",
                   help="folder with the example parts/ and tools/ (default: the source "
                        "tree's examples/)")
    p.add_argument("--force", action="store_true", help="overwrite existing files")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..figures import write_figures

    paths = write_figures(args.out, force=args.force, examples=args.examples)
    for p in paths:
        sys.stdout.write(f"{p}\n")
    return 0
