"""The quasi-static simulator with and without ``stop_early``: time per push and agreement.

Two batches of Table I row 5 (the tool turned by its best γ, 300 mm pushes):

- the grid of 11 initial orientations (−10° … 90°) × 13 vertex places (−60 … 60 mm), a
  mix of captured and escaping starts, on a uniform support;
- a seeded grid of ``--starts`` starts (default 1,000: orientations −15° … 105°, vertex
  places −45 … 45 mm) on each of the supports ``uniform``, ``com`` and ``random`` with
  three seeds (``pushplan.sim.pressure.make_pressure``), as a capture map needs them.

For each batch it prints the wall and CPU time per push of the full-length push (the
baseline) and with ``stop_early``, their ratio (measured in the same run), the steps per
push, how the early pushes ended, and the share of pushes whose ``success`` or final
orientation (by more than 0.05°) differs between the two.

Run: ``python benchmarks/bench_early_stop.py [--starts N] [--skip-grid]``.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from pushplan import Corner, Tool
from pushplan.mechanics.symmetry import best_tool_rotation
from pushplan.sim.corner_scene import corner_scene
from pushplan.sim.pressure import make_pressure
from pushplan.sim.quasistatic import STOP_REASONS, BatchOutcome, simulate_batch
from pushplan.sim.scene import PushScene

CORNER = Corner(math.radians(90.0), (39.6, 30.2))  # Table I, row 5
TOOL = Tool((-28.5, -2.5), (29.4, -2.5))
DISTANCE = 300.0


def _tool() -> Tool:
    return TOOL.with_rotation(best_tool_rotation(CORNER, TOOL).gamma)


def grid() -> list[PushScene]:
    t = _tool()
    return [corner_scene(CORNER, t, float(th), push_distance=DISTANCE, vertex_x=float(vx),
                         clearance=5.0)
            for th in np.radians(np.arange(-10, 100, 10)) for vx in np.arange(-60, 61, 10)]


def seeded(count: int, pressure: str, seed: int) -> list[PushScene]:
    t = _tool()
    base = corner_scene(CORNER, t, 0.0, push_distance=DISTANCE, clearance=5.0)
    sp = make_pressure(pressure, base.outline, base.com, rng=np.random.default_rng(seed))
    rng = np.random.default_rng(1994)
    th0 = np.radians(rng.uniform(-15.0, 105.0, count))
    vx = rng.uniform(-45.0, 45.0, count)
    return [corner_scene(CORNER, t, float(a), push_distance=DISTANCE, vertex_x=float(x),
                         pressure=sp, clearance=5.0) for a, x in zip(th0, vx, strict=True)]


def _run(scenes: list[PushScene], early: bool) -> tuple[BatchOutcome, float, float]:
    w0, c0 = time.perf_counter(), time.process_time()
    out = simulate_batch(scenes, record=False, stop_early=early)
    return out, time.perf_counter() - w0, time.process_time() - c0


def compare(name: str, scenes: list[PushScene]) -> None:
    m = len(scenes)
    full, wf, cf = _run(scenes, False)
    fast, we, ce = _run(scenes, True)
    dth = np.abs(fast.final_pose[:, 2] - full.final_pose[:, 2])
    differs = (fast.success != full.success) | (dth > math.radians(0.05))
    ends = ", ".join(f"{STOP_REASONS[k]} {int(n)}" for k, n in
                     enumerate(np.bincount(fast.stopped, minlength=len(STOP_REASONS))) if n)
    base_ends = int(np.sum(full.stopped == 3))
    print(f"{name}: {m} pushes, {int(full.success.sum())} succeed")
    print(f"  full push : {1e3 * wf / m:8.2f} ms/push wall, {1e3 * cf / m:8.2f} ms CPU, "
          f"{full.steps.mean():6.1f} steps/push (max {full.steps.max()}; "
          f"{base_ends} at the step limit)")
    print(f"  stop_early: {1e3 * we / m:8.2f} ms/push wall, {1e3 * ce / m:8.2f} ms CPU, "
          f"{fast.steps.mean():6.1f} steps/push (max {fast.steps.max()}); {ends}")
    print(f"  ratio early/full: wall {we / wf:.3f}, CPU {ce / cf:.3f}")
    print(f"  differ in success or final orientation (> 0.05°): {int(differs.sum())} of {m} "
          f"({100 * differs.mean():.1f} %); of the successful ones the largest orientation "
          f"difference {math.degrees(float(dth[full.success].max(initial=0.0))):.2e}°")
    for i in np.flatnonzero(differs):
        print(f"    push {i}: success {bool(full.success[i])}/{bool(fast.success[i])}, "
              f"Δθ {math.degrees(float(dth[i])):.3g}°, full push ended by "
              f"{STOP_REASONS[int(full.stopped[i])]} after {full.steps[i]} steps")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=1000)
    ap.add_argument("--skip-grid", action="store_true")
    args = ap.parse_args()
    if not args.skip_grid:
        compare("grid 11 × 13, uniform", grid())
    for kind, seed in (("uniform", 0), ("com", 0), ("random", 1), ("random", 2),
                       ("random", 3)):
        label = kind if kind != "random" else f"random (seed {seed})"
        compare(f"{args.starts} seeded starts, {label}", seeded(args.starts, kind, seed))


if __name__ == "__main__":
    main()
