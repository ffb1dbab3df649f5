"""``pushplan design``: the finger placement that tolerates the most uncertainty over a family
of parts (``docs/design.md``, :func:`pushplan.design.design_tool`)."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from ..errors import InputError
from ..output import check_output_path
from ._common import emit, fmt, parse_count, parse_number, parse_numbers

__all__ = ["register", "run", "design_to_json"]

OBJECTIVE = ("maximise the worst part's tolerated uncertainty scale, then the next worst "
             "(leximin); a part's scale is that of its best corner at its eq. 16 rotation "
             "whose plan passes a check in the own simulator: how many times the box "
             "±1 mm, ±1 mm, ±1 deg (pose 0,0,0 of the part file's frame, psi free) fits "
             "the paper's region (eqs. 2-7), at most 20")
OPTIMISER = ("grid of spreads |M-N| every --spread-step mm at the heights M_y = -N_y in "
             "{-H, 0, H}, then a compass search in M = (x, y) with steps 1, 0.5, 0.2, "
             "0.1 mm from the grid's best (N = -M); among candidates the best is found "
             "exactly by best-first search on the eqs. 2-7 scales (an upper bound of the "
             "checked ones); deterministic")


def register(sub: Any) -> None:
    p = sub.add_parser(
        "design", help="the finger positions that tolerate the most uncertainty over parts",
        description="Search the finger positions N, M (spread and heights, 0.1 mm grid) "
                    "for the tool whose worst part tolerates the largest pose uncertainty, "
                    "each part at its best corner and eq. 16 rotation. mm and degrees.")
    p.add_argument("parts", nargs="+", metavar="PART", help="part files (YAML or JSON)")
    p.add_argument("--spread", metavar="MIN,MAX", default="30,120",
                   help="bounds of the finger distance |M-N|, mm (default 30,120)")
    p.add_argument("--spread-step", metavar="MM", default="5",
                   help="grid step of the spreads (the Pareto front), mm (default 5)")
    p.add_argument("--height", metavar="H", default="10",
                   help="bound of the finger heights |N_y| = |M_y|, mm (default 10)")
    p.add_argument("--finger-radius", metavar="R", default="0",
                   help="finger radius, mm (default 0: the paper's point fingers)")
    p.add_argument("--mu-contact", metavar="MU", default="0",
                   help="finger friction μ_c to plan with (default 0: the region only "
                        "grows with it)")
    p.add_argument("--baseline", metavar="TOOL",
                   help="a tool file to compare with, scored the same way")
    p.add_argument("--mujoco", action="store_true",
                   help="push each part's plan in MuJoCo from the corners of its "
                        "uncertainty box (the independent check)")
    p.add_argument("--workers", metavar="N", default="1",
                   help="worker processes (default 1: in this process; more: a local Dask "
                        "cluster through pushplan.sweep)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the evaluations on the Dask cluster at ADDRESS "
                        "(tcp://host:8786)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="FILE", help="draw the Pareto front to FILE (PNG)")
    p.add_argument("-o", "--output", metavar="TOOL_FILE",
                   help="write the designed tool to TOOL_FILE (YAML, or JSON by suffix)")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(func=run)


def _tool_json(tool: Any) -> dict[str, Any]:
    return {"finger_n_mm": list(tool.finger_n), "finger_m_mm": list(tool.finger_m),
            "finger_radius_mm": tool.finger_radius, "spread_mm": tool.spread}


def _parts_json(score: Any) -> list[dict[str, Any]]:
    out = []
    for pd in score.parts:
        t = pd.tolerated
        out.append({"part": pd.part, "corner_index": pd.corner_index,
                    "gamma_deg": math.degrees(pd.gamma) if math.isfinite(pd.gamma) else None,
                    "scale": pd.scale,
                    "push_distance_mm": pd.push_distance
                    if math.isfinite(pd.push_distance) else None,
                    "tolerated_uncertainty": {"x_mm": t[0], "y_mm": t[1],
                                              "theta_deg": math.degrees(t[2])},
                    "failed_corners": list(pd.failed_corners),
                    "verified_pushes": pd.plan.verified.pushes
                    if pd.plan is not None and pd.plan.verified is not None else 0})
    return out


def design_to_json(result: Any, mujoco: Any = None) -> dict[str, Any]:
    """The design in mm and degrees: the keys of ``pushplan design --json``."""
    from ..design import OPERATING_FRACTION

    data: dict[str, Any] = {
        "tool": _tool_json(result.tool),
        "worst_scale": result.worst_scale,
        "worst_part": result.score.worst_part,
        "parts": _parts_json(result.score),
        "pareto": [{"spread_mm": q.spread, "height_mm": q.height,
                    "worst_scale": q.worst_scale, "worst_part": q.worst_part,
                    "optimal": q.optimal} for q in result.pareto],
        "objective": OBJECTIVE,
        "optimiser": OPTIMISER,
        "reference_uncertainty": {"x_mm": 1.0, "y_mm": 1.0, "theta_deg": 1.0},
        "reference_pose": {"x_mm": 0.0, "y_mm": 0.0, "theta_deg": 0.0},
        "operating_fraction": OPERATING_FRACTION,
        "tier": "analytic",
        "mu_contact": result.mu_contact,
        "spread_bounds_mm": list(result.spread_bounds),
        "height_bound_mm": result.height_bound,
        "evaluations": result.evaluations,
        "checks": result.checks,
        "final_checks": result.final_checks,
        "search_worst_scale": result.search_scale,
        "schema_version": result.schema_version,
    }
    if result.baseline is not None:
        b = result.baseline
        data["baseline"] = {"tool": _tool_json(b.tool), "worst_scale": b.worst_scale,
                            "worst_part": b.worst_part, "parts": _parts_json(b),
                            "improvement": result.worst_scale / b.worst_scale
                            if b.worst_scale > 0 else None}
    if mujoco is not None:
        data["mujoco"] = [{"part": m.part, "pushes": m.pushes, "captured": m.captured,
                           "worst_error_deg": math.degrees(m.worst_error)
                           if math.isfinite(m.worst_error) else None,
                           "tolerance_deg": math.degrees(m.tolerance), "passed": m.passed}
                          for m in mujoco]
    return data


def _table(data: dict[str, Any]) -> str:
    t = data["tool"]
    out = (f"designed tool     N = ({fmt(t['finger_n_mm'][0], 1)}, {fmt(t['finger_n_mm'][1], 1)})"
           f" mm, M = ({fmt(t['finger_m_mm'][0], 1)}, {fmt(t['finger_m_mm'][1], 1)}) mm, "
           f"spread {fmt(t['spread_mm'], 2)} mm, radius {fmt(t['finger_radius_mm'], 1)} mm\n"
           f"worst scale       {fmt(data['worst_scale'], 3)} ({data['worst_part']}; "
           "reference ±1 mm, ±1 mm, ±1 deg)\n")
    b = data.get("baseline")
    if b is not None:
        bt = b["tool"]
        imp = b["improvement"]
        out += (f"baseline          N = ({fmt(bt['finger_n_mm'][0], 1)}, "
                f"{fmt(bt['finger_n_mm'][1], 1)}) mm, M = ({fmt(bt['finger_m_mm'][0], 1)}, "
                f"{fmt(bt['finger_m_mm'][1], 1)}) mm: worst scale {fmt(b['worst_scale'], 3)} "
                f"({b['worst_part']})" + (f", improvement × {fmt(imp, 2)}\n" if imp else "\n"))
    out += f"\n{'part':<24}{'corner':>7}{'γ [deg]':>10}{'scale':>8}{'push [mm]':>11}"
    out += f"{'baseline':>10}\n" if b is not None else "\n"
    base = {p["part"]: p for p in b["parts"]} if b is not None else {}
    for p in data["parts"]:
        gamma = p["gamma_deg"] if p["gamma_deg"] is not None else math.nan
        push = p["push_distance_mm"] if p["push_distance_mm"] is not None else math.nan
        out += (f"{p['part']:<24}{p['corner_index']:>7}{fmt(gamma, 2):>10}"
                f"{fmt(p['scale'], 3):>8}{fmt(push, 1):>11}")
        out += f"{fmt(base[p['part']]['scale'], 3):>10}\n" if p["part"] in base else "\n"
    if data.get("mujoco") is not None:
        out += "\nMuJoCo (box corners)  " + ", ".join(
            f"{m['part']}: {m['captured']}/{m['pushes']}" for m in data["mujoco"]) + "\n"
    out += "\nPareto front (spread [mm]: worst scale)\n"
    out += "".join(f"  {fmt(q['spread_mm'], 1):>6}  {fmt(q['worst_scale'], 3)}"
                   f"{'  *' if q['optimal'] else ''}\n" for q in data["pareto"])
    return out


def plot_pareto(data: dict[str, Any], path: str, *, force: bool = False) -> None:
    """The Pareto front of spread against the worst scale, with the designed tool and the
    baseline marked."""
    from ..plotting import pyplot, save_figure

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    xs = [q["spread_mm"] for q in data["pareto"]]
    ys = [q["worst_scale"] for q in data["pareto"]]
    ax.plot(xs, ys, "-", color="0.6", label="best tool of each spread (grid)")
    opt = [q for q in data["pareto"] if q["optimal"]]
    ax.plot([q["spread_mm"] for q in opt], [q["worst_scale"] for q in opt], "o", ms=3,
            color="C0", label="Pareto front")
    ax.plot([data["tool"]["spread_mm"]], [data["worst_scale"]], "*", ms=12, color="C3",
            label="designed tool (checked)")
    if data.get("baseline") is not None:
        b = data["baseline"]
        ax.plot([b["tool"]["spread_mm"]], [b["worst_scale"]], "s", color="k",
                label="baseline (checked)")
    ax.set_xlabel("finger spread |M − N| [mm]")
    ax.set_ylabel("worst part's uncertainty scale")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, force=force, field="--plot")


def run(args: argparse.Namespace) -> int:
    from ..design import check_bounds, check_mujoco, design_tool
    from ..io import ToolSpec, load_part, load_tool, save_tool
    from ..mechanics.stage2 import check_friction

    spread = parse_numbers("--spread", args.spread, 2, "MIN,MAX (mm)")
    numbers = {"--spread-step": args.spread_step, "--height": args.height,
               "--finger-radius": args.finger_radius}
    step, height, radius = (parse_number(k, v) for k, v in numbers.items())
    try:
        lo, hi, height, radius, step = check_bounds((spread[0], spread[1]), height, radius,
                                                    step)
    except InputError as exc:
        option = "--" + exc.field.replace("_", "-")
        raise InputError(option, numbers.get(option, args.spread), exc.expected) from None
    mu = check_friction("--mu-contact", parse_number("--mu-contact", args.mu_contact))
    workers = parse_count("--workers", args.workers, 1, 1024)
    if args.output:
        check_output_path(args.output, force=args.force, field="--output")
    if args.plot:
        from ..plotting import check_figure_path

        check_figure_path(args.plot, force=args.force, field="--plot")
    parts = [load_part(p) for p in args.parts]
    names = [p.name for p in parts]
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise InputError("PART", dup, "parts with distinct names")
    baseline = load_tool(args.baseline).tool if args.baseline else None
    progress = False if args.json else None
    result = design_tool(parts, spread=(lo, hi), height=height, finger_radius=radius,
                         mu_contact=mu, spread_step=step, baseline=baseline,
                         workers=workers, scheduler=args.scheduler, progress=progress)
    mj = check_mujoco(result.score, parts, progress=progress) if args.mujoco else None
    data = design_to_json(result, mj)
    if args.output:
        save_tool(ToolSpec(result.tool, "designed-tool", mu), args.output, force=args.force)
    if args.plot:
        plot_pareto(data, args.plot, force=args.force)
    args_out = argparse.Namespace(json=args.json, output=None, force=args.force)
    emit(args_out, data, _table(data))
    if not args.json:
        for path, what in ((args.output, "tool"), (args.plot, "plot")):
            if path:
                sys.stderr.write(f"{what}: {path}\n")
    return 0 if mj is None or all(m.passed for m in mj) else 1
