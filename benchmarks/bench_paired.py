"""The plan check's simulation in this tree against another revision's, paired in one process.

On a shared machine the speed of a whole run can change by a factor of two from one minute
to the next, so two runs of a benchmark cannot tell a 5 % change. This script loads the
package of another git revision beside this one (``git archive`` of its ``src/pushplan``
into a temporary folder, imported as ``pushplan_base``; its compiled simulator is compiled
there on the first run), and simulates the pushes of the same plan checks (``sim.verify``
on cases of the soundness family, as ``bench_verify.py`` draws them) with both, one check
after the other, ``--rounds`` times. It prints the median and quartiles of the per-check
ratios of this tree's time to the revision's, and whether every push ended bitwise the same
(final poses and settle distances).

With ``--whole`` it times the whole check instead (``verify_plan``: the supports, the
scenes, the simulation and the verdict), each package checking the plans its own planner
made of the same cases, and compares their verdicts instead of the poses.

Run: ``python benchmarks/bench_paired.py REV [--whole] [--cases N] [--seed S] [--rounds R]
[--threads T]`` (default 40 cases, seed 7, 4 rounds, numba's default threads).
"""

from __future__ import annotations

import argparse
import importlib
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.property.test_soundness import _plan, draw_cases  # noqa: E402

from pushplan.sim import quasistatic as here  # noqa: E402
from pushplan.sim.pressure import PRESSURE_FAMILY  # noqa: E402
from pushplan.sim.verify import VERIFY_SAMPLES, _check_scenes, _probe  # noqa: E402


def _load(rev: str, where: Path) -> Any:
    """The package of revision ``rev``, as ``pushplan_base``."""
    tar = where / "src.tar"
    with tar.open("wb") as fh:
        subprocess.run(["git", "-C", str(ROOT), "archive", rev, "src/pushplan"], stdout=fh,
                       check=True)
    with tarfile.open(tar) as tf:
        tf.extractall(where, filter="data")
    (where / "src" / "pushplan").rename(where / "pushplan_base")
    sys.path.insert(0, str(where))
    for name in ("sim.quasistatic", "sim.verify", "planning", "part", "tool"):
        importlib.import_module(f"pushplan_base.{name}")
    return importlib.import_module("pushplan_base")


def _whole(cases: list[Any], base: Any, rounds: int) -> tuple[list[float], bool, int]:
    """Per-check time ratios of the whole check (this tree over ``base``), whether the
    verdicts agree, and the number of checks."""
    from pushplan.sim.verify import verify_plan

    pairs = []
    for part, tool, pose, unc, target, mu in cases:
        mine = _plan((part, tool, pose, unc, target, mu))
        if mine is None or not mine.ok:
            continue
        bpart = base.part.Part([tuple(v) for v in part.vertices.tolist()], part.com)
        btool = base.tool.Tool(tool.finger_n, tool.finger_m, tool.rotation, tool.finger_radius)
        theirs = base.planning.plan_push(bpart, btool, pose, unc, mu_contact=mu, target=target)
        pairs.append(((mine, part), (theirs, bpart)))
    check = (verify_plan, base.sim.verify.verify_plan)
    for k in range(2):
        check[k](*pairs[0][k], shorten=True)  # loads the compiled simulator
    ratios = []
    same = True
    for _ in range(max(rounds, 1)):
        for pair in pairs:
            dt = []
            out = []
            for k in range(2):
                t0 = time.perf_counter()
                out.append(check[k](*pair[k], shorten=True))
                dt.append(time.perf_counter() - t0)
            ratios.append(dt[0] / dt[1])
            same = same and out[0].ok == out[1].ok
    return ratios, same, len(pairs)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", help="the git revision to compare with, e.g. HEAD~3")
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--threads", type=int, default=0, help="numba threads (0: default)")
    ap.add_argument("--whole", action="store_true", help="time the whole check")
    args = ap.parse_args()
    import numba
    import numpy as np

    if args.threads:
        numba.set_num_threads(args.threads)
    cases = draw_cases(np.random.default_rng(args.seed), args.cases)
    with tempfile.TemporaryDirectory() as tmp:
        base = _load(args.rev, Path(tmp))
        if args.whole:
            ratios, same, n = _whole(cases, base, args.rounds)
            q = np.percentile(ratios, [25, 50, 75])
            print(f"{n} plan checks, {args.rounds} rounds, {numba.get_num_threads()} threads")
            print(f"the whole check, this tree / {args.rev}: median {q[1]:.3f} (quartiles "
                  f"{q[0]:.3f}–{q[2]:.3f})")
            print(f"the same verdicts: {same}")
            return
        base = base.sim.quasistatic
        plans = [(c[0], _plan(c)) for c in cases]
        checks = [_check_scenes(_probe(p), part, PRESSURE_FAMILY, VERIFY_SAMPLES, 0, None)
                  for part, p in plans if p is not None and p.ok]
        for mod in (here, base):
            mod.simulate_batch(checks[0][:4], record=False, stop_early=True)  # type: ignore[attr-defined]
        ratios = []
        same = True
        for _ in range(max(args.rounds, 1)):
            for scenes in checks:
                t0 = time.perf_counter()
                a = here.simulate_batch(scenes, record=False, stop_early=True)
                t1 = time.perf_counter()
                b = base.simulate_batch(scenes, record=False, stop_early=True)  # type: ignore[attr-defined]
                t2 = time.perf_counter()
                ratios.append((t1 - t0) / (t2 - t1))
                same = same and np.array_equal(a.final_pose, b.final_pose, equal_nan=True) \
                    and np.array_equal(a.settle_distance, b.settle_distance, equal_nan=True)
    q = np.percentile(ratios, [25, 50, 75])
    print(f"{len(checks)} plan checks ({sum(len(s) for s in checks)} pushes), {args.rounds} "
          f"rounds, {numba.get_num_threads()} threads")
    print(f"this tree / {args.rev}, per check: median {q[1]:.3f} (quartiles {q[0]:.3f}–"
          f"{q[2]:.3f})")
    print(f"every push ended bitwise the same: {same}")


if __name__ == "__main__":
    main()
