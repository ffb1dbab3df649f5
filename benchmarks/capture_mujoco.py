"""The simulated capture tier near its boundary, checked in MuJoCo.

For Table I corners (default rows 5 and 1, μ_c = 0), the Table I tool and the grid of
``benchmarks/capture_coverage.py`` (10 mm × 10°), the script draws starts (seeded) within
one grid cell of the simulated tier's boundary: an accepted grid start with a rejected (or
off-grid) neighbour, moved by up to half a cell in C_x and in ϑ0, kept only where the set
accepts it (``cs.region("simulated", part).contains``, the interpolation the planner uses).
Each start's :class:`~pushplan.sim.scene.PushScene` is built as
:func:`pushplan.sim.capture.capture_set` builds it (:func:`pushplan.capture_set.start_poses`,
the real outline, the corner's outline index, the tool at the origin after γ, the default
push distance 4 (ρ + finger spread)) and pushed in MuJoCo (planar support, the scene's own
support pressure unless ``--pressure`` names a model of :mod:`pushplan.sim.pressure`).

A push **escapes** when MuJoCo does not end with the corner between the fingers, and ends
**off the plan** when its final ϑ lies outside the rest window of the simulated tier (ϑ_f
to within 0.5°; with μ_c > 0 the rest interval of eq. 17 widened by 0.5°). Also counted:
rest contacts within the rest margin of a facet's end, and pushes that did not settle.

Run: ``python benchmarks/capture_mujoco.py [--rows 5 1] [--mu 0] [--starts 75] [--seed 1]
[--speed 50] [--cache DIR] [--workers 1]``. ``--starts`` is per corner and μ_c.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

import numpy as np
from capture_coverage import (  # the same folder
    ALPHA,
    compute,
    grid_options,
    part_file,
    print_head,
    setup,
)

from pushplan.capture_set import first_contact, rest_contacts_clear, start_poses
from pushplan.geometry import Pose, wrap_angle
from pushplan.io import load_part_spec
from pushplan.sim.capture import _rest_window
from pushplan.sim.mujoco import MujocoSettings, run_pushes
from pushplan.sim.pressure import pressure_family
from pushplan.sim.scene import PushScene


def boundary_cells(mask: np.ndarray) -> np.ndarray:
    """Accepted grid starts with a rejected or off-grid 4-neighbour, shape (K, 2)."""
    pad = np.pad(mask, 1, constant_values=False)
    inner = (pad[:-2, 1:-1] & pad[2:, 1:-1] & pad[1:-1, :-2] & pad[1:-1, 2:])
    return np.argwhere(mask & ~inner)


def draw_starts(cs, part, pc, count: int, rng: np.random.Generator
                ) -> tuple[np.ndarray, np.ndarray, int]:
    """``count`` starts (C_x of the real vertex, ϑ0) near the boundary that the set accepts."""
    vx, th = np.asarray(cs.vertex_x), np.asarray(cs.theta)
    dx, dth = float(vx[1] - vx[0]), float(th[1] - th[0])
    cells = boundary_cells(cs.tier("simulated"))
    region = cs.region("simulated", part)
    off = pc.frame.inverse_apply(np.asarray(pc.effective_vertex))  # C' in P
    cx_out: list[float] = []
    th_out: list[float] = []
    tries = 0
    while len(cx_out) < count and tries < 200 * count and len(cells):
        tries += 1
        i, j = cells[rng.integers(len(cells))]
        c = vx[j] + rng.uniform(-0.5, 0.5) * dx
        t = th[i] + rng.uniform(-0.5, 0.5) * dth
        c_eff = c + off[0] * math.cos(t) - off[1] * math.sin(t)
        if bool(region.contains(c_eff, t)):
            cx_out.append(c)
            th_out.append(t)
    return np.array(cx_out), np.array(th_out), tries


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rows", nargs="+", type=int, default=[5, 1])
    ap.add_argument("--mu", nargs="+", type=float, default=[0.0])
    ap.add_argument("--starts", type=int, default=75, help="starts per corner and mu_c")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--speed", type=float, default=50.0, help="MuJoCo push speed, mm/s")
    ap.add_argument("--pressure", default=None,
                    help="a pressure model name (default: the MuJoCo scene's own)")
    grid_options(ap)
    args = ap.parse_args()
    res, tool, cache = setup(args)
    settings = MujocoSettings(speed=args.speed)
    print(f"grid {args.resolution[0]:g} mm x {args.resolution[1]:g} deg; {args.starts} starts "
          f"per case, seed {args.seed}; MuJoCo planar support at {args.speed:g} mm/s; "
          f"pressure {args.pressure or 'MuJoCo default (near-uniform grid)'}; "
          f"workers {args.workers}")
    print_head("row | alpha | mu_c | theta_f | boundary cells | starts (tries) | "
               "first contact elsewhere | escaped | off the plan | rest on a facet end | "
               "unsettled | worst error (deg) | s/push")
    totals = dict(n=0, esc=0, off=0, end=0, uns=0)
    worst_all = 0.0
    wall = 0.0
    failures: list[str] = []
    for mu in args.mu:
        for row in args.rows:
            spec = load_part_spec(part_file(row))
            part, k = spec.part, spec.corner
            cs, _ = compute(part, tool, cache, corner=k, mu_contact=mu, resolution=res,
                            clearance=5.0,
                            workers=args.workers, progress=False)
            r = cs.finger_radius
            pc = part.corner(k, r)
            tool_g = cs.tool
            rng = np.random.default_rng([args.seed, row, int(round(mu * 100))])
            cx, th, tries = draw_starts(cs, part, pc, args.starts, rng)
            fc = first_contact(part, pc, tool_g, cx, th)
            poses = start_poses(part, pc, tool_g, cx, th, cs.clearance)
            spread = float(np.hypot(*(tool_g.m - tool_g.n)))
            dist = 4.0 * (part.radius() + spread)
            pressure = (pressure_family((args.pressure,), part.outline, part.com)[0]
                        if args.pressure else None)
            template = PushScene(
                outline=part.outline, com=part.com, part_pose=Pose(0.0, 0.0, 0.0),
                finger_n=cs.finger_n, finger_m=cs.finger_m, tool_start=Pose(0.0, 0.0, 0.0),
                push_distance=dist, finger_radius=r, mu_contact=mu, corner_index=pc.index,
                pressure=pressure, speed=10.0)
            scenes = [replace(template, part_pose=Pose(*(float(v) for v in p))) for p in poses]
            t0 = time.perf_counter()
            outs = run_pushes(scenes, settings, workers=args.workers, progress=False)
            dt = time.perf_counter() - t0
            wall += dt
            window = _rest_window(pc, tool_g, cs.theta_f, mu)
            vt = np.array([o.final_pose.theta for o in outs]) + pc.frame.theta
            vt = cs.theta_f + wrap_angle(vt - cs.theta_f)
            ok = np.array([o.success for o in outs])
            inside = (vt >= window[0]) & (vt <= window[1])
            clear = rest_contacts_clear(pc, tool_g, vt, cs.rest_margin)
            settled = np.array([math.isfinite(o.settle_distance) for o in outs])
            # The orientation error: from ϑ_f without friction, beyond the rest window with.
            if mu > 0:
                err = np.maximum(window[0] - vt, vt - window[1]) + math.radians(0.5)
                err = np.maximum(err, 0.0)
            else:
                err = np.abs(vt - cs.theta_f)
            worst = float(np.degrees(err[ok].max())) if ok.any() else float("nan")
            if ok.any():
                worst_all = max(worst_all, worst)
            n = len(scenes)
            esc, off = int(np.count_nonzero(~ok)), int(np.count_nonzero(ok & ~inside))
            end = int(np.count_nonzero(ok & inside & ~clear))
            uns = int(np.count_nonzero(~settled))
            for key, v in (("n", n), ("esc", esc), ("off", off), ("end", end), ("uns", uns)):
                totals[key] += v
            for q in np.flatnonzero(~ok | ~inside):
                failures.append(
                    f"row {row} mu_c {mu:g}: C_x {cx[q]:.2f} mm, theta0 "
                    f"{math.degrees(th[q]):.2f} deg -> success {bool(ok[q])}, final "
                    f"{math.degrees(vt[q]):.2f} deg (theta_f {math.degrees(cs.theta_f):.2f})")
            print(f"| {row} | {ALPHA[row]} | {mu:g} | {math.degrees(cs.theta_f):.2f} | "
                  f"{len(boundary_cells(cs.tier('simulated')))} | {n} ({tries}) | "
                  f"{int(np.count_nonzero(fc != 1))} | {esc} | {off} | {end} | {uns} | "
                  f"{worst:.3f} | {dt / max(n, 1):.2f} |", flush=True)
    print()
    print(f"{totals['n']} pushes: {totals['esc']} escaped, {totals['off']} off the plan, "
          f"{totals['end']} rest on a facet end, {totals['uns']} unsettled; worst orientation "
          f"error {worst_all:.3f} deg; MuJoCo wall {wall:.0f} s")
    for line in failures:
        print("  " + line)


if __name__ == "__main__":
    main()
