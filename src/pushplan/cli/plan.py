"""``pushplan plan``: plan a push of a part file under pose uncertainty (stage 2, Fig. 4)."""

from __future__ import annotations

import argparse
import math
import sys
from collections import Counter
from pathlib import Path
from typing import Any

from ..errors import FileFormatError, InputError
from ..mechanics.stage2 import check_friction
from ..output import check_output_path
from ..planning import (
    FinalOrientation,
    PushPlan,
    final_orientation,
    plan_push,
    plan_to_json,
)
from ._common import emit, fmt, parse_count, parse_number, parse_numbers

__all__ = ["register", "run", "add_plan_arguments", "add_path_arguments", "plan_from_args",
           "path_options_from_args", "wiggle_from_args",
           "exit_status", "START_CLEARANCE_MM", "SIM_SPEED_MM_S"]

#: The fingers' start clearance behind the uncertainty set, mm (the library's default is
#: relative to the part's size; the command line keeps its documented 5 mm).
START_CLEARANCE_MM = 5.0
#: The simulated pushes' tool speed, mm/s (the library's default is relative to the part's
#: size; the command line keeps 10 mm/s, the path's default ``--speed-mm-s``).
SIM_SPEED_MM_S = 10.0


def add_plan_arguments(p: argparse.ArgumentParser) -> None:
    """The part, tool, pose, uncertainty and plan options (shared with ``pushplan report``)."""
    p.add_argument("part", metavar="PART", help="part file (YAML or JSON)")
    p.add_argument("--tool", required=True, metavar="TOOL", help="tool file (YAML or JSON)")
    p.add_argument("--pose", required=True, metavar="X,Y,THETA_DEG",
                   help="nominal pose of the part's frame in the world: mm, mm, degrees")
    p.add_argument("--uncertainty", required=True, metavar="EX,EY,ETHETA_DEG",
                   help="half-widths of the pose uncertainty: mm, mm, degrees")
    p.add_argument("--mu-contact", metavar="MU",
                   help="finger friction μ_c (default: the tool file's, else 0)")
    p.add_argument("--target-deg", metavar="OMEGA",
                   help="required final orientation ω of the part's frame in the world, "
                        "degrees (default: the planner chooses ψ)")
    p.add_argument("--corner", metavar="K",
                   help="push only vertex K (0-based, as in the part file)")
    p.add_argument("--analytic", action="store_true",
                   help="plan in the paper's stage-2 region only (eqs. 2-7): no capture sets, "
                        "no simulation; the push distance is the bound")
    p.add_argument("--capture-sets", action="store_true",
                   help="plan in the capture sets even where the paper's region holds the "
                        "set and its check passes (the largest tolerated uncertainty; "
                        "minutes of simulation on a first run)")
    p.add_argument("--resolution", metavar="MM,DEG", default="5,5",
                   help="grid spacing of the capture sets: mm, degrees (default 5,5)")
    p.add_argument("--no-cache", action="store_true",
                   help="plan and compute the capture sets again even when stored ones "
                        "exist (a repeated plan is read back, its check included)")
    p.add_argument("--no-verify", action="store_true",
                   help="skip the check of the plan in the simulator")


def add_path_arguments(p: argparse.ArgumentParser) -> None:
    """The robot path's and the push distance's options (shared with ``pushplan report``)."""
    p.add_argument("--speed-mm-s", metavar="V", default="10",
                   help="push speed for the path's times, mm/s (default 10)")
    p.add_argument("--clearance-mm", metavar="C",
                   help="the path's approach, retreat and pre-grasp clearance, and the least "
                        "distance of the fingers from the part off the push, mm (default: a "
                        "tenth of the part's size)")
    p.add_argument("--part-height-mm", metavar="H",
                   help="the part's height above the support, mm (default: a quarter of its "
                        "size, stated in the path as assumed)")
    p.add_argument("--push-height-mm", metavar="Z",
                   help="the finger tips' height during the push, mm (default: the wiggle "
                        "amplitude, else 0)")
    p.add_argument("--approach-height-mm", metavar="Z",
                   help="the height from which the tool comes down at the approach and the "
                        "pre-grasp, mm (default: part height + clearance)")
    p.add_argument("--transit-height-mm", metavar="Z",
                   help="the height of the moves between the push and the grasp, where the "
                        "tool turns, mm (default: part height + 2 clearance)")
    p.add_argument("--workspace-mm", metavar="X0,X1,Y0,Y1,Z0,Z1",
                   help="the robot's workspace: every finger of the path must stay inside")
    p.add_argument("--wiggle-amplitude-mm", metavar="A",
                   help="wiggle the fingers vertically during the push (with "
                        "--wiggle-frequency-hz): the path's height profile")
    p.add_argument("--wiggle-frequency-hz", metavar="F", help="wiggle frequency, Hz")
    p.add_argument("--simulate-distance", action="store_true",
                   help="take the push distance from simulation: the worst settle distance "
                        "over --distance-trials pushes from the uncertainty set, plus 10 %% "
                        "and a tenth of the part's radius")
    p.add_argument("--distance-trials", metavar="N", default="200",
                   help="pushes for --simulate-distance (default 200)")


def register(sub: Any) -> None:
    p = sub.add_parser(
        "plan", help="plan a push for a part file under pose uncertainty",
        description="Choose the corner, the tool rotation γ (eq. 16), the push direction ψ and "
                    "the tool's start so that the whole pose uncertainty lies inside the "
                    "stage-2 capture region (eqs. 2-7, Fig. 4). mm and degrees.")
    add_plan_arguments(p)
    add_path_arguments(p)
    p.add_argument("--plot", metavar="DIR",
                   help="draw Fig. 4, the world-frame push and Fig. 8 into DIR")
    p.add_argument("--path", metavar="FILE.json|FILE.csv",
                   help="write the robot's path (waypoints in the world, the grasp) to FILE; "
                        "only for an ok plan")
    p.add_argument("--force-path", action="store_true",
                   help="write --path even for a no-plan (its header carries the status "
                        "and the warnings)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("-o", "--output", metavar="FILE", help="write the output to FILE")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(func=run)


#: The corners the text report lists (best first); the rest are counted by status.
CORNER_ROWS = 20


def _table(plan: PushPlan, orientation: str, d: dict[str, Any]) -> str:
    """The text report of ``plan`` from its JSON ``d`` (:func:`plan_to_json`)."""
    fp = d["final_pose"]
    tol = d["tolerated_uncertainty"]
    rows = [
        ("status", d["status"] + ("" if plan.ok else "  (the uncertainty set does not fit)")),
        ("part", d["part"]),
        ("corner", f"{d['corner_index']} (α = {fmt(d['alpha_deg'], 1)} deg)"),
        ("tool rotation γ", f"{fmt(d['gamma_deg'])} deg"),
        ("push direction ψ", f"{fmt(d['push_direction_deg'])} deg"),
        ("tool start", f"({fmt(d['tool_start_mm'][0])}, {fmt(d['tool_start_mm'][1])}) mm"),
        ("tool end", f"({fmt(d['tool_end_mm'][0])}, {fmt(d['tool_end_mm'][1])}) mm"),
        ("push distance", f"{fmt(d['push_distance_mm'] or math.inf, 1)} mm "
                          f"({_distance_source(plan)})"),
        ("final orientation ϑ_f", f"{fmt(d['theta_f_deg'])} deg"),
        ("final pose", f"({fmt(fp['x_mm'])}, {fmt(fp['y_mm'])}) mm, "
                       f"{fmt(fp['theta_deg'])} deg"),
        ("part ends at", orientation),
        ("lateral margin", f"{fmt(d['margin'] if d['margin'] is not None else math.nan)} mm"),
        ("uncertainty scale", f"{fmt(plan.scale, 2)} (tolerates ±{fmt(tol['x_mm'], 2)} mm, "
                              f"±{fmt(tol['y_mm'], 2)} mm, ±{fmt(tol['theta_deg'], 2)} deg)"),
        ("capture", _capture_line(plan)),
        ("verified", _verified_line(plan)),
        ("stage 3 (Fig. 11)", d["guarantee"]),
        ("recommended spread", f"{fmt(d['recommended_spread_mm'], 1)} mm"),
    ]
    w = max(len(k) for k, _ in rows)
    out = "".join(f"{k:<{w}}  {v}\n" for k, v in rows)
    out += "\ncorners (best first):\n"
    out += f"  {'corner':>6} {'alpha':>6} {'scale':>6} {'margin':>7} {'γ':>7}  status\n"
    shown = d["corners"][:CORNER_ROWS]
    out += "".join(
        f"  {c['corner_index']:>6} {c['alpha_deg']:>6.1f} {c['scale']:>6.2f} "
        f"{fmt(c['margin'] if c['margin'] is not None else math.nan, 2):>7} "
        f"{fmt(c['gamma_deg'] if c['gamma_deg'] is not None else math.nan, 1):>7}  "
        f"{c['status']}\n" for c in shown)
    rest = Counter(c["status"] for c in d["corners"][CORNER_ROWS:])
    if rest:  # a fine outline has thousands of corners; --json lists every one
        out += (f"  … and {sum(rest.values()):,} more: "
                + ", ".join(f"{k:,} {st}" for st, k in rest.most_common()) + "\n")
    for wmsg in plan.warnings:
        out += f"warning: {wmsg}\n"
    return out


def _distance_source(plan: PushPlan) -> str:
    """Where the push distance comes from (the table's wording of ``push_distance_source``)."""
    bound = f"; bound {fmt(plan.push_distance_bound, 1)} mm"
    return {"capture-set": "capture set's settle distances + 10 %" + bound,
            "verification": "2 × the settle distances of the checked pushes" + (
                " (wiggled)" if plan.verified is not None and plan.verified.wiggle else "")
            + " + 10 %" + bound,
            "monte-carlo": "simulated worst settle distance + 10 %" + bound,
            }.get(plan.push_distance_source, "bound")


def _capture_line(plan: PushPlan) -> str:
    scales = ", ".join(f"{name} {fmt(sc, 2)}" for name, sc in plan.tier_scales)
    return f"{plan.capture}" + (f"  (scale per tier: {scales})" if scales else "")


def _verified_line(plan: PushPlan) -> str:
    v = plan.verified
    if v is None:
        return "not checked"
    worst = fmt(math.degrees(v.worst_error), 2) if math.isfinite(v.worst_error) else "-"
    return (f"{v.succeeded} of {v.pushes} simulated pushes as planned (worst "
            f"{worst} deg; {', '.join(v.pressure_models)})")


#: The path's options and the keyword of :func:`pushplan.path.robot_path` each sets.
_HEIGHTS = (("--part-height-mm", "part_height"), ("--push-height-mm", "push_height"),
            ("--approach-height-mm", "approach_height"),
            ("--transit-height-mm", "transit_height"))


#: :func:`pushplan.path.robot_path`'s fields and the options that set them.
_PATH_FIELDS = {"clearance": "--clearance-mm", "speed": "--speed-mm-s",
                "workspace": "--workspace-mm",
                **{key: option for option, key in _HEIGHTS}}


def wiggle_from_args(args: argparse.Namespace) -> Any:
    """The wiggle the push runs with (§II-C): ``--wiggle-amplitude-mm`` with
    ``--wiggle-frequency-hz``, or ``simulate``'s ``--wiggle`` (2 mm at 1 Hz); else None."""
    from ..sim.scene import Wiggle

    if getattr(args, "wiggle", False) is True:
        return Wiggle(2.0, 1.0)
    wig = (getattr(args, "wiggle_amplitude_mm", None), getattr(args, "wiggle_frequency_hz", None))
    if all(w is None for w in wig):
        return None
    if wig[0] is None or wig[1] is None:
        missing = "--wiggle-amplitude-mm" if wig[0] is None else "--wiggle-frequency-hz"
        raise InputError(missing, "nothing", "a value: the wiggle needs both "
                         "--wiggle-amplitude-mm and --wiggle-frequency-hz")
    amp = parse_number("--wiggle-amplitude-mm", wig[0])
    freq = parse_number("--wiggle-frequency-hz", wig[1])
    if amp <= 0:
        raise InputError("--wiggle-amplitude-mm", wig[0], "an amplitude > 0")
    if freq <= 0:
        raise InputError("--wiggle-frequency-hz", wig[1], "a frequency > 0")
    return Wiggle(amp, freq)


def path_options_from_args(args: argparse.Namespace) -> dict[str, Any] | None:
    """The --path options checked before planning (None without --path)."""
    wig = (args.wiggle_amplitude_mm, args.wiggle_frequency_hz)
    if getattr(args, "path", None) is None and not getattr(args, "report_path", False):
        if any(w is not None for w in wig):
            given = "--wiggle-amplitude-mm" if wig[0] is not None else "--wiggle-frequency-hz"
            raise InputError(given, wig[0] if wig[0] is not None else wig[1],
                             "--path FILE as well (the wiggle profile is part of the "
                             "robot's path)")
        return None
    from ..path import PATH_FORMATS

    if getattr(args, "path", None) is not None:
        if Path(args.path).suffix.lower() not in PATH_FORMATS:
            raise InputError("--path", args.path, "a file name ending in .json or .csv")
        check_output_path(args.path, force=args.force, field="--path")
    speed = parse_number("--speed-mm-s", args.speed_mm_s)
    if speed <= 0:
        raise InputError("--speed-mm-s", args.speed_mm_s, "a speed > 0")
    clearance = None
    if args.clearance_mm is not None:
        clearance = parse_number("--clearance-mm", args.clearance_mm)
        if clearance <= 0:
            raise InputError("--clearance-mm", args.clearance_mm, "a clearance > 0")
    heights: dict[str, Any] = {}
    for option, key in _HEIGHTS:
        value = getattr(args, option[2:].replace("-", "_"))
        if value is not None:
            heights[key] = parse_number(option, value)
            if heights[key] < 0:
                raise InputError(option, value, "a height >= 0 (above the support)")
    if args.workspace_mm is not None:
        b = parse_numbers("--workspace-mm", args.workspace_mm, 6, "x0,x1,y0,y1,z0,z1")
        if not (b[0] < b[1] and b[2] < b[3] and b[4] < b[5]):
            raise InputError("--workspace-mm", args.workspace_mm,
                             "x0 < x1, y0 < y1 and z0 < z1")
        heights["workspace"] = ((b[0], b[1]), (b[2], b[3]), (b[4], b[5]))
    return {"speed": speed, "clearance": clearance, "wiggle": wiggle_from_args(args),
            **heights}


def load_part_and_tool(args: argparse.Namespace) -> tuple[Any, Any, float, int | None]:
    """The part and tool files, μ_c (--mu-contact, else the tool file's, else 0) and the
    corner (--corner, else the part file's), each checked (shared with ``capture``)."""
    from ..io import load_part_spec, load_tool

    spec = load_part_spec(args.part)
    tool = load_tool(args.tool)
    mu = tool.mu_contact if tool.mu_contact is not None else 0.0
    if args.mu_contact is not None:
        mu = check_friction("--mu-contact", parse_number("--mu-contact", args.mu_contact))
    corner = spec.corner
    if args.corner is not None:
        try:
            corner = int(args.corner)
        except ValueError:
            raise InputError("--corner", args.corner, "a vertex index (an integer)") from None
        try:
            spec.part.corner(corner)
        except InputError as exc:
            raise InputError("--corner", args.corner, exc.expected) from None
    return spec, tool, mu, corner


def plan_from_args(args: argparse.Namespace, *, check: Any = None) -> tuple[Any, Any, PushPlan]:
    """Read the part and tool files and plan the push the options describe.

    ``check()`` runs after the inputs are validated and before the (longer) planning, to
    refuse bad output options early. Returns the part file's spec, the tool file's spec and
    the plan.
    """

    x, y, th = parse_numbers("--pose", args.pose, 3, "x,y,theta_deg")
    ex, ey, et = parse_numbers("--uncertainty", args.uncertainty, 3, "ex,ey,etheta_deg")
    for name, v in (("--uncertainty", ex), ("--uncertainty", ey), ("--uncertainty", et)):
        if v < 0:
            raise InputError(name, args.uncertainty, "three half-widths >= 0")
    if et >= 90:
        raise InputError("--uncertainty", args.uncertainty,
                         "an orientation uncertainty below 90 degrees")
    spec, tool, mu, corner = load_part_and_tool(args)
    target = None
    if args.target_deg is not None:
        target = math.radians(parse_number("--target-deg", args.target_deg))
    # Every output is checked before anything is computed or written.
    if getattr(args, "output", None):
        check_output_path(args.output, force=args.force, field="--output")
    if getattr(args, "plot", None):
        from ..plotting import plan_figure_paths

        plan_figure_paths(args.plot, force=args.force)
    if check is not None:
        check()
    dx, dth = parse_numbers("--resolution", getattr(args, "resolution", "5,5"), 2, "mm,deg")
    if dx <= 0 or dth <= 0:
        raise InputError("--resolution", args.resolution, "two grid spacings > 0 (mm,deg)")
    pose, unc = (x, y, math.radians(th)), (ex, ey, math.radians(et))
    try:
        if getattr(args, "analytic", False):
            plan = plan_push(spec.part, tool.tool, pose, unc, mu_contact=mu, target=target,
                             corner=corner, clearance=START_CLEARANCE_MM)
            if not getattr(args, "no_verify", False):
                from ..sim.verify import verify_plan

                plan = verify_plan(plan, spec.part, speed=SIM_SPEED_MM_S)
        else:
            from ..sim.capture import CaptureCache
            from ..sim.plan_cache import PlanCache
            from ..sim.verify import plan_checked

            stored = not getattr(args, "no_cache", False)

            plan = plan_checked(spec.part, tool.tool, pose, unc, mu_contact=mu, target=target,
                                corner=corner, clearance=START_CLEARANCE_MM,
                                speed=SIM_SPEED_MM_S,
                                resolution=(dx, math.radians(dth)),
                                cache=CaptureCache(enabled=stored),
                                plan_cache=PlanCache(enabled=stored),
                                verify=not getattr(args, "no_verify", False),
                                paper_first=not getattr(args, "capture_sets", False),
                                progress=False if getattr(args, "json", False) else None)
    except InputError as exc:
        if exc.field != "finger_radius":
            raise
        raise FileFormatError(args.tool, "finger_radius_mm", exc.value, exc.expected) from None
    return spec, tool, plan


def _rest_interval(plan: PushPlan, fo: FinalOrientation) -> list[float]:
    """The rest interval (eq. 17, Fig. 11) in G, degrees: the world interval of
    :func:`~pushplan.planning.final_orientation` less the plan's θ_final − ϑ_f."""
    shift = plan.final_pose.theta - plan.theta_f
    return [math.degrees(fo.interval[0] - shift), math.degrees(fo.interval[1] - shift)]


def run(args: argparse.Namespace) -> int:
    path_options: dict[str, Any] | None = None

    def check() -> None:
        nonlocal path_options
        path_options = path_options_from_args(args)

    trials = 0
    if args.simulate_distance:
        trials = parse_count("--distance-trials", args.distance_trials, 1, 100_000)
    spec, tool, plan = plan_from_args(args, check=check)
    extra: dict[str, Any] = {}
    if trials:
        from ..sim.plan_scene import simulated_push_distance

        plan, worst = simulated_push_distance(plan, spec.part, trials=trials,
                                              wiggle=wiggle_from_args(args),
                                              speed=SIM_SPEED_MM_S,
                                              progress=False if args.json else None)
        extra = {"simulated_worst_mm": worst, "distance_trials": trials}
    data = plan_to_json(plan)
    data.update(extra)
    rest = final_orientation(plan, spec.part)
    data["friction_interval_deg"] = _rest_interval(plan, rest)
    wiggled = plan.verified is not None and plan.verified.wiggle is not None
    fo = final_orientation(plan, spec.part, wiggle=True) if wiggled else rest
    data["final_orientation"] = fo.to_json()
    robot = None
    if path_options is not None and (plan.ok or args.force_path):
        from ..path import robot_path

        try:
            robot = robot_path(plan, spec.part, tool_name=tool.name, **path_options)
        except InputError as exc:  # name the option the user gave
            option = _PATH_FIELDS.get(exc.field, exc.field)
            raise InputError(option, exc.value, exc.expected) from None
    emit(args, data, "" if args.json else _table(plan, fo.describe(), data))
    if robot is not None:
        from ..path import write_path

        write_path(robot, args.path, force=args.force)
        if not args.json:
            sys.stderr.write(f"path: {args.path}\n")
    elif path_options is not None and not args.json:
        sys.stderr.write(f"no path written to {args.path}: the plan is {plan.status.value} "
                         "(--force-path writes it anyway)\n")
    if args.plot:
        from ..plotting import save_plan_figures

        paths = save_plan_figures(plan, spec.part, tool.tool, args.plot, force=args.force)
        if not args.json:
            sys.stderr.write("plots: " + ", ".join(str(p) for p in paths) + "\n")
    return exit_status(plan)


def exit_status(plan: PushPlan) -> int:
    """The commands' exit status for a plan: 0 for ``ok``, 1 for ``no-plan`` (the outputs
    are written either way; 2 is bad input)."""
    return 0 if plan.ok else 1
