"""``pushplan simulate`` (own quasi-static simulator) and ``pushplan validate`` (MuJoCo).

Both plan the push as ``pushplan plan`` does, draw ``--trials`` initial poses from the
uncertainty set and push each along the plan; the work is done by
:func:`pushplan.sim.montecarlo.monte_carlo` and :func:`pushplan.sim.mujoco.run_pushes`.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from ..planning import final_orientation
from ..sim.montecarlo import DEFAULT_PRESSURE
from ._common import MAX_SEED, MAX_TRIALS, emit, fmt, parse_count
from .plan import (
    SIM_SPEED_MM_S,
    add_plan_arguments,
    exit_status,
    plan_from_args,
    wiggle_from_args,
)

__all__ = ["register"]


def _common(p: argparse.ArgumentParser) -> None:
    add_plan_arguments(p)
    p.add_argument("--trials", metavar="N", default="200",
                   help=f"pushes, 1 to {MAX_TRIALS:,} (default 200)")
    p.add_argument("--wiggle", action="store_true",
                   help="wiggle the fingers vertically (2 mm at 1 Hz, §II-C)")
    p.add_argument("--seed", metavar="S", default="0",
                   help=f"random seed, 0 to {MAX_SEED} (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("-o", "--output", metavar="FILE", help="write the output to FILE")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")


def register(sub: Any) -> None:
    p = sub.add_parser("simulate", help="Monte Carlo of the planned push (own simulator)",
                       description="Plan the push, draw initial poses in the uncertainty set "
                                   "and push each with the quasi-static simulator.")
    _common(p)
    p.add_argument("--pressure", choices=("uniform", "com", "random"),
                   default=DEFAULT_PRESSURE,
                   help=f"support pressure distribution (default {DEFAULT_PRESSURE}: one "
                        "drawn per push, as the report does)")
    p.set_defaults(func=run_simulate)
    q = sub.add_parser("validate", help="the same Monte Carlo in MuJoCo beside the own simulator",
                       description="Plan the push and run the same initial poses in the own "
                                   "simulator and in MuJoCo; print both beside the prediction.")
    _common(q)
    q.add_argument("--engine", choices=("mujoco",), default="mujoco",
                   help="the independent engine (default mujoco)")
    q.set_defaults(func=run_validate)


def _setup(args: argparse.Namespace) -> tuple[Any, Any, Any, Any, int, int]:
    from ..sim.plan_scene import scene_from_plan

    trials = parse_count("--trials", args.trials, 1, MAX_TRIALS)
    seed = parse_count("--seed", args.seed, 0, MAX_SEED)
    spec, tool, plan = plan_from_args(args)
    wiggle = wiggle_from_args(args)
    scene = scene_from_plan(plan, spec.part, wiggle=wiggle, speed=SIM_SPEED_MM_S)
    return spec, tool, plan, scene, trials, seed


def _spread_deg(s: Any) -> dict[str, float]:
    return {"mean": math.degrees(s.mean), "min": math.degrees(s.min),
            "max": math.degrees(s.max)}


def mc_json(r: Any) -> dict[str, Any]:
    """A Monte Carlo result in mm and degrees."""
    return {
        "trials": r.trials,
        "success_rate": r.success_rate,
        "settled_rate": r.settled_rate,
        "theta_final_deg": _spread_deg(r.theta_final),
        "x_final_mm": {"mean": r.x_final.mean, "min": r.x_final.min, "max": r.x_final.max},
        "y_final_mm": {"mean": r.y_final.mean, "min": r.y_final.min, "max": r.y_final.max},
        "push_distance_mm": {"median": r.push_distance.median, "p99": r.push_distance.p99,
                             "max": r.push_distance.max},
        "entropy_bits": r.entropy_bits,
    }


def run_simulate(args: argparse.Namespace) -> int:
    from ..sim.montecarlo import RESOLUTION_MM, monte_carlo

    spec, _, plan, scene, trials, seed = _setup(args)
    part = spec.part
    r = monte_carlo(scene, plan.uncertainty, trials=trials, seed=seed, pressure=args.pressure,
                    resolution=RESOLUTION_MM, progress=False if args.json else None)
    data = mc_json(r)
    data["predicted_theta_deg"] = math.degrees(plan.final_pose.theta)
    fo = final_orientation(plan, part, wiggle=bool(args.wiggle))
    data["final_orientation"] = fo.to_json()
    data["pressure"] = args.pressure
    data["wiggle"] = bool(args.wiggle)
    data.update(_plan_status(plan))
    t = data["theta_final_deg"]
    d = data["push_distance_mm"]
    table = (f"plan status            {_status_line(plan)}\n"
             f"trials                 {trials}\n"
             f"success rate           {fmt(r.success_rate)}\n"
             f"part ends at           {fo.describe()} (predicted)\n"
             f"simulated              {r.describe()}\n"
             f"final orientation      mean {fmt(t['mean'])}, min {fmt(t['min'])}, "
             f"max {fmt(t['max'])} deg (spread {fmt(t['max'] - t['min'])})\n"
             f"push distance needed   median {fmt(d['median'], 1)}, p99 {fmt(d['p99'], 1)}, "
             f"max {fmt(d['max'], 1)} mm (planned {fmt(plan.push_distance, 1)}"
             + (f"; '-': {100 * (1 - r.settled_rate):.1f} % of the pushes had not settled "
                "within it)\n" if r.settled_rate < 1 else ")\n")
             + f"part entropy removed   {fmt(r.entropy_bits, 1)} bits\n")
    emit(args, data, table)
    return exit_status(plan)


def _plan_status(plan: Any) -> dict[str, Any]:
    """The status of the plan that was simulated, for the JSON output."""
    return {"plan_status": plan.status.value, "plan_warnings": list(plan.warnings)}


def _status_line(plan: Any) -> str:
    if plan.ok:
        return "ok"
    return (f"{plan.status.value}: the planner does not promise this push (simulated all "
            "the same; exit status 1)")


def run_validate(args: argparse.Namespace) -> int:
    import numpy as np

    from ..sim.montecarlo import RESOLUTION_MM, monte_carlo, sample_scenes
    from ..sim.mujoco import MujocoSettings, run_pushes

    spec, _, plan, scene, trials, seed = _setup(args)
    own = monte_carlo(scene, plan.uncertainty, trials=trials, seed=seed,
                      pressure=DEFAULT_PRESSURE, resolution=RESOLUTION_MM,
                      progress=False if args.json else None)
    scenes = sample_scenes(scene, own.uncertainty, trials, seed)
    outs = run_pushes(scenes, MujocoSettings(speed=25.0),
                      progress=False if args.json else None)
    ok = [o for o in outs if o.success]
    th = np.array([o.final_pose.theta for o in ok])
    if th.size:
        ref = float(np.angle(np.mean(np.exp(1j * th))))
        th = ref + (th - ref + math.pi) % (2 * math.pi) - math.pi
    mj: dict[str, Any] = {
        "trials": trials,
        "success_rate": len(ok) / trials,
        "theta_final_deg": ({"mean": math.degrees(float(th.mean())),
                             "min": math.degrees(float(th.min())),
                             "max": math.degrees(float(th.max()))} if th.size else
                            {"mean": math.nan, "min": math.nan, "max": math.nan}),
        "push_distance_mm": {"max": max((o.settle_distance for o in ok), default=math.nan)},
    }
    fo = final_orientation(plan, spec.part, wiggle=bool(args.wiggle))
    data: dict[str, Any] = {"predicted_theta_deg": math.degrees(plan.final_pose.theta),
            "theta_f_deg": math.degrees(plan.theta_f), "final_orientation": fo.to_json(),
            "quasistatic": mc_json(own), "mujoco": mj, **_plan_status(plan)}
    q: dict[str, Any] = data["quasistatic"]
    m = mj
    rows = [("", "analytic", "quasistatic", "mujoco"),
            ("mean final ϑ [deg]", fmt(data["predicted_theta_deg"]),
             fmt(q["theta_final_deg"]["mean"]), fmt(m["theta_final_deg"]["mean"])),
            ("spread [deg]", "-",
             fmt(q["theta_final_deg"]["max"] - q["theta_final_deg"]["min"]),
             fmt(m["theta_final_deg"]["max"] - m["theta_final_deg"]["min"])),
            ("success rate", "-", fmt(q["success_rate"]), fmt(m["success_rate"])),
            ("push distance max [mm]", fmt(plan.push_distance, 1),
             fmt(q["push_distance_mm"]["max"], 1), fmt(m["push_distance_mm"]["max"], 1))]
    table = (f"plan status             {_status_line(plan)}\n"
             f"part ends at            {fo.describe()} (predicted)\n")
    table += "".join(f"{a:<24}{b:>12}{c:>14}{d:>12}\n" for a, b, c, d in rows)
    emit(args, data, table)
    return exit_status(plan)
