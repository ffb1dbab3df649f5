"""The own quasi-static simulator against MuJoCo on the same pushes, in one run.

Table I row 5 (α = 90°, T = (39.6, 30.2) mm, γ = 14.8°), frictionless fingers, initial
poses drawn from ±3 mm, ±15° around ϑ = 50°. Prints the time per push of the own simulator
(per push and vectorised), of MuJoCo (one process), their ratios, and how far the two
engines' final orientations lie apart and from the analytic ϑ_f.

Run: ``python benchmarks/bench_engines.py [--pushes N]``.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from pushplan import Corner, Tool, analyze_stage3
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N
from pushplan.sim.corner_scene import corner_scene
from pushplan.sim.montecarlo import Uncertainty, sample_scenes
from pushplan.sim.mujoco import MujocoSettings, run_pushes
from pushplan.sim.quasistatic import simulate_batch, simulate_push

ROW5 = Corner(math.radians(TABLE_I[4].alpha_deg), (TABLE_I[4].eta_mm, TABLE_I[4].xi_mm))
TOOL5 = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M, math.radians(14.8))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--pushes", type=int, default=8)
    args = ap.parse_args()
    nominal = corner_scene(ROW5, TOOL5, math.radians(50.0), push_distance=150.0,
                           clearance=15.0, speed=10.0)
    scenes = sample_scenes(nominal, Uncertainty(3.0, 3.0, math.radians(15.0)), args.pushes, 3)
    t0 = time.perf_counter()
    own = [simulate_push(s, record=False) for s in scenes]
    t_own = (time.perf_counter() - t0) / len(scenes)
    t0 = time.perf_counter()
    simulate_batch(scenes, record=False)
    t_vec = (time.perf_counter() - t0) / len(scenes)
    t0 = time.perf_counter()
    mj = run_pushes(scenes, MujocoSettings(speed=25.0), workers=1, progress=False)
    t_mj = (time.perf_counter() - t0) / len(scenes)
    theta_f = analyze_stage3(ROW5, TOOL5).theta_f
    # Both engines report the part's world pose; the corner frame turns with it, so the
    # difference of world orientations is the difference of final ϑ.
    d = np.array([math.degrees(a.final_pose.theta - b.final_pose.theta)
                  for a, b in zip(own, mj, strict=True)])
    d = (d + 180) % 360 - 180
    print(f"{len(scenes)} pushes of Table I row 5 (analytic ϑ_f = {math.degrees(theta_f):.3f}°)")
    print(f"own simulator, per push: {1e3 * t_own:.1f} ms per push")
    print(f"own simulator, vectorised over the pushes: {1e3 * t_vec:.2f} ms per push")
    print(f"MuJoCo (25 mm/s, one process): {1e3 * t_mj:.0f} ms per push")
    print(f"ratio MuJoCo / own per push: {t_mj / t_own:.1f}x; MuJoCo / own vectorised: "
          f"{t_mj / t_vec:.0f}x")
    print(f"final orientation, own − MuJoCo: max |Δ| {np.max(np.abs(d)):.3f}°, "
          f"mean {np.mean(d):+.3f}°; success own {sum(o.success for o in own)}/{len(own)}, "
          f"MuJoCo {sum(o.success for o in mj)}/{len(mj)}")


if __name__ == "__main__":
    main()
