"""Simulate the nine Table I parts: frictionless, with μ_c = 0.3, and wiggling.

Prints the Markdown tables of ``docs/simulator.md`` ("The nine Table I parts"). Each part
is the convex quadrilateral of :func:`pushplan.sim.corner_scene.corner_polygon` around its
corner, pushed by the Table I tool turned by the best γ of eq. (16), from initial
orientations spread over the stage-3 domain.

Run: ``python examples/simulate_table1.py``.
"""

from __future__ import annotations

import math

import numpy as np

from pushplan import Corner, Tool, analyze_stage3, best_tool_rotation, friction_ambiguity
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N
from pushplan.sim import PRESSURE_KINDS, Wiggle, corner_scene, simulate_batch

MU = 0.3
WIGGLE = Wiggle(amplitude=2.0, frequency=1.0)  # at 10 mm/s: 1.26 × the speed
SPEED = 10.0  # mm/s
CLEARANCE = 5.0  # mm, the gap in front of the fingers at the start


def main() -> None:
    parts = []
    for row in TABLE_I:
        corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
        base = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
        tool = base.with_rotation(best_tool_rotation(corner, base).gamma)
        parts.append((row, corner, tool, analyze_stage3(corner, tool)))

    print("Frictionless fingers: |simulated − analytic ϑ_f| (largest over 6 starts per "
          "pressure) and the median settle distance per pressure kind\n")
    print("| row | α | T (mm) | γ | ϑ_f | max error | " +
          " | ".join(f"settle {k} (mm)" for k in PRESSURE_KINDS) + " |")
    print("| --- " * (6 + len(PRESSURE_KINDS)) + "|")
    for row, corner, tool, s3 in parts:
        lo, hi = s3.domain
        scenes, kinds = [], []
        for kind in PRESSURE_KINDS:
            for f in np.linspace(0.1, 0.9, 6):
                scenes.append(corner_scene(corner, tool, lo + f * (hi - lo),
                                           push_distance=1500.0, pressure=kind,
                                           seed=len(scenes), clearance=CLEARANCE))
                kinds.append(kind)
        out = simulate_batch(scenes, record=False)
        err = np.degrees(np.abs(out.final_pose[:, 2] - s3.theta_f))
        k = np.array(kinds)
        settle = [np.nanmedian(out.settle_distance[k == kind]) for kind in PRESSURE_KINDS]
        ok = "" if out.success.all() else f" ({(~out.success).sum()} failed)"
        print(f"| {row.row} | {row.alpha_deg:.0f}° | ({row.eta_mm}, {row.xi_mm}) | "
              f"{math.degrees(tool.rotation):.2f}° | {math.degrees(s3.theta_f):.3f}° | "
              f"{err.max():.1e}°{ok} | " + " | ".join(f"{d:.0f}" for d in settle) + " |")

    print(f"\nμ_c = {MU}: the rest interval of eq. (17) and the final orientations from 12 "
          "starts across the domain (uniform pressure); with wiggling "
          f"(amplitude {WIGGLE.amplitude:g} mm, {WIGGLE.frequency:g} Hz at 10 mm/s) from 6 "
          "starts\n")
    print("| row | interval | width | final min – max, no wiggle | spread | all inside | "
          "spread with wiggle | mean − ϑ_f | settle with wiggle (mm) |")
    print("| --- " * 9 + "|")
    for row, corner, tool, s3 in parts:
        amb = friction_ambiguity(corner, tool, MU)
        lo, hi = s3.domain
        starts = lo + np.linspace(0.04, 0.96, 12) * (hi - lo)
        still = simulate_batch([corner_scene(corner, tool, float(t), push_distance=600.0,
                                             mu_contact=MU, clearance=CLEARANCE)
                                for t in starts], record=False)
        th = still.final_pose[:, 2]
        inside = bool(np.all(amb.contains(th, tol=1e-9)))
        wstarts = lo + np.linspace(0.1, 0.9, 6) * (hi - lo)
        wig = simulate_batch([corner_scene(corner, tool, float(t), push_distance=600.0,
                                           mu_contact=MU, wiggle=WIGGLE, clearance=CLEARANCE,
                                           speed=SPEED)
                              for t in wstarts], record=False)
        tw = wig.final_pose[:, 2]
        a0, a1 = (math.degrees(v) for v in amb.interval)
        print(f"| {row.row} | {a0:.2f}° – {a1:.2f}° | {math.degrees(amb.width):.1f}° | "
              f"{math.degrees(th.min()):.2f}° – {math.degrees(th.max()):.2f}° | "
              f"{math.degrees(np.ptp(th)):.1f}° | {'yes' if inside else 'NO'} | "
              f"{math.degrees(np.ptp(tw)):.3f}° | "
              f"{math.degrees(tw.mean() - s3.theta_f):+.3f}° | "
              f"{np.nanmedian(wig.settle_distance):.0f} |")


if __name__ == "__main__":
    main()
