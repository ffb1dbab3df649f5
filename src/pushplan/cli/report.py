"""``pushplan report``: one self-contained HTML page for a planned push."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ._common import MAX_SEED, MAX_TRIALS, parse_count, parse_numbers
from .plan import (
    SIM_SPEED_MM_S,
    START_CLEARANCE_MM,
    add_path_arguments,
    add_plan_arguments,
    exit_status,
    path_options_from_args,
    plan_from_args,
)

__all__ = ["register", "run"]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "report", help="plan a push and write one self-contained HTML report",
        description="Plan the push (as pushplan plan does) and write one HTML page with the "
                    "part and the tool, the plan and its numbers, Figs. 4, 8 and 11 for the "
                    "chosen corner (Fig. 4 also with the capture set's tiers when the plan "
                    "rests on one, read from the capture cache), the Monte Carlo results of "
                    "the simulators and the plan as JSON to download. The page needs no "
                    "network.")
    add_plan_arguments(p)
    add_path_arguments(p)
    p.set_defaults(report_path=True)
    p.add_argument("-o", "--output", metavar="FILE", default="report.html",
                   help="the HTML file to write (default report.html)")
    p.add_argument("--trials", metavar="N", default="200",
                   help=f"Monte Carlo pushes of the own simulator, 1 to {MAX_TRIALS:,} "
                        "(default 200)")
    p.add_argument("--mujoco-trials", metavar="N", default="20",
                   help=f"Monte Carlo pushes in MuJoCo where it is installed, 0 to "
                        f"{MAX_TRIALS:,} (default 20; 0: none)")
    p.add_argument("--seed", metavar="S", default="0",
                   help=f"Monte Carlo seed, 0 to {MAX_SEED} (default 0)")
    p.add_argument("--force", action="store_true", help="overwrite an existing file")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..output import check_output_path
    from ..report import report_html, write_report

    trials = parse_count("--trials", args.trials, 1, MAX_TRIALS)
    seed = parse_count("--seed", args.seed, 0, MAX_SEED)
    mujoco_trials = parse_count("--mujoco-trials", args.mujoco_trials, 0, MAX_TRIALS)

    path_options: dict[str, Any] = {}

    def check() -> None:
        check_output_path(args.output, force=args.force, field="--output")
        path_options.update(path_options_from_args(args) or {})

    spec, tool, plan = plan_from_args(args, check=check)
    if args.simulate_distance:
        from ..sim.plan_scene import simulated_push_distance

        dtrials = parse_count("--distance-trials", args.distance_trials, 1, 100_000)
        plan, _ = simulated_push_distance(plan, spec.part, trials=dtrials, speed=SIM_SPEED_MM_S)
    text = report_html(plan, spec.part, tool.tool, tool_name=tool.name, trials=trials,
                       seed=seed, mujoco_trials=mujoco_trials, path_options=path_options,
                       sim_speed=SIM_SPEED_MM_S, capture_set=_capture_set(args, spec, tool, plan))
    write_report(text, args.output, force=args.force)
    sys.stdout.write(f"{args.output}\n")
    return exit_status(plan)


def _capture_set(args: argparse.Namespace, spec: Any, tool: Any, plan: Any) -> Any:
    """The capture set the plan rests on, from the cache its planning filled (the grid and
    the clearance of ``plan_from_args``; with ``--no-cache`` computed again), else None."""
    import math

    from ..report import plan_capture_set
    from ..sim.capture import CaptureCache

    if getattr(args, "analytic", False) or plan.capture.value not in ("guaranteed",
                                                                        "simulated"):
        return None
    dx, dth = parse_numbers("--resolution", getattr(args, "resolution", "5,5"), 2, "mm,deg")
    return plan_capture_set(plan, spec.part, tool.tool, resolution=(dx, math.radians(dth)),
                            clearance=START_CLEARANCE_MM,
                            cache=CaptureCache(enabled=not getattr(args, "no_cache", False)),
                            progress=False)
