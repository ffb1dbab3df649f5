"""A capture map of about 1,000 starts, the whole process, against the process's start-up.

The capture issue's speed target: a 1,000-start map with the whole pressure family in at
most 15 s on 2 cores, the whole process. This script picks the grid spacing (the same in mm
and degrees) whose grid on a Table I corner holds the number of starts closest to
``--starts``, then runs ``pushplan capture PART --tool TOOL --resolution R,R --no-cache
--json`` as a child process (the set computed afresh, on every core: ``capture_set``'s
default workers) and prints, measured in the same run:

* the wall time of the start-up alone (``pushplan capture --help``, the baseline), and of
  the map, with their ratio;
* the map's starts, its tier counts and the pushes it simulated, and the time per start.

Run: ``python benchmarks/bench_capture_map.py [--row N] [--mu MU] [--starts N]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

from pushplan.capture_set import start_grid
from pushplan.io import load_part_spec, load_tool
from pushplan.sim.capture import _corner_rotation

ROOT = Path(__file__).resolve().parent.parent
ROWS = {1: "alpha60-row1", 2: "alpha60-row2", 3: "alpha60-row3", 4: "alpha90-row4",
        5: "alpha90-row5", 6: "alpha90-row6", 7: "alpha120-row7", 8: "alpha120-row8",
        9: "alpha120-row9"}


def spacing_for(part_file: Path, tool_file: Path, mu: float, starts: int) -> tuple[float, int]:
    """The grid spacing (mm = deg, in steps of 0.1) whose grid is nearest ``starts``."""
    spec = load_part_spec(part_file)
    tool = load_tool(tool_file).tool
    _, pc, _, tool_g = _corner_rotation(spec.part, tool, spec.corner, mu)
    best = (math.inf, 0.0, 0)
    for tenth in range(30, 201):
        r = tenth / 10
        vx, th = start_grid(pc, tool_g, (r, math.radians(r)))
        n = len(vx) * len(th)
        best = min(best, (abs(n - starts), r, n))
    return best[1], best[2]


def timed(cmd: list[str]) -> tuple[float, str]:
    t0 = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return time.perf_counter() - t0, done.stdout


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--row", type=int, default=5, choices=sorted(ROWS))
    ap.add_argument("--mu", type=float, default=0.0)
    ap.add_argument("--starts", type=int, default=1000)
    args = ap.parse_args()
    part = ROOT / "examples" / "parts" / f"paper-{ROWS[args.row]}.yaml"
    tool = ROOT / "examples" / "tools" / "paper-tool.yaml"
    r, n = spacing_for(part, tool, args.mu, args.starts)
    cli = [sys.executable, "-m", "pushplan", "capture", str(part), "--tool", str(tool),
           "--mu-contact", f"{args.mu:g}"]
    t_start, _ = timed([*cli, "--help"])
    t_map, out = timed([*cli, "--resolution", f"{r:g},{r:g}", "--no-cache", "--json"])
    d = json.loads(out)
    print(f"Table I row {args.row}, mu_c {args.mu:g}: grid {r:g} mm x {r:g} deg, {n} starts, "
          f"{os.cpu_count()} cores")
    print(f"start-up alone (baseline): {t_start:.2f} s")
    print(f"the map: {t_map:.1f} s, {t_map / t_start:.0f} x the start-up; "
          f"{1000 * t_map / n:.1f} ms a start; {d['pushes']} pushes")
    print(f"tiers: analytic {d['counts']['analytic']}, guaranteed {d['counts']['guaranteed']}, "
          f"simulated {d['counts']['simulated']}")


if __name__ == "__main__":
    main()
