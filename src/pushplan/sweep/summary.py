"""The HTML summary of a sweep: the Monte Carlo success rate of every part, each tier's
tolerated uncertainty scale against the corner angle α, and the table of rows, on one
self-contained page next to the Parquet file.
"""

from __future__ import annotations

import math
import os
from typing import Any


def html_path(output: str | os.PathLike[str]) -> str:
    """The HTML summary next to the Parquet file: the same name ending in ``.html``."""
    from pathlib import Path

    return str(Path(output).with_suffix(".html"))


def _label(row: dict[str, Any]) -> str:
    return f"{row['tool_name'] or row['tool']}, μ_c = {row['mu_contact']:g}"


def _success_figure(rows: list[dict[str, Any]]) -> bytes:
    """The Monte Carlo success rate of every part, one marker per tool × μ_c."""
    from ..plotting import figure_png, pyplot

    plt = pyplot()
    parts = list(dict.fromkeys(r["part_name"] or r["part"] for r in rows))
    fig, ax = plt.subplots(figsize=(7.5, 1.2 + 0.22 * len(parts)))
    for n, lab in enumerate(dict.fromkeys(_label(r) for r in rows)):
        pts = [(r["success_rate"], parts.index(r["part_name"] or r["part"])) for r in rows
               if _label(r) == lab and r["success_rate"] is not None]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "os^vDx"[n % 6], label=lab,
                    alpha=0.8, linestyle="none")
    ax.set_yticks(range(len(parts)), parts, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(-0.03, 1.03)
    ax.set_xlabel("Monte Carlo success rate")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    return figure_png(fig)


def _scale_figure(rows: list[dict[str, Any]]) -> bytes:
    """Each tier's tolerated uncertainty scale against the pushed corner's angle α."""
    from ..plotting import figure_png, pyplot

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for tier, marker in (("analytic", "o"), ("guaranteed", "s"), ("simulated", "^")):
        pts = [(r["alpha_deg"], r[f"scale_{tier}"]) for r in rows
               if r["alpha_deg"] is not None and r[f"scale_{tier}"] is not None]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker, alpha=0.7,
                    label=f"{tier} ({len(pts)} rows)", linestyle="none")
    ax.axhline(1.0, color="k", linewidth=0.8, linestyle="--")
    ax.set_xlabel("corner angle α (deg)")
    ax.set_ylabel("tolerated uncertainty scale s")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return figure_png(fig)


def summary_html(rows: list[dict[str, Any]]) -> str:
    """One self-contained HTML page of a sweep: the two figures (PNG, base64) and a table."""
    import html as _html

    from ..report import _CSS, _figure

    def cell(v: Any, digits: int = 3) -> str:
        if v is None:
            return "<td>–</td>"
        if isinstance(v, float):
            return f'<td class="num">{v:.{digits}g}</td>' if math.isfinite(v) else \
                '<td class="num">NaN</td>'
        return f"<td>{_html.escape(str(v))}</td>"

    cols = ("part_name", "tool_name", "mu_contact", "corner_index", "alpha_deg", "gamma_deg",
            "psi_deg", "scale_analytic", "scale_guaranteed", "scale_simulated",
            "success_rate", "entropy_bits", "push_distance_mm", "seconds", "error")
    good = [r for r in rows if r["error"] is None]
    errors = len(rows) - len(good)
    head = "".join(f"<th>{c}</th>" for c in cols)
    body = "".join("<tr>" + "".join(cell(r[c]) for c in cols) + "</tr>" for r in rows)
    figs = ""
    if good:
        success = [r for r in good if r["success_rate"] is not None]
        figs = ('<div class="grid">'
                + (_figure(_success_figure(success), "success rate per part",
                           "Monte Carlo success rate of each part (one marker per tool × "
                           "μ_c).") if success else "")
                + _figure(_scale_figure(good), "tolerated uncertainty against corner angle",
                          "Tolerated uncertainty scale s of each tier at the pushed corner "
                          "against its angle α (s >= 1: the uncertainty set fits).")
                + "</div>")
    ok = sum(1 for r in good if r["status"] == "ok")
    total = sum(r["seconds"] or 0.0 for r in rows)
    return ("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>pushplan sweep</title><style>{_CSS}</style></head><body>"
            "<h1>pushplan sweep</h1>"
            f'<p class="lead">{len(rows)} rows (part × tool × μ_c): {ok} planned ok, '
            f"{len(good) - ok} no-plan, {errors} with an error; {total:.1f} s of work.</p>"
            f"{figs}<h2>Rows</h2><div class=\"wide\"><table><tr>{head}</tr>{body}</table>"
            "</div><footer>docs/sweep.md explains every column.</footer></body></html>")
