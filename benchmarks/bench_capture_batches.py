"""Capture sets: one batch per pressure model against one batch for all but the first.

``pushplan.sim.capture.capture_set`` pushes every start struck on a facet under the
family's first model, then the starts that model captures under the other models. This
script times the second part both ways on a Table I corner (the tool at γ of eq. 16, the
capture sets' placement and push distance, a 10 mm × 10° grid, one process): one batch per
model, in turn (the baseline, measured in the same run), and one batch for all of them (what
``capture_set`` does), and checks that both give the same verdicts.

Run: ``python benchmarks/bench_capture_batches.py [--row N] [--mu MU]``.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from pushplan.capture_set import first_contact, start_grid, start_poses
from pushplan.geometry import Pose
from pushplan.io import load_part_spec, load_tool
from pushplan.sim.capture import _corner_rotation, start_scene
from pushplan.sim.pressure import PRESSURE_FAMILY, pressure_family
from pushplan.sim.quasistatic import SimSettings, simulate_batch

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
ROWS = {1: "alpha60-row1", 2: "alpha60-row2", 3: "alpha60-row3", 4: "alpha90-row4",
        5: "alpha90-row5", 6: "alpha90-row6", 7: "alpha120-row7", 8: "alpha120-row8",
        9: "alpha120-row9"}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--row", type=int, default=5, choices=sorted(ROWS))
    ap.add_argument("--mu", type=float, default=0.0)
    args = ap.parse_args()
    spec = load_part_spec(EXAMPLES / "parts" / f"paper-{ROWS[args.row]}.yaml")
    part = spec.part
    tool = load_tool(EXAMPLES / "tools" / "paper-tool.yaml").tool
    _, pc, _, tool_g = _corner_rotation(part, tool, spec.corner, args.mu)
    vx, th = start_grid(pc, tool_g, (10.0, math.radians(10.0)))
    cx, tt = np.meshgrid(vx, th)
    todo = np.flatnonzero((first_contact(part, pc, tool_g, cx, tt) == 1).ravel())
    poses = start_poses(part, pc, tool_g, cx, tt, 5.0).reshape(-1, 3)
    spread = float(np.hypot(*(tool_g.m - tool_g.n)))
    template = start_scene(part, pc, tool_g, args.mu, 4.0 * (part.radius() + spread), 10.0)
    models = pressure_family(PRESSURE_FAMILY, part.outline, part.com)
    cfg = SimSettings()

    def scenes(model, idx):
        return [replace(template, pressure=model, part_pose=Pose(*map(float, poses[i])))
                for i in idx]

    t0 = time.perf_counter()
    first = simulate_batch(scenes(models[0], todo), cfg, stop_early=True)
    t_first = time.perf_counter() - t0
    alive = todo[np.asarray(first.success)]
    t0 = time.perf_counter()
    one_by_one = [np.asarray(simulate_batch(scenes(m, alive), cfg, stop_early=True).success)
                  for m in models[1:]]
    t_each = time.perf_counter() - t0
    t0 = time.perf_counter()
    merged = simulate_batch([s for m in models[1:] for s in scenes(m, alive)], cfg,
                            stop_early=True)
    t_merged = time.perf_counter() - t0
    same = np.array_equal(np.array(one_by_one),
                          np.asarray(merged.success).reshape(len(models) - 1, alive.size))
    print(f"Table I row {args.row}, mu_c {args.mu:g}: {todo.size} starts struck on a facet")
    print(f"first model ({PRESSURE_FAMILY[0]}): {todo.size} pushes in {t_first:.1f} s; "
          f"{alive.size} captured")
    print(f"the other {len(models) - 1} models, one batch each (baseline): "
          f"{len(models) - 1} x {alive.size} pushes in {t_each:.1f} s")
    print(f"the other models in one batch: {merged.success.size} pushes in {t_merged:.1f} s; "
          f"ratio to the baseline {t_merged / t_each:.2f}; same verdicts: {same}")


if __name__ == "__main__":
    main()
