"""``pushplan analyze`` and ``pushplan tool-rotation``: stage 3 for one corner and tool."""

from __future__ import annotations

import argparse
import math
from typing import Any

from ..corner import Corner
from ..errors import InputError
from ..mechanics.stage3 import Stage3Result, analyze_stage3, push_direction
from ..mechanics.symmetry import ToolRotationResult, best_tool_rotation
from ..output import check_output_path
from ..tool import Tool
from ._common import add_output_options, emit, fmt, parse_number, parse_pair

__all__ = ["register", "stage3_json"]


def _add_corner_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--alpha-deg", required=True, metavar="DEG",
                   help="vertex angle α of the pushed corner, degrees (0 < α < 180)")
    p.add_argument("--com", required=True, metavar="ETA,XI",
                   help="centre of mass (η_T, ξ_T) in the part frame P, mm")
    p.add_argument("--finger-n", required=True, metavar="X,Y",
                   help="left finger N in the tool frame G at γ = 0, mm (write --finger-n=X,Y "
                        "when X is negative)")
    p.add_argument("--finger-m", required=True, metavar="X,Y",
                   help="right finger M in the tool frame G at γ = 0, mm")


def register(sub: Any) -> None:
    p = sub.add_parser("analyze", help="stage 3: final orientation, domain, stability, d",
                       description="Stage 3 of the push (eqs. 10-16): the final orientation "
                                   "ϑ_f of the corner between the fingers.")
    _add_corner_options(p)
    p.add_argument("--gamma-deg", default="0", metavar="DEG",
                   help="tool rotation γ, degrees, counter-clockwise positive (default 0)")
    p.add_argument("--target-deg", default="0", metavar="DEG",
                   help="desired final orientation ω, degrees (default 0); gives ψ")
    p.add_argument("--mu-contact", default="0", metavar="MU",
                   help="finger friction μ_c: also report the interval of rest orientations "
                        "(eq. 17, Fig. 11; default 0)")
    p.add_argument("--method", choices=("closed", "brent"), default="closed",
                   help="closed form (quartic) or Brent's method as in the paper")
    p.add_argument("--plot", metavar="FILE", help="draw Fig. 8 (or Figs. 9-10) to FILE (.png)")
    add_output_options(p)
    p.set_defaults(func=run_analyze)

    q = sub.add_parser("tool-rotation", help="the best tool rotation γ (eq. 16)",
                       description="The tool rotation γ that makes the symmetry measure d of "
                                   "eq. (16) zero at the tool's finger distance.")
    _add_corner_options(q)
    q.add_argument("--min-domain-deg", default="5", metavar="DEG",
                   help="ignore rotations whose stage-3 domain is narrower (default 5)")
    add_output_options(q)
    q.set_defaults(func=run_tool_rotation)


def corner_and_tool(args: argparse.Namespace) -> tuple[Corner, Tool]:
    """The corner and the tool (at γ = 0) from the command-line options."""
    alpha_deg = parse_number("--alpha-deg", args.alpha_deg)
    if not 0.0 < alpha_deg < 180.0:
        raise InputError("--alpha-deg", args.alpha_deg,
                         "a vertex angle strictly between 0 and 180 degrees")
    com = parse_pair("--com", args.com)
    n = parse_pair("--finger-n", args.finger_n)
    m = parse_pair("--finger-m", args.finger_m)
    if n == m:
        raise InputError("--finger-m", args.finger_m, "a right finger M different from N")
    if m[0] <= n[0]:
        raise InputError("--finger-m", args.finger_m,
                         "the right finger M to the right of N (M_x > N_x)")
    try:
        corner = Corner(math.radians(alpha_deg), com)
    except InputError as exc:
        raise InputError("--com", args.com, exc.expected) from None
    return corner, Tool(n, m)


def stage3_json(r: Stage3Result, target: float = 0.0) -> dict[str, Any]:
    """The stage-3 result in the command line's units (mm, degrees)."""
    deg = math.degrees
    psi = float(push_direction(r.theta_f, target)) if r.stable else math.nan
    return {
        "status": r.status.value,
        "theta_f_deg": deg(r.theta_f),
        "domain_deg": [deg(r.domain[0]), deg(r.domain[1])],
        "d": r.symmetry,
        "depth_mm": r.depth,
        "falls_at": r.falls_at.value if r.falls_at else None,
        "gamma_deg": deg(r.gamma),
        "target_deg": deg(target),
        "push_direction_deg": deg(psi),
        "vertex_mm": list(r.vertex),
        "com_mm": list(r.com),
        "alpha_deg": deg(r.alpha),
        "com_part_mm": list(r.com_part),
        "finger_n_mm": list(r.finger_n),
        "finger_m_mm": list(r.finger_m),
        "method": r.method,
        "schema_version": r.schema_version,
    }


def _table(rows: list[tuple[str, str]]) -> str:
    w = max(len(k) for k, _ in rows)
    return "".join(f"{k:<{w}}  {v}\n" for k, v in rows)


def run_analyze(args: argparse.Namespace) -> int:
    corner, tool = corner_and_tool(args)
    gamma = math.radians(parse_number("--gamma-deg", args.gamma_deg))
    target = math.radians(parse_number("--target-deg", args.target_deg))
    if args.output:
        check_output_path(args.output, force=args.force, field="--output")
    if args.plot:
        from ..plotting import check_figure_path

        check_figure_path(args.plot, force=args.force, field="--plot")
    from ..mechanics.stage2 import check_friction

    mu = check_friction("--mu-contact", parse_number("--mu-contact", args.mu_contact))
    r = analyze_stage3(corner, tool.with_rotation(gamma), method=args.method)
    data = stage3_json(r, target)
    data["mu_contact"] = mu
    data["friction_interval_deg"] = [math.nan, math.nan]
    if mu > 0 and r.stable:
        from ..mechanics.friction import friction_ambiguity

        amb = friction_ambiguity(corner, tool.with_rotation(gamma), mu)
        data["friction_interval_deg"] = [math.degrees(amb.interval[0]),
                                         math.degrees(amb.interval[1])]
    elif r.stable:
        data["friction_interval_deg"] = [data["theta_f_deg"], data["theta_f_deg"]]
    falls = f" (rotates to the {r.falls_at.value} end and falls out)" if r.falls_at else ""
    table = _table([
        ("status", r.status.value + falls),
        ("final orientation ϑ_f", f"{fmt(data['theta_f_deg'])} deg"),
        ("domain (ϑ_l, ϑ_h)", f"({fmt(data['domain_deg'][0])}, {fmt(data['domain_deg'][1])}) deg"),
        ("symmetry d (eq. 16)", f"{fmt(r.symmetry)} mm"),
        ("stability margin", f"{fmt(r.depth)} mm"),
        ("rest interval (eq. 17)", f"({fmt(data['friction_interval_deg'][0])}, "
                                   f"{fmt(data['friction_interval_deg'][1])}) deg at μ_c = "
                                   f"{fmt(mu, 2)}"),
        ("tool rotation γ", f"{fmt(data['gamma_deg'])} deg"),
        ("push direction ψ", f"{fmt(data['push_direction_deg'])} deg (for ω = "
                             f"{fmt(data['target_deg'])} deg)"),
        ("vertex C at rest (G)", f"({fmt(r.vertex[0])}, {fmt(r.vertex[1])}) mm"),
        ("CoM at rest (G)", f"({fmt(r.com[0])}, {fmt(r.com[1])}) mm"),
    ])
    emit(args, data, table)
    if args.plot:
        from ..plotting import save_stage3_figure

        save_stage3_figure(r, args.plot, force=args.force)
    return 0


def rotation_json(r: ToolRotationResult) -> dict[str, Any]:
    deg = math.degrees
    return {
        "status": r.status.value,
        "gamma_deg": deg(r.gamma),
        "d": r.symmetry,
        "theta_f_deg": deg(r.theta_f),
        "candidates_deg": [deg(c) for c in r.candidates],
        "min_domain_deg": deg(r.min_domain),
        "stage3": stage3_json(r.stage3),
        "schema_version": r.schema_version,
    }


def run_tool_rotation(args: argparse.Namespace) -> int:
    corner, tool = corner_and_tool(args)
    min_dom = parse_number("--min-domain-deg", args.min_domain_deg)
    if not 0.0 <= min_dom < 90.0:
        raise InputError("--min-domain-deg", args.min_domain_deg, "an angle in [0, 90) degrees")
    r = best_tool_rotation(corner, tool, min_domain=math.radians(min_dom))
    data = rotation_json(r)
    table = _table([
        ("status", r.status.value),
        ("best tool rotation γ", f"{fmt(data['gamma_deg'])} deg"),
        ("symmetry d (eq. 16)", f"{fmt(r.symmetry, 6)} mm"),
        ("final orientation ϑ_f", f"{fmt(data['theta_f_deg'])} deg"),
        ("stability margin", f"{fmt(r.stage3.depth)} mm"),
    ])
    emit(args, data, table)
    return 0
