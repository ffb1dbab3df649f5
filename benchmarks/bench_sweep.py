"""Rows per second of ``pushplan sweep`` with 1 worker and with 2 on the same rows.

Sweeps the first ``--parts`` parts of examples/catalogue (sorted by name; default all 33)
with the paper's tool at its file's μ_c (``--mu-contact`` to change it), the default
guaranteed tier and ``--trials`` Monte Carlo pushes a row, on a
local cluster of 1 and then of 2 worker processes. Each cluster is started and warmed up
(every worker imports pushplan once) before the clock starts, so the times are the rows'
own; the start-up is printed apart. Prints rows/s, rows/s per worker, the speed-up of 2
workers over 1 (the baseline measured in the same run), and whether both runs gave the same
rows (every column but ``seconds``).

Run: ``python benchmarks/bench_sweep.py [--parts N] [--trials N] [--mu-contact MU]
[--repeat K]``.
"""

from __future__ import annotations

import argparse
import logging
import math
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CATALOGUE = ROOT / "examples" / "catalogue"
TOOL = ROOT / "examples" / "tools" / "paper-tool.yaml"


def _warm() -> int:
    import pushplan.sweep  # noqa: F401 - the import a worker pays once

    return 0


def _same(a: object, b: object) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--parts", type=int, default=0, help="parts (default 0: all)")
    ap.add_argument("--mu-contact", type=float, help="μ_c (default: the tool file's)")
    ap.add_argument("--trials", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs per worker count (the fastest is kept)")
    args = ap.parse_args()
    from distributed import Client, LocalCluster

    from pushplan.sweep import SWEEP_COLUMNS, SweepOptions, run_sweep

    parts = sorted(CATALOGUE.glob("*.yaml"))[: args.parts or None]
    opts = SweepOptions(trials=args.trials)
    results: dict[int, tuple[float, list[dict[str, object]]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        cat = Path(tmp) / "parts.txt"
        cat.write_text("".join(f"{p}\n" for p in parts))
        for n in (1, 2):
            t0 = time.perf_counter()
            with LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                              host="127.0.0.1", dashboard_address="127.0.0.1:0",
                              silence_logs=logging.ERROR) as cluster, \
                    Client(cluster) as client:
                client.run(_warm)
                start = time.perf_counter() - t0
                best = math.inf
                rows: list[dict[str, object]] = []
                for k in range(args.repeat):
                    out = Path(tmp) / f"w{n}-{k}.parquet"
                    t1 = time.perf_counter()
                    res = run_sweep(cat, [str(TOOL)], out, options=opts,
                                    mu_contact=None if args.mu_contact is None else
                                    [args.mu_contact],
                                    scheduler=cluster.scheduler_address, progress=False,
                                    html=False)
                    best = min(best, time.perf_counter() - t1)
                    rows = res.rows
            results[n] = (best, rows)
            print(f"{n} worker{'s' if n > 1 else ' '}: {len(rows)} rows in {best:6.1f} s = "
                  f"{len(rows) / best:.3f} rows/s, {len(rows) / best / n:.3f} rows/s per "
                  f"worker (cluster start-up {start:.1f} s)")
    (t1, r1), (t2, r2) = results[1], results[2]
    cols = [c for c, _ in SWEEP_COLUMNS if c != "seconds"]
    same = len(r1) == len(r2) and all(_same(a[c], b[c])
                                      for a, b in zip(r1, r2, strict=True) for c in cols)
    errors = sum(1 for r in r1 if r["error"] is not None)
    print(f"speed-up of 2 workers over 1: {t1 / t2:.2f} (efficiency {t1 / t2 / 2:.0%})")
    print(f"rows equal with 1 and 2 workers (every column but seconds): {same}; "
          f"{errors} rows with an error")
    mu = "the tool file's" if args.mu_contact is None else f"{args.mu_contact:g}"
    print(f"parts: {len(parts)}, μ_c: {mu}, trials: {args.trials}, tier: {opts.tier}, resolution: "
          f"{opts.resolution[0]:g} mm, {opts.resolution[1]:g} deg")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
