"""MuJoCo as the independent engine: accuracy, sensitivity to its settings, time per push.

Prints, for the pushes of Balorda & Bajd (1994):

1. Table I, all nine rows, frictionless round fingers (r = 0.5 mm), tool turned by γ of
   eq. (16): MuJoCo's final orientation ϑ against the analytic ϑ_f (eqs. 13–15), from a
   start on either side of ϑ_f.
2. μ_c = 0.3 on Table I row 5 from the initial orientations of Figs. 13 and 14: the spread
   of the final orientation without and with wiggling.
3. The support-model comparison: the same pushes (rows 3, 5, 7 frictionless; row 5 with
   μ_c = 0.3, without and with wiggling) with the time step, the contact stiffness, the push
   speed and the solver options changed one at a time, for the ``planar`` and the ``free``
   support models.
4. Time per push.

Run: ``python benchmarks/bench_mujoco.py [--quick] [--workers N]``. ``--quick`` skips the
sensitivity study (3). Figures are MuJoCo's own; the ratio against the own quasi-static
simulator is added where both engines run the same pushes.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

from pushplan import Corner, Tool, analyze_stage3, best_tool_rotation
from pushplan.errors import InputError
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N, TableIRow
from pushplan.sim.corner_push import corner_push, round_finger_corner, starts_around
from pushplan.sim.mujoco import MujocoSettings, build_push, run_push, run_pushes
from pushplan.sim.scene import PushScene, Wiggle

RADIUS = 0.5
WIGGLE = Wiggle(2.0, 2.0)  # 2 mm, 2 Hz at the scene's 10 mm/s: one cycle per 5 mm


def setup(row: TableIRow) -> tuple[Corner, Tool, float, tuple[float, float]]:
    """Corner, tool at the best γ, analytic ϑ_f and domain for round fingers (the facets
    moved out by the radius: the CoM moves by r / sin(α/2) along the bisector)."""
    a = math.radians(row.alpha_deg)
    corner = Corner(a, (row.eta_mm, row.xi_mm))
    tool0 = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M, finger_radius=RADIUS)
    tool = tool0.with_rotation(best_tool_rotation(corner, tool0).gamma)
    res = analyze_stage3(round_finger_corner(corner, RADIUS), tool)
    return corner, tool, res.theta_f, res.domain


def start(corner: Corner, tool: Tool, theta0: float, **kw: object) -> PushScene:
    kw = {"gap": 2.0, "speed": 10.0, **kw}  # mm: the paper's scenes
    try:
        return corner_push(corner, tool, theta0, **kw)  # type: ignore[arg-type]
    except InputError:  # an empty capture interval there: start in stage 3
        return corner_push(corner, tool, theta0, start="stage3", **kw)  # type: ignore[arg-type]


def table_i(settings: MujocoSettings, workers: int | None) -> None:
    scenes, meta = [], []
    for row in TABLE_I:
        corner, tool, theta_f, _ = setup(row)
        for th0, kind in starts_around(corner, tool, theta_f):
            scenes.append(corner_push(corner, tool, th0, push_distance=600.0, start=kind,
                                      gap=2.0, speed=10.0))
            meta.append((row, theta_f, th0, kind))
    t0 = time.perf_counter()
    outs = run_pushes(scenes, settings, workers=workers, desc="table I")
    wall = time.perf_counter() - t0
    print("\n1. Table I, frictionless, MuJoCo final ϑ against the analytic ϑ_f (degrees)")
    print(" row  alpha  gamma   theta_f  start  from       mujoco    error  settle_mm success")
    worst = 0.0
    for o, (row, theta_f, th0, kind) in zip(outs, meta, strict=True):
        err = math.degrees(o.final_pose.theta - theta_f)
        worst = max(worst, abs(err))
        g = math.degrees(best_tool_rotation(Corner(math.radians(row.alpha_deg),
                                                   (row.eta_mm, row.xi_mm)),
                                            Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)).gamma)
        print(f"  {row.row}   {row.alpha_deg:5.0f} {g:6.2f}  {math.degrees(theta_f):8.3f}"
              f" {math.degrees(th0):6.1f}  {kind:8s} {math.degrees(o.final_pose.theta):8.3f}"
              f"  {err:+7.3f}  {o.settle_distance:8.1f}  {o.success}")
    print(f"  worst |error| {worst:.3f} deg over {len(outs)} pushes ({wall:.1f} s wall)")


def wiggle_spread(settings: MujocoSettings, workers: int | None) -> None:
    corner, tool, theta_f, _ = setup(TABLE_I[4])
    plain = [start(corner, tool, math.radians(d), push_distance=300.0, mu_contact=0.3)
             for d in (20.0, 44.0, 81.0)]
    wig = [start(corner, tool, math.radians(d), push_distance=300.0, mu_contact=0.3,
                 wiggle=WIGGLE) for d in (23.0, 67.0, 87.0)]
    outs = run_pushes(plain + wig, settings, workers=workers, desc="wiggle")
    print("\n2. Table I row 5, mu_c = 0.3, starts of Figs. 13 and 14 (analytic theta_f "
          f"{math.degrees(theta_f):.3f})")
    for name, part in (("without wiggling (Fig. 13: 9 deg)", outs[:3]),
                       ("with wiggling    (Fig. 14: 0.6 deg)", outs[3:])):
        th = [math.degrees(o.final_pose.theta) for o in part]
        print(f"  {name}: finals {', '.join(f'{x:.3f}' for x in th)}; spread "
              f"{max(th) - min(th):.3f} deg")


def study_scenes() -> tuple[list[PushScene], list[tuple[str, float]]]:
    scenes, meta = [], []
    for r in (3, 5, 7):
        corner, tool, theta_f, _ = setup(TABLE_I[r - 1])
        for th0, kind in starts_around(corner, tool, theta_f):
            scenes.append(corner_push(corner, tool, th0, push_distance=600.0, start=kind,
                                      gap=2.0, speed=10.0))
            meta.append(("frictionless", theta_f))
    corner, tool, theta_f, _ = setup(TABLE_I[4])
    for d in (-30.0, 30.0):
        scenes.append(start(corner, tool, theta_f + math.radians(d), push_distance=300.0,
                            mu_contact=0.3))
        meta.append(("mu", theta_f))
    for d in (-30.0, 30.0):
        scenes.append(start(corner, tool, theta_f + math.radians(d), push_distance=300.0,
                            mu_contact=0.3, wiggle=WIGGLE))
        meta.append(("wiggle", theta_f))
    return scenes, meta


def sensitivity(workers: int | None) -> None:
    scenes, meta = study_scenes()
    print("\n3. Sensitivity (degrees): frictionless = max |theta - theta_f| over rows 3, 5, 7;"
          "\n   mu/wiggle = final theta of row 5 from theta_f -30 and +30 deg, mu_c = 0.3")
    print(f"  {'support':8s} {'change':18s} {'frictionless':>12s} {'mu: -30':>9s}"
          f" {'mu: +30':>9s} {'wig: -30':>9s} {'wig: +30':>9s} {'s/push':>7s}")
    for support in ("planar", "free"):
        base = MujocoSettings(support=support, speed=100.0)
        dt0 = [float(build_push(sc, base).model.opt.timestep) for sc in scenes]
        changes: list[tuple[str, MujocoSettings | list[MujocoSettings]]] = [
            ("defaults", base),
            ("timestep / 2", [replace(base, timestep=d / 2) for d in dt0]),
            ("timestep x 2", [replace(base, timestep=d * 2) for d in dt0]),
            ("timeconst 2 ms", replace(base, contact_timeconst=0.002)),
            ("timeconst 8 ms", replace(base, contact_timeconst=0.008)),
            ("timeconst 16 ms", replace(base, contact_timeconst=0.016)),
            ("speed 200 mm/s", replace(base, speed=200.0)),
            ("speed 50 mm/s", replace(base, speed=50.0)),
            ("speed 25 mm/s", replace(base, speed=25.0)),
            ("noslip 0", replace(base, noslip_iterations=0)),
            ("impratio 1", replace(base, impratio=1.0)),
            ("pyramidal cone", replace(base, cone="pyramidal")),
        ]
        for name, st in changes:
            t0 = time.perf_counter()
            outs = run_pushes(scenes, st, workers=workers, desc=f"{support} {name}")
            per = (time.perf_counter() - t0) / len(scenes) * (workers or 1)
            fl = max(abs(math.degrees(o.final_pose.theta - f))
                     for o, (k, f) in zip(outs, meta, strict=True) if k == "frictionless")
            mu = [math.degrees(o.final_pose.theta)
                  for o, (k, _) in zip(outs, meta, strict=True) if k == "mu"]
            wg = [math.degrees(o.final_pose.theta)
                  for o, (k, _) in zip(outs, meta, strict=True) if k == "wiggle"]
            print(f"  {support:8s} {name:18s} {fl:12.3f} {mu[0]:9.3f} {mu[1]:9.3f}"
                  f" {wg[0]:9.3f} {wg[1]:9.3f} {per:7.2f}", flush=True)


def timing() -> None:
    corner, tool, theta_f, _ = setup(TABLE_I[4])
    print("\n4. Time per push (one core, row 5, 300 mm push, planar support)")
    for speed, mu, wig in ((10.0, 0.0, None), (50.0, 0.0, None), (50.0, 0.3, None),
                           (50.0, 0.3, WIGGLE)):
        sc = start(corner, tool, theta_f + math.radians(20), push_distance=300.0,
                   mu_contact=mu, wiggle=wig)
        st = MujocoSettings(speed=speed)
        push = build_push(sc, st)
        steps = int(math.ceil(push.duration / float(push.model.opt.timestep)))
        t0 = time.perf_counter()
        run_push(sc, st)
        el = time.perf_counter() - t0
        print(f"  speed {speed:5.1f} mm/s mu_c {mu:.1f} wiggle {'yes' if wig else 'no ':3s}:"
              f" {el:6.2f} s per push, {steps} steps, {el / steps * 1e6:5.1f} us per step")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="skip the sensitivity study")
    ap.add_argument("--workers", type=int, default=None, help="worker processes")
    args = ap.parse_args()
    import mujoco

    print(f"MuJoCo {mujoco.__version__}")
    fast = MujocoSettings(speed=100.0)
    table_i(fast, args.workers)
    wiggle_spread(MujocoSettings(speed=50.0), args.workers)
    if not args.quick:
        sensitivity(args.workers)
    timing()


if __name__ == "__main__":
    main()
