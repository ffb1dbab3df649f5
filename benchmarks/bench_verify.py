"""The cost of checking a plan in the simulator, against the cost of making it.

Draws random cases of the soundness family (``tests/property/test_soundness.py``: convex
and non-convex parts, point and round fingers, μ_c = 0 and 0.3), plans each with
``plan_push`` (the paper's region, eqs. 2–7) and checks every ``ok`` plan with the
planner's check (``sim.verify``: the box's 8 corners and 8 poses inside it under six
pressure models, the box's corners on the corner supports, and for a ``may-fail`` plan
every pose on the disc ladder). Prints, measured in the same run:

* the pushes per check;
* planning time per case, and checking time per ``ok`` plan, one plan at a time
  (``verify_plan``, as ``pushplan plan`` checks) and through ``verify_plans``, with their
  ratios to the planning time. Each is the best of ``--rounds`` rounds, the rounds of the
  three interleaved, after one check that loads the compiled simulator (its cost is
  printed apart: a process pays it once);
* where a check's time goes (the supports, the simulation, the rest), in one more round;
* the share of cases planned ``ok`` before the check and after it, and each ``ok`` plan's
  verdict.

The soundness issue's budget is 100 ms per check on the 2-core machine; it was set when
``plan_push`` took 10–12 ms a case there, so on a noisy machine read the ratio: about 9×.

With ``--numpy`` the check uses the numpy step of the simulator (``SimSettings(compiled=
False)``) instead of the compiled one.

Run: ``python benchmarks/bench_verify.py [--cases N] [--seed S] [--rounds R] [--numpy]``
(default 40 cases, 3 rounds).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tests.property.test_soundness import _plan, draw_cases  # noqa: E402

from pushplan.sim import verify as verify_module  # noqa: E402
from pushplan.sim.quasistatic import SimSettings  # noqa: E402
from pushplan.sim.verify import verify_plan, verify_plans  # noqa: E402


def _timed(fn: Callable[[], Any]) -> tuple[float, Any]:
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def _breakdown(ok: list[tuple[Any, Any]], settings: SimSettings) -> dict[str, float]:
    """Seconds per plan in the supports, the simulation and the whole check."""
    spent = {"supports": 0.0, "simulation": 0.0}
    wrapped = {"pressure_family": "supports", "hull_tripods": "supports",
               "simulate_parallel": "simulation"}
    saved = {name: getattr(verify_module, name) for name in wrapped}

    def wrap(name: str) -> Callable[..., Any]:
        fn = saved[name]

        def inner(*a: Any, **k: Any) -> Any:
            dt, out = _timed(lambda: fn(*a, **k))
            spent[wrapped[name]] += dt
            return out
        return inner

    try:
        for name in wrapped:
            setattr(verify_module, name, wrap(name))
        total, _ = _timed(lambda: [verify_plan(p, part, shorten=True, settings=settings)
                                   for part, p in ok])
    finally:
        for name, fn in saved.items():
            setattr(verify_module, name, fn)
    spent["total"] = total
    return {k: v / len(ok) for k, v in spent.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--numpy", action="store_true", help="the numpy step, not the compiled")
    args = ap.parse_args()
    settings = SimSettings(compiled=not args.numpy)
    import numpy as np

    cases = draw_cases(np.random.default_rng(args.seed), args.cases)
    t_first, plans = _timed(lambda: [_plan(c) for c in cases])
    ok = [(c[0], p) for c, p in zip(cases, plans, strict=True) if p is not None and p.ok]
    if not ok:
        print("no ok plan among the cases; draw more (--cases)")
        return
    part0, plan0 = ok[0]
    t_load, _ = _timed(lambda: verify_plan(plan0, part0, shorten=True, settings=settings))
    t_plan = t_one = t_bulk = float("inf")
    one: list[Any] = []
    bulk: list[Any] = []
    for _ in range(max(args.rounds, 1)):
        dt, _ = _timed(lambda: [_plan(c) for c in cases])
        t_plan = min(t_plan, dt / len(cases))
        dt, one = _timed(lambda: [verify_plan(p, part, shorten=True, settings=settings)
                                  for part, p in ok])
        t_one = min(t_one, dt / len(ok))
        dt, bulk = _timed(lambda: verify_plans([p for _, p in ok], [part for part, _ in ok],
                                               shorten=True, settings=settings))
        t_bulk = min(t_bulk, dt / len(ok))
    parts = _breakdown(ok, settings)
    same = all(a.ok == b.ok for a, b in zip(one, bulk, strict=True))
    gap = max(abs(a.push_distance - b.push_distance) for a, b in zip(one, bulk, strict=True))
    kept = sum(p.ok for p in bulk)
    pushes = [p.verified.pushes for p in one]
    print(f"cases: {len(cases)}; ok before the check: {len(ok)} ({len(ok) / len(cases):.0%}); "
          f"after: {kept} ({kept / len(cases):.0%}; the check kept {kept / len(ok):.0%})")
    print(f"pushes per check: {min(pushes)}–{max(pushes)} (mean {np.mean(pushes):.0f})")
    print(f"best of {args.rounds} rounds, per case or plan:     ms    ratio")
    print(f"plan_push per case:              {1e3 * t_plan:8.1f}   1.00")
    print(f"verify_plan per ok plan:         {1e3 * t_one:8.1f}   {t_one / t_plan:5.1f}x "
          "(budget 100 ms)")
    print(f"verify_plans per ok plan:        {1e3 * t_bulk:8.1f}   {t_bulk / t_plan:5.1f}x")
    print(f"first check in the process:      {1e3 * t_load:8.1f}   (loads the compiled "
          f"simulator; the first plan_push round took {1e3 * t_first / len(cases):.1f} ms "
          "a case)")
    rest = parts["total"] - parts["supports"] - parts["simulation"]
    print(f"one more round of verify_plan: {1e3 * parts['total']:.1f} ms a plan = supports "
          f"{1e3 * parts['supports']:.1f} + simulation {1e3 * parts['simulation']:.1f} + "
          f"scenes and judging {1e3 * rest:.1f}")
    print(f"one at a time and verify_plans: verdicts identical: {same}; largest push distance "
          f"difference {gap:.2e} mm")
    step = "numpy" if args.numpy else "compiled"
    print(f"{step} step; verdicts of the ok plans (1 kept): "
          + "".join("1" if p.ok else "0" for p in bulk))


if __name__ == "__main__":
    main()
