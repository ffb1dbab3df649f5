"""A repeated ``pushplan plan`` read from the plan cache, against planning and checking it.

In a fresh cache folder (``PUSHPLAN_CACHE``), for the row-5 part of the quick start and the
trapezoid of the tutorial: the first ``pushplan plan`` (plans, checks the plan in the
simulator, stores it), then ``--repeat`` more runs of the same command (each reads the
stored plan back, :mod:`pushplan.sim.plan_cache`), and the same command with ``--no-cache``
(plans and checks again, the numba kernel already in its disk cache). Every run is a whole
process. Baselines of the same run: ``python -c "import numpy"`` and ``pushplan --help``.
The median and the fastest of the repeated runs are printed, and their ratios to the
baselines.

    python benchmarks/bench_plan_cache.py [--repeat 9]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PARTS = ROOT / "examples" / "parts"
TOOLS = ROOT / "examples" / "tools"
RUNS = {
    "row-5 part, quick start":
        ["plan", str(PARTS / "paper-alpha90-row5.yaml"), "--tool", str(TOOLS / "paper-tool.yaml"),
         "--pose", "200,100,10", "--uncertainty", "2,2,5", "--target-deg", "0", "--json"],
    "trapezoid, tutorial":
        ["plan", str(PARTS / "trapezoid-plate.yaml"), "--tool", str(TOOLS / "round-fingers.json"),
         "--pose", "250,120,15", "--uncertainty", "2,2,5", "--target-deg", "0", "--json"],
}


def timed(cmd: list[str], repeat: int, env: dict[str, str]) -> list[float]:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=False, stdout=subprocess.DEVNULL, env=env)
        times.append(time.perf_counter() - t0)
    return times


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=9)
    args = ap.parse_args()
    exe = str(Path(sys.executable).parent / "pushplan")
    with tempfile.TemporaryDirectory() as folder:
        env = {**os.environ, "PUSHPLAN_CACHE": folder}
        numpy = statistics.median(timed([sys.executable, "-c", "import numpy"], args.repeat,
                                        env))
        helped = statistics.median(timed([exe, "--help"], args.repeat, env))
        print(f"baselines: python + numpy {numpy * 1e3:.0f} ms, pushplan --help "
              f"{helped * 1e3:.0f} ms (medians of {args.repeat})")
        for name, argv in RUNS.items():
            first = timed([exe, *argv], 1, env)[0]
            again = timed([exe, *argv], args.repeat, env)
            fresh = timed([exe, *argv, "--no-cache"], 1, env)[0]
            med, low = statistics.median(again), min(again)
            print(f"{name}: first run {first:.2f} s; again, from the plan cache: median "
                  f"{med * 1e3:.0f} ms, fastest {low * 1e3:.0f} ms ({med / numpy:.1f}x python + "
                  f"numpy, {med / helped:.1f}x --help); --no-cache {fresh:.2f} s "
                  f"({fresh / med:.1f}x the cached run)")


if __name__ == "__main__":
    main()
