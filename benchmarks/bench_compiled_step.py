"""The compiled step of the quasi-static simulator against the numpy step.

Draws random cases as ``benchmarks/bench_verify.py`` does (the soundness family: convex and
non-convex parts, point and round fingers, μ_c = 0 and 0.3), plans each with
``plan_push`` and checks the first ``--plans`` ``ok`` plans with the planner's check
(``verify_plan``), once with ``SimSettings(compiled=False)`` (the numpy
step, the baseline) and once with the compiled step. Prints, measured in the same run:

* the check's time per plan with each, and their ratio, and the same per step call (one
  call advances all unfinished pushes of a plan's check by a step): the number of step
  calls may differ, since a push that escapes the fingers can take a path that rounding
  changes (a start moved by 1e-12 rad changes it in the numpy step alike), and one that
  runs off takes up to ``max_stalled_steps`` steps; the verdicts and push distances of the
  two;
* the time spent in the step's solve alone (the contacts at the start of the step, the
  geometry, the warm start and the Newton solves of the contact modes) per step call, with
  each, and their ratio;
* the compile time of the kernel on its first call in a fresh process with an empty cache,
  and its load time from the cache in a second fresh process.

Run: ``python benchmarks/bench_compiled_step.py [--plans N] [--seed S]`` (default 6 plans).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.property.test_soundness import KINDS, _plan, draw_case  # noqa: E402

from pushplan.sim import _qs_batch, _qs_kernel  # noqa: E402
from pushplan.sim.quasistatic import SimSettings  # noqa: E402
from pushplan.sim.verify import verify_plan  # noqa: E402

#: Run in a fresh process: the first compiled push (compilation or cache load) and a second.
_FIRST_CALL = """
import time
t0 = time.perf_counter()
from pushplan.sim import _qs_kernel
t1 = time.perf_counter()
from pushplan.sim.quasistatic import SimSettings, simulate_batch
from tests.sim.test_qs_kernel import _friction_round_and_wiggle
scenes = _friction_round_and_wiggle()[0][:1]
t2 = time.perf_counter()
simulate_batch(scenes, SimSettings())
t3 = time.perf_counter()
simulate_batch(scenes, SimSettings())
t4 = time.perf_counter()
print(t1 - t0, (t3 - t2) - (t4 - t3))
"""

#: The step's solve: what the timers wrap, per setting (the step's data, gathered by
#: ``_Step``, with both).
_TIMED = {False: ((_qs_batch, "_Step"), (_qs_batch, "_contacts"), (_qs_batch, "_start_guess"),
                  (_qs_batch, "_solve_modes")),
          True: ((_qs_batch, "_Step"), (_qs_kernel, "start_contacts"),
                 (_qs_kernel, "step_geometry"), (_qs_kernel, "start_guess"),
                 (_qs_kernel, "solve_modes"))}


class _Timer:
    """Wraps functions of a module, adding up their time."""

    def __init__(self) -> None:
        self.total = 0.0
        self.calls = 0

    def wrap(self, fn: Callable[..., Any], count: bool) -> Callable[..., Any]:
        def timed(*args: Any, **kwargs: Any) -> Any:
            t0 = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.total += time.perf_counter() - t0
                self.calls += count

        return timed


def _check(ok: list[tuple[Any, Any]], compiled: bool) -> tuple[float, float, int, list[Any]]:
    """The checks of the plans ``ok`` with one setting: the time per plan, the time in the
    step's solve, the number of steps, the checked plans."""
    timer = _Timer()
    names = _TIMED[compiled]
    saved = {(m, n): getattr(m, n) for m, n in names}
    for m, n in names:
        setattr(m, n, timer.wrap(saved[m, n], n in ("solve_modes", "_solve_modes")))
    settings = replace(SimSettings(), compiled=compiled)
    try:
        t0 = time.perf_counter()
        out = [verify_plan(p, part, shorten=True, settings=settings) for part, p in ok]
        t_all = time.perf_counter() - t0
    finally:
        for (m, n), fn in saved.items():
            setattr(m, n, fn)
    return t_all / len(ok), timer.total, timer.calls, out


def _fresh(env: dict[str, str]) -> tuple[float, float]:
    """Import time of the kernel's module and the extra time of the first compiled push
    (over a second one), in a fresh process."""
    out = subprocess.run([sys.executable, "-c", _FIRST_CALL], env=env, cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout.split()
    return float(out[0]), float(out[1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plans", type=int, default=6)
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args()
    import numpy as np

    # The compile time and the cached load time, each in a fresh process, with a cache
    # directory of their own.
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), str(ROOT),
                                             env.get("PYTHONPATH", "")])
        imp, compile_s = _fresh(env)
        _, load_s = _fresh(env)
    print(f"numba and the kernel's module imported in {imp:.2f} s; the kernel compiled on "
          f"its first call in {compile_s:.1f} s; loaded from the cache in a fresh process "
          f"in {load_s:.2f} s")

    rng = np.random.default_rng(args.seed)
    ok: list[tuple[Any, Any]] = []
    n = 0
    while len(ok) < args.plans:
        c = draw_case(rng, KINDS[n % len(KINDS)])
        n += 1
        if c is None:
            continue
        p = _plan(c)
        if p is not None and p.ok:
            ok.append((c[0], p))
    _check(ok[:1], True)  # compiled (or loaded from the cache) outside the timing
    t_np, s_np, calls_np, ref = _check(ok, False)
    t_nb, s_nb, calls_nb, fast = _check(ok, True)
    same = all(a.ok == b.ok for a, b in zip(ref, fast, strict=True))
    counts = sum(a.verified.succeeded != b.verified.succeeded
                 for a, b in zip(ref, fast, strict=True))
    gap = max(abs(a.push_distance - b.push_distance) for a, b in zip(ref, fast, strict=True))
    pushes = [b.verified.pushes for b in fast]
    print(f"{len(ok)} ok plans of {n} cases, checked with {min(pushes)}-{max(pushes)} pushes "
          "each (the family from 16 poses, the corner supports from the box's corners)")
    print(f"plan check per plan:  numpy step {1e3 * t_np:8.1f} ms   compiled {1e3 * t_nb:8.1f} ms"
          f"   ratio {t_np / t_nb:5.1f}x")
    print(f"plan check per step call: numpy {1e3 * t_np * len(ok) / calls_np:7.3f} ms   "
          f"compiled {1e3 * t_nb * len(ok) / calls_nb:7.3f} ms   ratio "
          f"{(t_np / calls_np) / (t_nb / calls_nb):5.1f}x")
    print(f"step's solve per step call ({calls_np} and {calls_nb} calls): numpy "
          f"{1e3 * s_np / calls_np:7.3f} ms   compiled {1e3 * s_nb / calls_nb:7.3f} ms   "
          f"ratio {(s_np / calls_np) / (s_nb / calls_nb):5.1f}x")
    print(f"step's solve, share of the check: numpy {s_np / (t_np * len(ok)):.0%}, compiled "
          f"{s_nb / (t_nb * len(ok)):.0%}")
    print(f"verdicts identical: {same}; plans whose count of pushes as planned differs: "
          f"{counts}; largest push distance difference {gap:.2e} mm")


if __name__ == "__main__":
    main()
