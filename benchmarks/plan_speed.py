"""Wall time of a whole ``pushplan plan`` run, start-up included, as ratios against baselines
of the same run.

Baselines: the bare interpreter (``python -c pass``) and the interpreter with numpy imported
(``python -c "import numpy"``), which every run pays. Each command runs ``--repeat`` times
in a fresh process; the median and the fastest are printed (the fastest is the figure of a
quiet machine). The package's bytecode is compiled first, as ``pip install`` leaves it (a
checkout run with PYTHONDONTWRITEBYTECODE would otherwise compile every module on each run).
Then one run is split into its phases in process: imports, parsing the command line, reading
the files, planning, the rest interval (eq. 17) and writing the JSON.

    python benchmarks/plan_speed.py [--repeat 15]
"""

from __future__ import annotations

import argparse
import compileall
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PARTS = ROOT / "examples" / "parts"
TOOL = ROOT / "examples" / "tools" / "paper-tool.yaml"
POSE = ["--pose", "100,50,10", "--uncertainty", "2,2,5", "--json"]
RUNS = {
    "plan row-5 part, target 0":
        ["plan", str(PARTS / "paper-alpha90-row5.yaml"), "--tool", str(TOOL), *POSE,
         "--target-deg", "0"],
    "plan L-bracket, psi free":
        ["plan", str(PARTS / "l-bracket.yaml"), "--tool", str(TOOL), *POSE],
    "plan trapezoid, psi free":
        ["plan", str(PARTS / "trapezoid-plate.yaml"), "--tool", str(TOOL), *POSE],
}

PHASES = """
import io, json, math, time
t = [time.perf_counter()]
import numpy
t.append(time.perf_counter())
import yaml
t.append(time.perf_counter())
from pushplan.cli import build_parser
import pushplan.cli.plan
from pushplan.io import load_part_spec, load_tool
from pushplan.planning import final_orientation, plan_push
from pushplan.plan_result import plan_to_json
from pushplan._serialize import _plain
t.append(time.perf_counter())
args = build_parser("plan").parse_args(ARGV)
t.append(time.perf_counter())
spec, tool = load_part_spec(args.part), load_tool(args.tool)
t.append(time.perf_counter())
plan = plan_push(spec.part, tool.tool, (100, 50, math.radians(10)), (2, 2, math.radians(5)),
                 mu_contact=tool.mu_contact or 0.0, target=0.0)
t.append(time.perf_counter())
pushplan.cli.plan._rest_interval(plan, final_orientation(plan, spec.part))
t.append(time.perf_counter())
json.dumps(_plain(plan_to_json(plan)), indent=2)
t.append(time.perf_counter())
print(" ".join(f"{b - a:.6f}" for a, b in zip(t, t[1:])))
"""
PHASE_NAMES = ["import numpy", "import yaml", "import pushplan (cli, io, planning)",
               "parse the command line", "read part and tool files", "plan_push",
               "rest interval (eq. 17)", "JSON of the plan"]


def timed(cmd: list[str], repeat: int) -> tuple[float, float]:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15)
    args = ap.parse_args()
    compileall.compile_dir(ROOT / "src" / "pushplan", quiet=1)
    py = sys.executable
    exe = str(Path(py).parent / "pushplan")
    bare = timed([py, "-c", "pass"], args.repeat)
    base = timed([py, "-c", "import numpy"], args.repeat)
    print(f"{'':34s} {'median':>9s} {'fastest':>9s}   ratio to python + numpy")
    print(f"{'python':34s} {bare[0] * 1e3:7.1f} ms {bare[1] * 1e3:7.1f} ms   "
          f"{bare[0] / base[0]:.2f}")
    print(f"{'python + numpy':34s} {base[0] * 1e3:7.1f} ms {base[1] * 1e3:7.1f} ms   1.00")
    for name, argv in RUNS.items():
        t = timed([exe, *argv], args.repeat)
        print(f"{name:34s} {t[0] * 1e3:7.1f} ms {t[1] * 1e3:7.1f} ms   {t[0] / base[0]:.2f}"
              f"  (+{(t[0] - base[0]) * 1e3:.0f} ms)")
    code = PHASES.replace("ARGV", repr(RUNS["plan row-5 part, target 0"]))
    rows = []
    for _ in range(args.repeat):
        out = subprocess.run([py, "-c", code], check=True, capture_output=True, text=True)
        rows.append([float(x) for x in out.stdout.split()])
    print("\nphases of the row-5 run in one process (median over the runs):")
    for i, name in enumerate(PHASE_NAMES):
        print(f"  {name:36s} {statistics.median(r[i] for r in rows) * 1e3:7.1f} ms")


if __name__ == "__main__":
    main()
