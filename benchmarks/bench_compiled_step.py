"""The compiled step and the compiled loop of the quasi-static simulator against the numpy
step.

Draws random cases as ``benchmarks/bench_verify.py`` does (the soundness family: convex and
non-convex parts, point and round fingers, μ_c = 0 and 0.3), plans each with
``plan_push`` and checks the first ``--plans`` ``ok`` plans with the planner's check
(``verify_plan``) three ways: with ``SimSettings(compiled=False)`` (the numpy step), with
the compiled step in the batch's own loop (``_qs_batch``, which steps all active pushes
together; the baseline) and with the compiled loop (``_qs_loop``, each push from start to
end, the default). Prints, measured in the same run:

* the check's time per plan with each, and that of its simulation alone (in
  ``simulate_batch``: the pushes' data, the loop, the outcome), and the ratios against the
  batch loop with the compiled step, over ``--repeat`` rounds (the three interleaved in
  each round; the range over the rounds, since other jobs share the cores); the time per
  step call (one call advances all unfinished pushes of a plan's check by a step) of the
  two batch loops: the number of step calls may differ, since a push that escapes the
  fingers can take a path that rounding changes (a start moved by 1e-12 rad changes it in
  the numpy step alike), and one that runs off takes up to ``max_stalled_steps`` steps;
  the verdicts and push distances of the three;
* the time spent in the step's solve alone (the contacts at the start of the step, the
  geometry, the warm start and the Newton solves of the contact modes) per step call, with
  the numpy and the compiled step, and their ratio;
* the compile time of the compiled step and of the compiled loop on their first call in a
  fresh process with an empty cache, and their load time from the cache in a second fresh
  process.

Run: ``python benchmarks/bench_compiled_step.py [--plans N] [--seed S] [--repeat R]``
(default 6 plans, 3 rounds).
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

from pushplan.sim import _qs_batch, _qs_kernel, quasistatic  # noqa: E402
from pushplan.sim.quasistatic import SimSettings  # noqa: E402
from pushplan.sim.verify import verify_plan  # noqa: E402

#: Run in a fresh process: the first compiled push (compilation or cache load) and a second,
#: in the batch loop (argument ``batch``) or the compiled loop (``loop``).
_FIRST_CALL = """
import sys, time
t0 = time.perf_counter()
from pushplan.sim import _qs_kernel
t1 = time.perf_counter()
from pushplan.sim import _qs_batch
from pushplan.sim.quasistatic import SimSettings
from tests.sim.test_qs_kernel import _friction_round_and_wiggle
scenes = _friction_round_and_wiggle()[0][:1]
loop = sys.argv[1] == "loop"
t2 = time.perf_counter()
_qs_batch._run(scenes, SimSettings(), False, True, loop=loop)
t3 = time.perf_counter()
_qs_batch._run(scenes, SimSettings(), False, True, loop=loop)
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


def _check(ok: list[tuple[Any, Any]], compiled: bool, loop: bool = False,
           ) -> tuple[float, float, float, int, list[Any]]:
    """The checks of the plans ``ok`` with one setting (``loop``: the compiled loop, else
    the batch loop): the time per plan, the simulation's time per plan (in
    ``simulate_batch``), the time in the step's solve, the number of steps (both 0 for the
    compiled loop), the checked plans."""
    timer = _Timer()
    sim = _Timer()
    names = () if loop else _TIMED[compiled]
    saved = {(m, n): getattr(m, n) for m, n in names + ((quasistatic, "_run"),)}
    for m, n in names:
        setattr(m, n, timer.wrap(saved[m, n], n in ("solve_modes", "_solve_modes")))
    quasistatic._run = sim.wrap(saved[quasistatic, "_run"], True)  # type: ignore[assignment]
    covers = _qs_batch._loop_covers
    if not loop:
        _qs_batch._loop_covers = lambda b, cfg: False  # type: ignore[assignment]
    settings = replace(SimSettings(), compiled=compiled)
    try:
        t0 = time.perf_counter()
        out = [verify_plan(p, part, shorten=True, settings=settings) for part, p in ok]
        t_all = time.perf_counter() - t0
    finally:
        for (m, n), fn in saved.items():
            setattr(m, n, fn)
        _qs_batch._loop_covers = covers  # type: ignore[assignment]
    return t_all / len(ok), sim.total / len(ok), timer.total, timer.calls, out


def _fresh(env: dict[str, str], what: str) -> tuple[float, float]:
    """Import time of the kernel's module and the extra time of the first compiled push
    (over a second one) in the batch loop or the compiled loop (``what``), in a fresh
    process."""
    out = subprocess.run([sys.executable, "-c", _FIRST_CALL, what], env=env, cwd=ROOT,
                         check=True, capture_output=True, text=True).stdout.split()
    return float(out[0]), float(out[1])


def _span(values: list[float], scale: float = 1.0, fmt: str = "8.1f") -> str:
    """The median of ``values`` × ``scale`` and their range."""
    v = sorted(x * scale for x in values)
    return f"{v[len(v) // 2]:{fmt}} ({v[0]:.{fmt[-2]}f}-{v[-1]:.{fmt[-2]}f})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plans", type=int, default=6)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    import numpy as np

    # The compile times and the cached load times, each in a fresh process, with a cache
    # directory of their own: the compiled step in the batch loop, then the compiled loop
    # (which reuses the step's kernels; compiled anew for it).
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), str(ROOT),
                                             env.get("PYTHONPATH", "")])
        imp, compile_s = _fresh(env, "batch")
        _, load_s = _fresh(env, "batch")
        _, compile_l = _fresh(env, "loop")
        _, load_l = _fresh(env, "loop")
    print(f"numba and the kernel's module imported in {imp:.2f} s; the compiled step "
          f"compiled on its first call in {compile_s:.1f} s, loaded from the cache in a fresh "
          f"process in {load_s:.2f} s; the compiled loop compiled in {compile_l:.1f} s more, "
          f"loaded from the cache in {load_l:.2f} s")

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
    _check(ok[:1], True, loop=True)
    rounds: dict[str, list[float]] = {"numpy": [], "batch": [], "loop": []}
    sims: dict[str, list[float]] = {"numpy": [], "batch": [], "loop": []}
    for _ in range(args.repeat):
        t_np, m_np, s_np, calls_np, ref = _check(ok, False)
        t_nb, m_nb, s_nb, calls_nb, fast = _check(ok, True)
        t_lp, m_lp, _, _, looped = _check(ok, True, loop=True)
        for key, v, m in (("numpy", t_np, m_np), ("batch", t_nb, m_nb), ("loop", t_lp, m_lp)):
            rounds[key].append(v)
            sims[key].append(m)
    same = all(a.ok == b.ok == c.ok for a, b, c in zip(ref, fast, looped, strict=True))
    counts = sum(a.verified.succeeded != b.verified.succeeded
                 for a, b in zip(ref, fast, strict=True))
    counts_l = sum(a.verified.succeeded != b.verified.succeeded
                   for a, b in zip(fast, looped, strict=True))
    gap = max(abs(a.push_distance - b.push_distance) for a, b in zip(ref, fast, strict=True))
    gap_l = max(abs(a.push_distance - b.push_distance) for a, b in zip(fast, looped,
                                                                        strict=True))
    pushes = [b.verified.pushes for b in fast]
    print(f"{len(ok)} ok plans of {n} cases, checked with {min(pushes)}-{max(pushes)} pushes "
          "each (the family from 16 poses, the corner supports from the box's corners)")
    for what, table in (("plan check", rounds), ("its simulation (simulate_batch)", sims)):
        ratio = {k: [b / v for b, v in zip(table["batch"], table[k], strict=True)]
                 for k in table}
        print(f"{what} per plan, ms (median and range of {args.repeat} rounds), and the "
              "speed-up against the compiled step in the batch loop:")
        for key, label in (("numpy", "numpy step, batch loop   "),
                           ("batch", "compiled step, batch loop"),
                           ("loop", "compiled loop            ")):
            print(f"  {label} {_span(table[key], 1e3)}   {_span(ratio[key], 1.0, '5.2f')}x")
    print(f"plan check per step call (last round): numpy {1e3 * t_np * len(ok) / calls_np:7.3f}"
          f" ms   compiled {1e3 * t_nb * len(ok) / calls_nb:7.3f} ms   ratio "
          f"{(t_np / calls_np) / (t_nb / calls_nb):5.1f}x")
    print(f"step's solve per step call ({calls_np} and {calls_nb} calls): numpy "
          f"{1e3 * s_np / calls_np:7.3f} ms   compiled {1e3 * s_nb / calls_nb:7.3f} ms   "
          f"ratio {(s_np / calls_np) / (s_nb / calls_nb):5.1f}x")
    print(f"step's solve, share of the check: numpy {s_np / (t_np * len(ok)):.0%}, compiled "
          f"{s_nb / (t_nb * len(ok)):.0%}")
    print(f"verdicts identical (all three): {same}; plans whose count of pushes as planned "
          f"differs: numpy/batch {counts}, batch/loop {counts_l}; largest push distance "
          f"difference: numpy/batch {gap:.2e} mm, batch/loop {gap_l:.2e} mm")


if __name__ == "__main__":
    main()
