"""Cost of the outputs beside the plan itself: the robot path, the figures, the report.

In one process, for each example part: the median time of ``plan_push`` (the baseline), of
``robot_path`` for that plan, and of ``report_html`` (all its pictures, ``--trials`` own
Monte Carlo pushes and ``--mujoco-trials`` in MuJoCo); and once, ``paper_figures`` drawn to
PNG. Prints the medians and their ratios to the plan's time.

    python benchmarks/bench_outputs.py [--repeat 3] [--trials 8] [--mujoco-trials 0]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def timed(fn, repeat):  # type: ignore[no-untyped-def]
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    from pushplan.figures import paper_figures
    from pushplan.io import load_part, load_tool
    from pushplan.path import robot_path
    from pushplan.planning import plan_push
    from pushplan.plotting import figure_png
    from pushplan.report import report_html

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--trials", type=int, default=8)
    ap.add_argument("--mujoco-trials", type=int, default=0)
    args = ap.parse_args()
    tool = load_tool(ROOT / "examples" / "tools" / "paper-tool.yaml")
    print(f"{'part':<22} {'plan [s]':>9} {'path/plan':>10} {'report/plan':>12}")
    for f in sorted((ROOT / "examples" / "parts").glob("*.yaml")):
        part = load_part(f)

        def plan(part=part):  # type: ignore[no-untyped-def]
            return plan_push(part, tool.tool, (100, 50, 0.0), (1, 1, math.radians(2)),
                             mu_contact=0.3)

        t_plan, p = timed(plan, args.repeat)
        t_path, _ = timed(lambda p=p, part=part: robot_path(p, part), args.repeat)
        t_rep, _ = timed(lambda p=p, part=part: report_html(
            p, part, tool.tool, trials=args.trials, mujoco_trials=args.mujoco_trials),
            args.repeat)
        print(f"{f.stem:<22} {t_plan:>9.3f} {t_path / t_plan:>10.2f} {t_rep / t_plan:>12.1f}")
    t_fig, _ = timed(lambda: [figure_png(f.draw()) for f in paper_figures(ROOT / "examples")],
                     1)
    print(f"paper_figures drawn to PNG: {t_fig:.2f} s")


if __name__ == "__main__":
    main()
