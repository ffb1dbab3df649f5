"""A checked plan from the paper's region first, against one from the capture sets.

``pushplan plan`` (``pushplan.sim.verify.plan_checked``) first plans in the paper's
stage-2 region (eqs. 2–7) and checks that plan in the simulator (96 pushes); only where that
fails does it compute the corners' capture sets (minutes of simulation, then cached). This
script plans the tutorial's push (trapezoid plate, round fingers, μ_c = 0.2, ±2 mm, ±2 mm,
±5°, target 0°) and Table I row 5 with the paper's tool (μ_c = 0, ±1 mm, ±1 mm, ±3°, target
0°) both ways, with an empty cache each time, and prints for each: the wall time, their
ratio (measured in the same run), the status, the tier, the tolerated scale and the push
distance with its source and the analytic bound.

Run: ``python benchmarks/plan_paper_first.py [--resolution MM,DEG]`` (default 10,10: the
capture sets' grid; 5,5 is the command's default and takes about four times longer).
"""

from __future__ import annotations

import argparse
import math
import tempfile
import time
from pathlib import Path

from pushplan.io import load_part, load_tool
from pushplan.sim.capture import CaptureCache
from pushplan.sim.verify import plan_checked

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
CASES = [
    ("tutorial (trapezoid, round fingers, mu_c 0.2)", "trapezoid-plate.yaml",
     "round-fingers.json", (250.0, 120.0, 15.0), (2.0, 2.0, 5.0), None),
    ("Table I row 5 (paper tool, mu_c 0)", "paper-alpha90-row5.yaml", "paper-tool.yaml",
     (0.0, 0.0, 0.0), (1.0, 1.0, 3.0), 0.0),
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", default="10,10")
    args = ap.parse_args()
    dx, dth = (float(v) for v in args.resolution.split(","))
    for title, part_file, tool_file, pose, unc, mu in CASES:
        part = load_part(EXAMPLES / "parts" / part_file)
        tool = load_tool(EXAMPLES / "tools" / tool_file)
        mu_c = tool.mu_contact if mu is None else mu
        print(f"{title}: resolution {dx:g} mm x {dth:g} deg")
        times = {}
        for paper_first in (True, False):
            with tempfile.TemporaryDirectory() as folder:
                t0 = time.perf_counter()
                plan = plan_checked(part, tool.tool, (pose[0], pose[1], math.radians(pose[2])),
                                    (unc[0], unc[1], math.radians(unc[2])), mu_contact=mu_c or 0.0,
                                    target=0.0, resolution=(dx, math.radians(dth)),
                                    cache=CaptureCache(Path(folder)), progress=False,
                                    paper_first=paper_first)
                times[paper_first] = time.perf_counter() - t0
            v = plan.verified
            checked = f"{v.succeeded}/{v.pushes}" if v is not None else "-"
            print(f"  {'paper region first' if paper_first else 'capture sets':<19} "
                  f"{times[paper_first]:8.1f} s  {plan.status.value:<8} tier {plan.capture:<10} "
                  f"scale {plan.scale:5.2f}  checked {checked:>6}  distance "
                  f"{plan.push_distance:6.1f} mm ({plan.push_distance_source}; bound "
                  f"{plan.push_distance_bound:6.1f} mm)")
        print(f"  capture sets / paper region first: {times[False] / times[True]:.1f}x")


if __name__ == "__main__":
    main()
