"""Wall time of a whole ``pushplan plan`` run for outlines of 100 to 10,000 vertices, as
ratios against baselines of the same run.

The part is a 100 mm plate with two square corners below and a half-disc above, flattened
into n − 2 vertices (a CAD arc read with a fine chord tolerance). Each command runs
``--repeat`` times in a fresh process, start-up included, with ``--analytic --no-verify``
(the paper's region, no simulation: the planner's own work); the check in the simulator
that ``plan`` adds by default is timed once per size as its own row. Baselines: the
interpreter with numpy imported, and the same plan for the 4-vertex trapezoid of ``examples/parts``.

    python benchmarks/bench_outline_size.py [--repeat 7] [--sizes 100,1000,10000]
"""

from __future__ import annotations

import argparse
import compileall
import json
import sys
import tempfile
from pathlib import Path

from plan_speed import timed  # the same folder

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from tests.test_fine_outlines import tombstone  # noqa: E402 (the part the tests push)

TOOL = ROOT / "examples" / "tools" / "paper-tool.yaml"
TRAPEZOID = ROOT / "examples" / "parts" / "trapezoid-plate.yaml"
POSE = ["--pose", "0,0,0", "--uncertainty", "1,1,3", "--analytic", "--no-verify"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--sizes", default="100,1000,10000")
    args = ap.parse_args()
    compileall.compile_dir(ROOT / "src" / "pushplan", quiet=1)
    py = sys.executable
    exe = str(Path(py).parent / "pushplan")
    base = timed([py, "-c", "import numpy"], args.repeat)
    small = timed([exe, "plan", str(TRAPEZOID), "--tool", str(TOOL), *POSE], args.repeat)
    print(f"{'':36s} {'median':>9s} {'fastest':>9s}   ratio to numpy / to 4 vertices")
    print(f"{'python + numpy':36s} {base[0] * 1e3:7.1f} ms {base[1] * 1e3:7.1f} ms   1.00")
    print(f"{'plan, 4 vertices (trapezoid)':36s} {small[0] * 1e3:7.1f} ms "
          f"{small[1] * 1e3:7.1f} ms   {small[0] / base[0]:.2f} / 1.00")
    with tempfile.TemporaryDirectory() as tmp:
        for n in (int(s) for s in args.sizes.split(",")):
            path = Path(tmp) / f"tombstone-{n}.json"
            path.write_text(json.dumps(tombstone(n).to_dict()))
            for label, extra in (("text", []), ("--json", ["--json"])):
                t = timed([exe, "plan", str(path), "--tool", str(TOOL), *POSE, *extra],
                          args.repeat)
                name = f"plan, {n:,} vertices, {label}"
                print(f"{name:36s} {t[0] * 1e3:7.1f} ms {t[1] * 1e3:7.1f} ms   "
                      f"{t[0] / base[0]:.2f} / {t[0] / small[0]:.2f}")
            t = timed([exe, "plan", str(path), "--tool", str(TOOL), *POSE[:-1]], 1)
            name = "  the same, verified (one run)"
            print(f"{name:36s} {t[0] * 1e3:7.1f} ms {'':9s}   "
                  f"{t[0] / base[0]:.2f} / {t[0] / small[0]:.2f}")


if __name__ == "__main__":
    main()
