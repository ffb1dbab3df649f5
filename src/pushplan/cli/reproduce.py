"""``pushplan reproduce table1``: the paper's Table I beside pushplan's numbers."""

from __future__ import annotations

import argparse
import math
from typing import Any

from ..corner import Corner
from ..mechanics.symmetry import best_tool_rotation
from ..reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N
from ..tool import Tool
from ._common import add_output_options, emit, fmt

__all__ = ["register", "table1_rows"]


def register(sub: Any) -> None:
    p = sub.add_parser("reproduce", help="reproduce the paper's results (table1)",
                       description="Recompute a result of Balorda & Bajd (1994).")
    p.add_argument("what", choices=("table1",), help="table1: Table I, the best γ (eq. 16)")
    add_output_options(p)
    p.set_defaults(func=run)


def table1_rows() -> list[dict[str, Any]]:
    """Each Table I row with the computed best γ (eq. 16) and ϑ_f beside the paper's γ."""
    tool = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
    rows = []
    for row in TABLE_I:
        corner = Corner(math.radians(row.alpha_deg), (row.eta_mm, row.xi_mm))
        r = best_tool_rotation(corner, tool)
        mm = best_tool_rotation(corner, tool, criterion="margin")
        gamma = math.degrees(r.gamma)
        rows.append({
            "row": row.row,
            "alpha_deg": row.alpha_deg,
            "com_mm": [row.eta_mm, row.xi_mm],
            "gamma_paper_deg": row.gamma_deg,
            "gamma_deg": gamma,
            "gamma_error_deg": gamma - row.gamma_deg,
            "theta_f_deg": math.degrees(r.theta_f),
            "d": r.symmetry,
            "status": r.status.value,
            "stability_margin_mm": r.stage3.depth,
            "gamma_max_margin_deg": math.degrees(mm.gamma),
            "theta_f_max_margin_deg": math.degrees(mm.theta_f),
            "stability_margin_max_mm": mm.stage3.depth,
            "omega_paper_deg": row.omega_deg,
            "delta_omega_paper_deg": row.delta_omega_deg,
        })
    return rows


def run(args: argparse.Namespace) -> int:
    rows = table1_rows()
    head = (f"{'row':>3} {'alpha':>6} {'eta':>6} {'xi':>6} {'γ paper':>8} {'γ':>8} "
            f"{'error':>7} {'ϑ_f':>7} {'γ margin':>9}  status\n")
    lines = [head]
    for r in rows:
        lines.append(
            f"{r['row']:>3} {r['alpha_deg']:>6.0f} {r['com_mm'][0]:>6.1f} {r['com_mm'][1]:>6.1f} "
            f"{r['gamma_paper_deg']:>8.2f} {fmt(r['gamma_deg'], 2):>8} "
            f"{fmt(r['gamma_error_deg'], 2):>7} {fmt(r['theta_f_deg'], 2):>7} "
            f"{fmt(r['gamma_max_margin_deg'], 2):>9}  {r['status']}\n")
    lines.append("angles in degrees, lengths in mm; γ: best tool rotation by eq. (16) (d = 0), "
                 "ϑ_f: final orientation at that γ;\nγ margin: the rotation with the largest "
                 "stability margin (docs/table1.md explains the α = 120° rows)\n")
    emit(args, {"rows": rows, "schema_version": 1}, "".join(lines))
    return 0
