"""Cost of one ``design`` run on the nine Table I parts, as a ratio against one ``plan_push``
call on one part measured in the same run.

The baseline is the median of ``--repeat`` calls of
``plan_push(row 5, paper tool, (0, 0, 0), (1, 1, 1 deg))`` (the call the design makes once
per part and candidate tool). Then one :func:`pushplan.design.design_tool` run on the nine
parts with the command's defaults (or the options given), the paper's tool as baseline, in
this process; its wall time is printed with its count of plan_push calls and checks and
the ratio to the baseline. The machine is shared: the ratio, not the seconds, is the figure.

    python benchmarks/bench_design.py [--repeat 9] [--spread 30,120] [--spread-step 5]
                                      [--height 10] [--workers 1]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

from pushplan.design import REFERENCE_POSE, REFERENCE_UNCERTAINTY, design_tool
from pushplan.io import load_part, load_tool
from pushplan.planning import plan_push

ROOT = Path(__file__).resolve().parent.parent
PARTS = sorted((ROOT / "examples" / "parts").glob("paper-*.yaml"))
TOOL = ROOT / "examples" / "tools" / "paper-tool.yaml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--spread", default="30,120")
    ap.add_argument("--spread-step", type=float, default=5.0)
    ap.add_argument("--height", type=float, default=10.0)
    ap.add_argument("--workers", type=int, default=1)
    args = ap.parse_args()
    parts = [load_part(p) for p in PARTS]
    tool = load_tool(TOOL).tool
    row5 = next(p for p in parts if p.name.endswith("row5"))
    plan_push(row5, tool, REFERENCE_POSE, REFERENCE_UNCERTAINTY)  # warm caches and imports
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        plan_push(row5, tool, REFERENCE_POSE, REFERENCE_UNCERTAINTY)
        times.append(time.perf_counter() - t0)
    base = statistics.median(times)
    lo, hi = (float(x) for x in args.spread.split(","))
    t0 = time.perf_counter()
    r = design_tool(parts, spread=(lo, hi), spread_step=args.spread_step, height=args.height,
                    baseline=tool, workers=args.workers, progress=False)
    wall = time.perf_counter() - t0
    print(f"one plan_push (row 5, median of {args.repeat}): {1000 * base:.1f} ms")
    print(f"one design run, nine parts, spread {lo:g}-{hi:g} mm every {args.spread_step:g}, "
          f"heights ±{args.height:g} mm, workers {args.workers}: {wall:.1f} s")
    print(f"  plan_push calls (candidates × parts): {r.evaluations}; checks (24 pushes): "
          f"{r.checks}; full checks (96 pushes): {r.final_checks}")
    print(f"  designed tool N = {r.tool.finger_n}, M = {r.tool.finger_m}, spread "
          f"{r.tool.spread:.2f} mm: worst scale {r.worst_scale:.3f}; paper tool "
          f"{r.baseline.worst_scale if r.baseline else math.nan:.3f}")
    print(f"ratio design / plan_push: {wall / base:.0f}")
    print(f"ratio design / (plan_push × evaluations): {wall / (base * r.evaluations):.2f}")


if __name__ == "__main__":
    main()
