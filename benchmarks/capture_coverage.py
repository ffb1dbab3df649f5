"""Capture sets of the Table I corners: tier sizes, nesting, and coverage of a second family.

For each of the nine Table I corners (``examples/parts/paper-alpha*-row*.yaml``, the file's
``corner:``), the Table I tool (``examples/tools/paper-tool.yaml``) and μ_c = 0 and 0.3, the
script computes the capture set (:func:`pushplan.sim.capture.capture_set`) and prints:

* the grid size and the count of each tier (``analytic``, ``guaranteed``, ``simulated``);
* whether analytic ⊆ simulated and guaranteed ⊆ simulated hold, with the number of starts
  that break each;
* the coverage of the validation family: V is the set of starts captured under every model
  of :data:`pushplan.sim.pressure.VALIDATION_FAMILY` (the simulated tier computed again
  with that family, on the same grid and with the same test), and the coverage is
  |S ∩ V| / |V| with S the simulated tier;
* the time per case (both sets).

Run: ``python benchmarks/capture_coverage.py [--resolution MM DEG] [--mu 0 0.3]
[--rows 1 5] [--workers N] [--cache DIR]``. Default resolution 10 mm × 10°. With
``--cache`` the sets are kept on disk (:class:`pushplan.sim.capture.CaptureCache`) and
read from there by a later run (and by ``benchmarks/capture_mujoco.py``); a set read from
the cache is marked, its time is not a computing time.
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np

from pushplan.io import load_part_spec, load_tool
from pushplan.sim.capture import CaptureCache, capture_set
from pushplan.sim.pressure import PRESSURE_FAMILY, VALIDATION_FAMILY

ROOT = Path(__file__).resolve().parent.parent
PARTS = ROOT / "examples" / "parts"
TOOL = ROOT / "examples" / "tools" / "paper-tool.yaml"
ALPHA = {1: 60, 2: 60, 3: 60, 4: 90, 5: 90, 6: 90, 7: 120, 8: 120, 9: 120}


def part_file(row: int) -> Path:
    return PARTS / f"paper-alpha{ALPHA[row]}-row{row}.yaml"


def grid_options(ap: argparse.ArgumentParser) -> None:
    """The options both capture benchmarks share: the grid, the workers, the cache."""
    ap.add_argument("--resolution", nargs=2, type=float, default=(10.0, 10.0),
                    metavar=("MM", "DEG"), help="grid spacing (default 10 mm, 10 deg)")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--cache", type=Path, default=None,
                    help="keep the capture sets in this folder")


def setup(args: argparse.Namespace):
    """The resolution (mm, rad), the Table I tool and the cache (or None) of ``args``."""
    res = (float(args.resolution[0]), math.radians(args.resolution[1]))
    cache = CaptureCache(args.cache) if args.cache is not None else None
    return res, load_tool(TOOL).tool, cache


def print_head(columns: str) -> None:
    """A Markdown table's head: ``columns`` separated by " | "."""
    print()
    print(f"| {columns} |")
    print("|" + " --- |" * (columns.count(" | ") + 1))


def compute(part, tool, cache, **options):
    """A capture set and whether it came from the cache."""
    if cache is None:
        return capture_set(part, tool, **options), False
    hits = cache.hits
    cs = cache.get(part, tool, **options)
    return cs, cache.hits > hits


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    grid_options(ap)
    ap.add_argument("--mu", nargs="+", type=float, default=(0.0, 0.3))
    ap.add_argument("--rows", nargs="+", type=int, default=list(range(1, 10)))
    args = ap.parse_args()
    res, tool, cache = setup(args)
    print(f"resolution {args.resolution[0]:g} mm x {args.resolution[1]:g} deg; "
          f"tool {TOOL.name} (finger radius {tool.finger_radius:g} mm); workers {args.workers}")
    print(f"family S: {', '.join(PRESSURE_FAMILY)}")
    print(f"family V: {', '.join(VALIDATION_FAMILY)}")
    print("push distance: the default, 4 (rho + finger spread); clearance 5 mm; "
          "rest margin 5 % of a facet; orientation tolerance 0.5 deg")
    print_head("row | alpha | corner | mu_c | grid | analytic | guaranteed | simulated | "
               "A ⊆ S (breaks) | G ⊆ S (breaks) | V | S ∩ V | coverage | pushes S + V | "
               "time (s)")
    worst = 1.0
    total = 0.0
    for mu in args.mu:
        for row in args.rows:
            spec = load_part_spec(part_file(row))
            part, k = spec.part, spec.corner
            opts = dict(corner=k, mu_contact=mu, resolution=res, clearance=5.0,
                        workers=args.workers, progress=False)
            t0 = time.perf_counter()
            cs, hit_s = compute(part, tool, cache, **opts)
            cv, hit_v = compute(part, tool, cache, pressure_models=VALIDATION_FAMILY,
                                **opts)
            dt = time.perf_counter() - t0
            total += dt
            a, g, s, v = (cs.tier("analytic"), cs.tier("guaranteed"), cs.tier("simulated"),
                          cv.tier("simulated"))
            a_out = int(np.count_nonzero(a & ~s))
            g_out = int(np.count_nonzero(g & ~s))
            nv = int(np.count_nonzero(v))
            sv = int(np.count_nonzero(s & v))
            cov = sv / nv if nv else float("nan")
            if nv:
                worst = min(worst, cov)
            cached = " (cached)" if hit_s or hit_v else ""
            print(f"| {row} | {ALPHA[row]} | {k} | {mu:g} | {a.shape[0]}x{a.shape[1]} = "
                  f"{a.size} | {int(a.sum())} | {int(g.sum())} | {int(s.sum())} | "
                  f"{'yes' if a_out == 0 else 'no'} ({a_out}) | "
                  f"{'yes' if g_out == 0 else 'no'} ({g_out}) | {nv} | {sv} | "
                  f"{100 * cov:.1f} % | {cs.pushes} + {cv.pushes} | {dt:.0f}{cached} |",
                  flush=True)
    print()
    print(f"lowest coverage {100 * worst:.1f} % (target >= 90 %); total {total:.0f} s")


if __name__ == "__main__":
    main()
