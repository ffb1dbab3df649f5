"""Speed, memory and accuracy of the own quasi-static simulator.

Prints, in one run:

1. the vectorised simulator against the per-push loop on the same pushes (a ratio);
2. time per push and pushes per second on one core for a large batch, and its peak memory;
3. the accuracy of the final orientation against the analytic ϑ_f (eqs. 13-15) over at
   least 1,000 frictionless pushes (all nine Table I parts and random corners, every
   pressure distribution);
4. the error of the settle distance at the default step control against fine steps;
5. a Monte Carlo of 10,000 pushes of Table I row 5 on all cores (wall time), and the
   per-push simulator and MuJoCo (``pushplan.sim.mujoco``, default settings) on samples of
   the same pushes beside it, with their times extrapolated to all 10,000.

Run: ``python benchmarks/bench_simulator.py`` (``--quick`` for a smaller run).
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import time
import tracemalloc

import numpy as np

from pushplan import Corner, Tool, analyze_stage3, best_tool_rotation
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N
from pushplan.sim.corner_scene import corner_scene, random_corner_setups
from pushplan.sim.montecarlo import Uncertainty, monte_carlo, sample_scenes
from pushplan.sim.pressure import PRESSURE_KINDS
from pushplan.sim.quasistatic import SimSettings, simulate_batch, simulate_push

ROW5 = Corner(math.radians(90.0), (39.6, 30.2))  # Table I, row 5
TOOL5 = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M, math.radians(14.8))


def _row5_scenes(n: int, seed: int, push: float = 150.0) -> list:
    nominal = corner_scene(ROW5, TOOL5, math.radians(50.0), push_distance=push,
                           clearance=15.0, speed=10.0)
    return sample_scenes(nominal, Uncertainty(3.0, 3.0, math.radians(15.0)), n, seed)


def bench_vectorised(n_loop: int, n_batch: int) -> None:
    scenes = _row5_scenes(n_loop, 1)
    t0 = time.perf_counter()
    loop = [simulate_push(s, record=False) for s in scenes]
    t_loop = time.perf_counter() - t0
    t0 = time.perf_counter()
    batch = simulate_batch(scenes, record=False)
    t_vec = time.perf_counter() - t0
    diff = max(abs(o.final_pose.theta - batch.final_pose[i, 2]) for i, o in enumerate(loop))
    print(f"[1] {n_loop} pushes: per-push loop {t_loop:.2f} s, vectorised {t_vec:.3f} s, "
          f"ratio {t_loop / t_vec:.0f}x; max |Δθ| between them {math.degrees(diff):.1e}°")
    big = _row5_scenes(n_batch, 2)
    p0 = time.process_time()
    t0 = time.perf_counter()
    out = simulate_batch(big, record=False)
    t_big = time.perf_counter() - t0
    cpu_big = time.process_time() - p0
    # Memory in a second run of the same call (tracing slows numpy down).
    tracemalloc.start()
    simulate_batch(big, record=False)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"[2] {n_batch} pushes in one call: {t_big:.2f} s wall ({cpu_big:.2f} s CPU), "
          f"{1e3 * t_big / n_batch:.2f} ms per push, {n_batch / t_big:.0f} pushes/s on one "
          f"core ({n_batch / cpu_big:.0f} per CPU second); steps per push "
          f"{out.steps.mean():.0f} (max {out.steps.max()}); peak traced memory "
          f"{peak / 2**20:.0f} MiB, max RSS {rss:.0f} MiB; per-push loop "
          f"{1e3 * t_loop / n_loop:.1f} ms per push -> {t_loop / n_loop / (t_big / n_batch):.0f}x")


def _accuracy_scenes(target: int, seed: int) -> tuple[list, list, list]:
    scenes, expected, labels = [], [], []
    for row in TABLE_I:
        corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
        base = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
        tool = base.with_rotation(best_tool_rotation(corner, base).gamma)
        s3 = analyze_stage3(corner, tool)
        lo, hi = s3.domain
        for kind in PRESSURE_KINDS:
            for f in np.linspace(0.08, 0.92, 6):
                scenes.append(corner_scene(corner, tool, lo + f * (hi - lo),
                                           push_distance=1500.0, pressure=kind,
                                           seed=len(scenes), clearance=5.0))
                expected.append(s3.theta_f)
                labels.append(f"row {row.row}")
    rng = np.random.default_rng(seed)
    while len(scenes) < target:
        for corner, tool in random_corner_setups(rng, 8):
            s3 = analyze_stage3(corner, tool)
            lo, hi = s3.domain
            for kind in PRESSURE_KINDS:
                for f in (0.15, 0.85):
                    scenes.append(corner_scene(corner, tool, lo + f * (hi - lo),
                                               push_distance=1500.0, pressure=kind,
                                               seed=len(scenes), clearance=5.0))
                    expected.append(s3.theta_f)
                    labels.append("random")
    return scenes, expected, labels


def bench_accuracy(target: int) -> None:
    scenes, expected, labels = _accuracy_scenes(target, 3)
    t0 = time.perf_counter()
    out = simulate_batch(scenes, record=False)
    el = time.perf_counter() - t0
    err = np.degrees(np.abs(out.final_pose[:, 2] - np.array(expected)))
    lab = np.array(labels)
    print(f"[3] ϑ_f accuracy over {len(scenes)} frictionless pushes ({el:.1f} s): "
          f"success {out.success.mean():.3f}; |error| max {err.max():.2e}°, "
          f"p99 {np.percentile(err, 99):.2e}°, median {np.median(err):.2e}°")
    for name in sorted(set(labels)):
        sel = lab == name
        print(f"      {name:8s} n={sel.sum():4d}  max {err[sel].max():.2e}°")


def bench_settle(n: int) -> None:
    scenes = []
    s3 = analyze_stage3(ROW5, TOOL5)
    lo, hi = s3.domain
    for kind in PRESSURE_KINDS:
        for f in np.linspace(0.1, 0.9, n):
            scenes.append(corner_scene(ROW5, TOOL5, lo + f * (hi - lo), push_distance=300.0,
                                       pressure=kind, clearance=5.0))
    fine = simulate_batch(scenes, SimSettings(max_rotation_step=math.radians(0.2),
                                              rate_change=0.02, max_step=0.02), record=False)
    dflt = simulate_batch(scenes, record=False)
    rel = np.abs(dflt.settle_distance - fine.settle_distance) / fine.settle_distance
    print(f"[4] settle distance (tolerance 0.05°) at the default steps against fine steps, "
          f"{len(scenes)} pushes: relative error median {np.nanmedian(rel):.3f}, max "
          f"{np.nanmax(rel):.3f}; steps per push {dflt.steps.mean():.0f} vs "
          f"{fine.steps.mean():.0f}")


def bench_monte_carlo(trials: int, workers: int, sample: int, mj_sample: int) -> None:
    nominal = corner_scene(ROW5, TOOL5, math.radians(50.0), push_distance=150.0,
                           clearance=15.0, speed=10.0)
    unc = Uncertainty(3.0, 3.0, math.radians(15.0))
    c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    p0 = time.process_time()
    t0 = time.perf_counter()
    r = monte_carlo(nominal, unc, trials=trials, seed=7, workers=workers, progress=False)
    wall = time.perf_counter() - t0
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (c1.ru_utime + c1.ru_stime - c0.ru_utime - c0.ru_stime) + \
        (time.process_time() - p0)
    print(f"[5] Monte Carlo of {trials} pushes (Table I row 5, ±3 mm, ±3 mm, ±15°) on "
          f"{workers} worker(s): {wall:.2f} s wall, {cpu:.1f} s CPU (= {cpu / workers:.2f} s "
          f"wall on {workers} free cores); valid {r.valid}, success "
          f"{r.success_rate:.3f}, θ_final {math.degrees(r.theta_final.mean):.4f}° "
          f"(range {math.degrees(r.theta_final.range):.2e}°), push distance median "
          f"{r.push_distance.median:.1f} / p99 {r.push_distance.p99:.1f} / max "
          f"{r.push_distance.max:.1f}, entropy reduction {r.entropy_bits:.1f} bits")
    scenes = sample_scenes(nominal, unc, trials, 7)[:sample]
    t0 = time.perf_counter()
    one = [simulate_push(s, record=False) for s in scenes]
    t_one = time.perf_counter() - t0
    th = np.array([o.final_pose.theta for o in one if o.success])
    print(f"      per-push simulator on {sample} of the same pushes: {t_one:.1f} s "
          f"(-> {t_one / sample * trials:.0f} s for all {trials} on one core); its θ_final "
          f"{math.degrees(th.mean()):.4f}°, |Δ| to the Monte Carlo mean "
          f"{math.degrees(abs(th.mean() - r.theta_final.mean)):.1e}°")
    if mj_sample:
        from pushplan.sim.mujoco import run_pushes

        t0 = time.perf_counter()
        mj = run_pushes(scenes[:mj_sample], workers=1, progress=False)
        t_mj = time.perf_counter() - t0
        tm = np.array([o.final_pose.theta for o in mj if o.success])
        print(f"      MuJoCo on {mj_sample} of the same pushes (one core): {t_mj:.1f} s "
              f"(-> {t_mj / mj_sample * trials:.0f} s for all {trials} on one core, "
              f"{t_mj / mj_sample * trials / workers:.0f} s on {workers}; "
              f"{t_mj / mj_sample * trials / wall:.0f}x the Monte Carlo's wall time); "
              f"success {len(tm)}/{mj_sample}, θ_final {math.degrees(tm.mean()):.4f}°, "
              f"|Δ| to the Monte Carlo mean "
              f"{math.degrees(abs(tm.mean() - r.theta_final.mean)):.1e}°")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sizes")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--no-mujoco", action="store_true", help="skip the MuJoCo sample")
    args = ap.parse_args()
    q = args.quick
    print(f"cores: {os.cpu_count()}, load average {os.getloadavg()[0]:.2f}")
    bench_vectorised(20 if q else 100, 500 if q else 5000)
    bench_accuracy(300 if q else 1000)
    bench_settle(4 if q else 10)
    bench_monte_carlo(1000 if q else 10000, args.workers, 10 if q else 50, 0 if args.no_mujoco
                      else 4 if q else 20)


if __name__ == "__main__":
    main()
