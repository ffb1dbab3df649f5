"""``pushplan capture``: a corner's capture set in the (C_x, ϑ) plane (docs/capture.md)."""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

from ..errors import InputError
from ..output import check_output_path
from ._common import emit, fmt, parse_number, parse_numbers

__all__ = ["register", "run", "capture_to_json"]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "capture", help="the capture set of a corner: which starts end between the fingers",
        description="Lay a grid of starts (the vertex's x across the push, the part's "
                    "orientation ϑ0 in the tool frame) over the paper's (C_x, ϑ) plane and "
                    "mark, for the tool at its eq. (16) rotation, the starts inside eqs. 2-7 "
                    "(analytic), proven for every support pressure (guaranteed) and "
                    "captured by the simulator under a pressure family (simulated). "
                    "mm and degrees.")
    p.add_argument("part", metavar="PART", help="part file (YAML or JSON)")
    p.add_argument("--tool", required=True, metavar="TOOL", help="tool file (YAML or JSON)")
    p.add_argument("--corner", metavar="K",
                   help="vertex K (0-based, as in the part file; default: the part file's "
                        "corner, else the corner plan ranks first)")
    p.add_argument("--mu-contact", metavar="MU",
                   help="finger friction μ_c (default: the tool file's, else 0)")
    p.add_argument("--resolution", metavar="MM,DEG", default="5,5",
                   help="largest grid spacing: mm across the push, degrees (default 5,5)")
    p.add_argument("--clearance-mm", metavar="C", default="5",
                   help="gap between the nearer finger and the part at each start "
                        "(default 5)")
    p.add_argument("--plot", metavar="FILE", help="draw the capture map (Fig. 4) to FILE")
    p.add_argument("--no-cache", action="store_true",
                   help="compute the set even when a stored one exists (and store none)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("-o", "--output", metavar="FILE", help="write the output to FILE")
    p.add_argument("--force", action="store_true", help="overwrite existing output files")
    p.set_defaults(func=run)


def capture_to_json(cs: Any) -> dict[str, Any]:
    """The set in files' units (mm, degrees): the keys of ``pushplan capture --json``."""
    deg = math.degrees
    return {
        "part": cs.part_name,
        "corner_index": cs.corner_index,
        "alpha_deg": deg(cs.alpha),
        "gamma_deg": deg(cs.gamma),
        "finger_n_mm": list(cs.finger_n),
        "finger_m_mm": list(cs.finger_m),
        "finger_radius_mm": cs.finger_radius,
        "mu_contact": cs.mu_contact,
        "clearance_mm": cs.clearance,
        "theta_f_deg": deg(cs.theta_f),
        "vertex_x_mm": list(cs.vertex_x),
        "theta_deg": [deg(t) for t in cs.theta],
        "captured": [list(row) for row in cs.simulated],
        "guaranteed": [list(row) for row in cs.guaranteed],
        "analytic": [list(row) for row in cs.analytic],
        "push_distance_mm": [[None if math.isnan(v) else v for v in row]
                             for row in cs.push_distance],
        "pressure_models": list(cs.pressure_models),
        "rest_margin": cs.rest_margin,
        "counts": {t: cs.count(t) for t in ("analytic", "guaranteed", "simulated")},
        "pushes": cs.pushes,
        "capture_set": cs.to_dict(),
        "schema_version": cs.schema_version,
    }


def _table(cs: Any) -> str:
    d = capture_to_json(cs)
    rows = [
        ("part", d["part"]),
        ("corner", f"{d['corner_index']} (α = {fmt(d['alpha_deg'], 1)} deg)"),
        ("tool rotation γ", f"{fmt(d['gamma_deg'])} deg"),
        ("rest ϑ_f", f"{fmt(d['theta_f_deg'])} deg"),
        ("grid", f"{len(cs.theta)} orientations × {len(cs.vertex_x)} positions "
                 f"({fmt(d['theta_deg'][0], 1)} to {fmt(d['theta_deg'][-1], 1)} deg, "
                 f"{fmt(d['vertex_x_mm'][0], 1)} to {fmt(d['vertex_x_mm'][-1], 1)} mm)"),
        ("analytic (eqs. 2-7)", f"{d['counts']['analytic']} starts"),
        ("guaranteed", f"{d['counts']['guaranteed']} starts"),
        ("simulated", f"{d['counts']['simulated']} starts "
                      f"({', '.join(d['pressure_models'])}; {d['pushes']} pushes)"),
    ]
    w = max(len(k) for k, _ in rows)
    out = "".join(f"{k:<{w}}  {v}\n" for k, v in rows)
    out += "\nmap (rows ϑ0, columns C_x): # simulated and guaranteed, s simulated only, " \
           "a analytic only, . none\n"
    for i, th in enumerate(d["theta_deg"]):
        line = "".join(
            "#" if s and g else "s" if s else "a" if a else "."
            for s, g, a in zip(cs.simulated[i], cs.guaranteed[i], cs.analytic[i],
                               strict=True))
        out += f"{th:7.1f}  {line}\n"
    return out


def run(args: argparse.Namespace) -> int:
    from .plan import load_part_and_tool

    dx, dth = parse_numbers("--resolution", args.resolution, 2, "mm,deg")
    if dx <= 0 or dth <= 0:
        raise InputError("--resolution", args.resolution, "two grid spacings > 0 (mm,deg)")
    clearance = parse_number("--clearance-mm", args.clearance_mm)
    if clearance <= 0:
        raise InputError("--clearance-mm", args.clearance_mm, "a clearance > 0")
    spec, tool, mu, corner = load_part_and_tool(args)
    if args.output:
        check_output_path(args.output, force=args.force, field="--output")
    if args.plot:
        check_output_path(args.plot, force=args.force, field="--plot")
    from ..sim.capture import CaptureCache, default_corner

    if corner is None:
        corner = default_corner(spec.part, tool.tool, mu)
    cache = CaptureCache(enabled=not args.no_cache)
    cs = cache.get(spec.part, tool.tool, corner=corner, mu_contact=mu,
                   resolution=(dx, math.radians(dth)), clearance=clearance,
                   progress=False if args.json else None)
    emit(args, capture_to_json(cs), _table(cs))
    if args.plot:
        from ..plotting import save_capture_figure

        save_capture_figure(cs, spec.part, args.plot, force=args.force)
        if not args.json:
            sys.stderr.write(f"plot: {args.plot}\n")
    return 0
