"""Speed of a whole ``pushplan plan`` run, as ratios against baselines of the same run.

Baselines: the interpreter with numpy imported (``python -c "import numpy"``) and the same
with pydantic and pyyaml (what reading a part file costs at the least). Prints the median
wall time of each over ``--repeat`` runs and the ratios.

    python benchmarks/plan_speed.py [--repeat 7]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PART = ROOT / "examples" / "parts" / "paper-alpha90-row5.yaml"
TOOL = ROOT / "examples" / "tools" / "paper-tool.yaml"


def timed(cmd: list[str], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    py = sys.executable
    exe = str(Path(py).parent / "pushplan")
    base = timed([py, "-c", "import numpy"], args.repeat)
    io_base = timed([py, "-c", "import numpy, pydantic, yaml"], args.repeat)
    plan = timed([exe, "plan", str(PART), "--tool", str(TOOL), "--pose", "100,50,10",
                  "--uncertainty", "2,2,5", "--target-deg", "0", "--json"], args.repeat)
    free = timed([exe, "plan", str(ROOT / "examples" / "parts" / "trapezoid-plate.yaml"),
                  "--tool", str(TOOL), "--pose", "100,50,10", "--uncertainty", "2,2,5",
                  "--json"], args.repeat)
    t0 = time.perf_counter()
    from pushplan.io import load_part_spec, load_tool
    from pushplan.planning import plan_push

    spec, tool = load_part_spec(PART), load_tool(TOOL)
    n = 20
    t1 = time.perf_counter()
    for _ in range(n):
        plan_push(spec.part, tool.tool, (100, 50, 0.17), (2, 2, 0.087), mu_contact=0.3,
                  target=0.0)
    lib = (time.perf_counter() - t1) / n
    print(f"python + numpy                 {base * 1e3:7.1f} ms  (1.00)")
    print(f"python + numpy + pydantic/yaml {io_base * 1e3:7.1f} ms  ({io_base / base:.2f})")
    print(f"pushplan plan (omega given)    {plan * 1e3:7.1f} ms  ({plan / base:.2f})")
    print(f"pushplan plan (psi free, 4 c.) {free * 1e3:7.1f} ms  ({free / base:.2f})")
    print(f"plan_push in process           {lib * 1e3:7.1f} ms  ({lib / base:.2f})")
    print(f"(imports in process: {(t1 - t0) * 1e3:.1f} ms)")


if __name__ == "__main__":
    main()
