"""The cost of checking a plan in the simulator, against the cost of making it.

Draws random cases of the soundness family (``tests/property/test_soundness.py``: convex
and non-convex parts, point and round fingers, μ_c = 0 and 0.3), plans each with
``plan_push`` (the paper's region, eqs. 2–7) and checks every ``ok`` plan with the
planner's check (96 pushes: the box's 8 corners and 8 poses inside it, six pressure
models). Prints, measured in the same run:

* planning time per case, and checking time per ``ok`` plan, one plan at a time
  (``verify_plan``) and all plans in one batch (``verify_plans``), with their ratios to
  the planning time;
* the share of cases planned ``ok`` before the check and after it, and each ``ok`` plan's
  verdict.

With ``--numpy`` the check uses the numpy step of the simulator (``SimSettings(compiled=
False)``) instead of the compiled one.

Run: ``python benchmarks/bench_verify.py [--cases N] [--seed S] [--numpy]`` (default 40
cases).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.property.test_soundness import KINDS, _plan, draw_case  # noqa: E402

from pushplan.sim.quasistatic import SimSettings  # noqa: E402
from pushplan.sim.verify import verify_plan, verify_plans  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--numpy", action="store_true", help="the numpy step, not the compiled")
    args = ap.parse_args()
    settings = SimSettings(compiled=not args.numpy)
    import numpy as np

    rng = np.random.default_rng(args.seed)
    cases = []
    while len(cases) < args.cases:
        c = draw_case(rng, KINDS[len(cases) % len(KINDS)])
        if c is not None:
            cases.append(c)
    t0 = time.perf_counter()
    plans = [_plan(c) for c in cases]
    t_plan = (time.perf_counter() - t0) / len(cases)
    ok = [(c[0], p) for c, p in zip(cases, plans, strict=True) if p is not None and p.ok]
    if not ok:
        print("no ok plan among the cases; draw more (--cases)")
        return
    t0 = time.perf_counter()
    one = [verify_plan(p, part, shorten=True, settings=settings) for part, p in ok]
    t_one = (time.perf_counter() - t0) / len(ok)
    t0 = time.perf_counter()
    bulk = verify_plans([p for _, p in ok], [part for part, _ in ok], shorten=True,
                        settings=settings)
    t_bulk = (time.perf_counter() - t0) / len(ok)
    same = all(a.ok == b.ok for a, b in zip(one, bulk, strict=True))
    gap = max(abs(a.push_distance - b.push_distance) for a, b in zip(one, bulk, strict=True))
    kept = sum(p.ok for p in bulk)
    print(f"cases: {len(cases)}; ok before the check: {len(ok)} ({len(ok) / len(cases):.0%}); "
          f"after: {kept} ({kept / len(cases):.0%}; the check kept {kept / len(ok):.0%})")
    print(f"plan_push per case:           {1e3 * t_plan:8.1f} ms   1.00")
    print(f"verify_plan per ok plan:      {1e3 * t_one:8.1f} ms   {t_one / t_plan:6.1f}x")
    print(f"verify_plans (batch), per ok: {1e3 * t_bulk:8.1f} ms   {t_bulk / t_plan:6.1f}x "
          f"(one at a time / batch: {t_one / t_bulk:.2f}x)")
    # The batch steps its pushes together (per-push step control, batched linear algebra):
    # the same verdicts, push distances equal to rounding.
    print(f"batch and one-at-a-time verdicts identical: {same}; largest push distance "
          f"difference {gap:.2e} mm")
    step = "numpy" if args.numpy else "compiled"
    print(f"{step} step; verdicts of the ok plans (1 kept): "
          + "".join("1" if p.ok else "0" for p in bulk))


if __name__ == "__main__":
    main()
