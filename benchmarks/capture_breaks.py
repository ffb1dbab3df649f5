"""The eqs. 2–7 starts that the simulated tier refuses, pushed again three ways.

For Table I corners (``benchmarks/capture_coverage.py``'s parts and tool, clearance 5 mm,
grid 5 mm × 5°), the script finds the starts of the analytic tier (eqs. 2–7) outside the
simulated tier S and pushes each again under every model of S's family:

* with the simulator's defaults (as S was built);
* with a short first-contact step, ``SimSettings(approach_step=0.002)`` (the default 0.01 L
  can carry a finger that strikes near a facet's far end past that end; docs/simulator.md,
  "Step size");
* in MuJoCo (``sim/mujoco.py``), on its own support and on uniform pressure.

A push counts as captured as S counts it: the corner between the fingers, at rest within
the rest window (ϑ_f ± 0.5°, with μ_c > 0 eq. 17's interval widened by 0.5°) and clear of
the facets' ends. Each line gives the supports that fail and their final ϑ (degrees).

Run: ``python benchmarks/capture_breaks.py [--cases 8:0 5:0.3 7:0.3]`` (row:μ_c).
"""

from __future__ import annotations

import argparse
import math
from dataclasses import replace

import numpy as np
from capture_coverage import TOOL, part_file  # the same folder

from pushplan.capture_set import rest_contacts_clear, start_poses
from pushplan.geometry import Pose, wrap_angle
from pushplan.io import load_part_spec, load_tool
from pushplan.sim.capture import _rest_window, capture_set
from pushplan.sim.mujoco import MujocoSettings, run_pushes
from pushplan.sim.pressure import PRESSURE_FAMILY, pressure_family
from pushplan.sim.quasistatic import SimSettings, simulate_pushes
from pushplan.sim.scene import PushScene


def judge(cs, pc, tool_g, window, outs, names) -> str:
    """The supports whose push ``cs`` would not count as captured, with their final ϑ."""
    bad = []
    for name, o in zip(names, outs, strict=True):
        vt = cs.theta_f + float(wrap_angle(o.final_pose.theta + pc.frame.theta - cs.theta_f))
        clear = bool(rest_contacts_clear(pc, tool_g, np.array([vt]), cs.rest_margin)[0])
        if not (o.success and window[0] <= vt <= window[1] and clear):
            bad.append(f"{name} ({'corner held' if o.success else 'lost'}, "
                       f"{math.degrees(vt):.2f})")
    return "; ".join(bad) or "none"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", nargs="+", default=["8:0", "5:0.3", "7:0.3"])
    args = ap.parse_args()
    tool = load_tool(TOOL).tool
    res = (5.0, math.radians(5.0))
    for case in args.cases:
        row, mu = int(case.split(":")[0]), float(case.split(":")[1])
        spec = load_part_spec(part_file(row))
        part, k = spec.part, spec.corner
        cs = capture_set(part, tool, corner=k, mu_contact=mu, resolution=res, clearance=5.0,
                         progress=False)
        idx = np.argwhere(cs.tier("analytic") & ~cs.tier("simulated"))
        vx, th = np.asarray(cs.vertex_x), np.asarray(cs.theta)
        pc, tool_g = part.corner(k, cs.finger_radius), cs.tool
        cx = np.array([vx[j] for _, j in idx])
        t0 = np.array([th[i] for i, _ in idx])
        poses = start_poses(part, pc, tool_g, cx, t0, cs.clearance)
        spread = float(np.hypot(*(tool_g.m - tool_g.n)))
        window = _rest_window(pc, tool_g, cs.theta_f, mu)

        models = pressure_family(PRESSURE_FAMILY, part.outline, part.com)
        print(f"row {row}, mu_c {mu:g}: {len(idx)} eqs. 2-7 starts outside S; theta_f "
              f"{math.degrees(cs.theta_f):.2f} deg, rest window "
              f"{math.degrees(window[0]):.2f} to {math.degrees(window[1]):.2f} deg", flush=True)
        for q in range(len(idx)):
            base = PushScene(outline=part.outline, com=part.com,
                             part_pose=Pose(*(float(v) for v in poses[q])),
                             finger_n=cs.finger_n, finger_m=cs.finger_m,
                             tool_start=Pose(0.0, 0.0, 0.0),
                             push_distance=4.0 * (part.radius() + spread),
                             finger_radius=cs.finger_radius, mu_contact=mu,
                             corner_index=pc.index, pressure=None, speed=10.0)
            scenes = [replace(base, pressure=m) for m in models]
            ctx = (cs, pc, tool_g, window)
            default = judge(*ctx, simulate_pushes(scenes, record=False), PRESSURE_FAMILY)
            short = judge(*ctx, simulate_pushes(scenes, SimSettings(approach_step=0.002),
                                          record=False), PRESSURE_FAMILY)
            mj = judge(*ctx, run_pushes([base, scenes[0]], MujocoSettings(speed=50.0),
                                  progress=False), ("own support", "uniform"))
            print(f"  C_x {cx[q]:.1f} mm, theta0 {math.degrees(t0[q]):.1f} deg: fail with the "
                  f"defaults: {default}; with the short step: {short}; in MuJoCo: {mj}",
                  flush=True)


if __name__ == "__main__":
    main()
