"""Stage 3 (eqs. 10–15): the CoM path and its height (Fig. 8), a failing tool beside a
better one (Figs. 9–10), and the part at rest between the fingers (Fig. 7)."""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any

import numpy as np

from ..mechanics.stage3 import Stage3Result, com_height, com_path, vertex_position
from ._common import _axes, _xy, pyplot, save_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes


def _theta_grid(r: Stage3Result, num: int = 400) -> np.ndarray:
    lo, hi = r.domain
    return np.linspace(lo, hi, num)


def _no_domain(r: Stage3Result, ax: Any) -> bool:
    """True, with the status written on ``ax``, when ``r`` has no domain to draw over."""
    lo, hi = r.domain
    if math.isfinite(lo) and hi > lo:
        return False
    ax.text(0.5, 0.5, f"status: {r.status.value}", ha="center", transform=ax.transAxes)
    return True


def plot_com_path(r: Stage3Result, ax: Axes | None = None, *, step_deg: float = 15.0,
                  label: str | None = None, color: str = "C0") -> Axes:
    """Fig. 8(a): the CoM path ᴳT(ϑ) of eq. (12) with a dot every ``step_deg``.

    The fingers are drawn as crosses and the part's two facets at rest (if stable) as lines.
    """
    ax = _axes(ax)
    if _no_domain(r, ax):
        return ax
    lo, hi = r.domain
    th = _theta_grid(r)
    path = com_path(th, r.alpha, r.com_part, r.finger_n, r.finger_m)
    ax.plot(path[:, 0], path[:, 1], color=color, label=label or "ᴳT(ϑ)")
    dots = np.arange(math.ceil(math.degrees(lo) / step_deg) * step_deg, math.degrees(hi) + 1e-9,
                     step_deg)
    if dots.size:
        pd = com_path(np.radians(dots), r.alpha, r.com_part, r.finger_n, r.finger_m)
        ax.plot(pd[:, 0], pd[:, 1], "o", color=color, ms=4)
    ends = com_path(np.array([lo, hi]), r.alpha, r.com_part, r.finger_n, r.finger_m)
    ax.annotate("ϑ_l", (float(ends[0, 0]), float(ends[0, 1])), textcoords="offset points",
                xytext=(6, 2), fontsize=8)
    ax.annotate("ϑ_h", (float(ends[1, 0]), float(ends[1, 1])), textcoords="offset points",
                xytext=(-18, 2), fontsize=8)
    fn, fm = np.asarray(r.finger_n), np.asarray(r.finger_m)
    ax.plot([fn[0], fm[0]], [fn[1], fm[1]], "kx", ms=8)
    ax.annotate("N", (float(fn[0]), float(fn[1])), textcoords="offset points", xytext=(-10, -12))
    ax.annotate("M", (float(fm[0]), float(fm[1])), textcoords="offset points", xytext=(4, -12))
    if r.stable:
        c = vertex_position(r.theta_f, r.alpha, fn, fm)
        reach = 1.4 * float(np.hypot(*(fm - fn))) + float(np.hypot(*r.com_part))
        for ang in (r.theta_f, r.theta_f + r.alpha):
            e = c + reach * np.array([math.cos(ang), math.sin(ang)])
            ax.plot([c[0], e[0]], [c[1], e[1]], color="0.4", lw=1)
        ax.plot(*r.com, "*", color="C3", ms=10, label="CoM at rest")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x_G [mm]")
    ax.set_ylabel("y_G [mm]")
    ax.set_title(f"(a) CoM path ᴳT(ϑ), a dot every {step_deg:g}°")
    return ax


def plot_com_height(r: Stage3Result, ax: Axes | None = None, *, label: str | None = None,
                    color: str = "C0") -> Axes:
    """Fig. 8(b): ᴳT_y(ϑ) of eq. (13) over the domain, the minimum ϑ_f marked."""
    ax = _axes(ax)
    if _no_domain(r, ax):
        return ax
    th = _theta_grid(r)
    ty = com_height(th, r.alpha, r.com_part, r.finger_n, r.finger_m)
    ax.plot(np.degrees(th), ty, color=color,
            label=label or f"γ = {math.degrees(r.gamma):.1f}°")
    if r.stable:
        ax.plot(math.degrees(r.theta_f), r.com[1], "o", color="C3")
        ax.annotate(f"ϑ_f = {math.degrees(r.theta_f):.2f}°", (math.degrees(r.theta_f), r.com[1]),
                    textcoords="offset points", xytext=(0, -14), ha="center", fontsize=8)
    ax.set_xlabel("ϑ [deg]")
    ax.set_ylabel("ᴳT_y [mm]")
    ax.set_title(f"(b) ᴳT_y(ϑ), d = {r.symmetry:.2f} mm")
    return ax


def plot_stage3(r: Stage3Result, better: Stage3Result | None = None) -> Any:
    """Fig. 8 for a stable result; Figs. 9–10 (failure beside a better tool) otherwise.

    Returns the matplotlib Figure.
    """
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    plot_com_path(r, a1)
    plot_com_height(r, a2)
    if better is not None:
        plot_com_path(better, a1, color="C2", label=f"γ = {math.degrees(better.gamma):.1f}°")
        plot_com_height(better, a2, color="C2")
        a1.set_title("Figs. 9–10: CoM paths, failing tool and a better one", fontsize=10)
        a2.set_title("ᴳT_y(ϑ): no minimum (Fig. 9), a better γ (Fig. 10)", fontsize=10)
        a2.legend(fontsize=8)
    fig.tight_layout()
    return fig


def save_stage3_figure(r: Stage3Result, path: str | os.PathLike[str], *,
                       force: bool = False) -> None:
    """Draw :func:`plot_stage3` to ``path``; a failing result gets the best γ beside it."""
    better = None
    if not r.stable:
        from ..corner import Corner
        from ..mechanics.symmetry import best_tool_rotation
        from ..tool import Tool

        # r.finger_* are after γ; the search turns them further by the γ it finds.
        res = best_tool_rotation(Corner(r.alpha, r.com_part), Tool(r.finger_n, r.finger_m))
        if res.stage3.stable:
            better = res.stage3
    save_figure(plot_stage3(r, better), path, force=force)


def plot_rest_pose(r: Stage3Result, outline: Any, icr: Any, ax: Axes | None = None, *,
                   color: str = "C0") -> Axes:
    """Fig. 7: the part at ϑ_f between the fingers, the contact normals, the ICR and the
    line along the push through it, on which the CoM lies (eq. 9 with r = 0).

    Parameters
    ----------
    r : Stage3Result
        A stable result (fingers after γ).
    outline : array_like, shape (n, 2)
        The part's outline in G at rest.
    icr : (x, y)
        The instantaneous centre of rotation in G.
    """
    from ..geometry import unit

    ax = _axes(ax)
    poly = np.asarray(outline, dtype=float)
    closed = np.vstack([poly, poly[:1]])
    ax.fill(closed[:, 0], closed[:, 1], color=color, alpha=0.2)
    ax.plot(closed[:, 0], closed[:, 1], color=color, lw=1.2)
    fn, fm = np.asarray(r.finger_n), np.asarray(r.finger_m)
    q = np.asarray(icr, dtype=float)
    for f, nrm, name in ((fm, unit(r.theta_f + math.pi / 2), "M"),
                         (fn, unit(r.theta_f + r.alpha - math.pi / 2), "N")):
        far = f + nrm * float(np.dot(q - f, nrm)) * 1.15
        ax.plot([f[0], far[0]], [f[1], far[1]], "--", color="0.35", lw=1)
        ax.plot(*f, "ko", ms=6)
        ax.annotate(name, _xy(f), textcoords="offset points", xytext=(4, -12))
    ys = [float(min(fn[1], fm[1], q[1])) - 10, float(max(q[1], np.max(poly[:, 1])))]
    ax.plot([q[0], q[0]], ys, ":", color="C3", lw=1.2, label="push line through the ICR")
    ax.plot(*q, "s", color="C3", ms=6, label="ICR")
    ax.plot(*r.com, "*", color="C2", ms=12, label="CoM")
    ax.annotate("", xy=(float(q[0]) + 12, ys[0] + 25), xytext=(float(q[0]) + 12, ys[0]),
                arrowprops={"arrowstyle": "->", "color": "k"})
    ax.text(float(q[0]) + 14, ys[0] + 5, "push", fontsize=8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x_G [mm]")
    ax.set_ylabel("y_G [mm]")
    ax.legend(fontsize=7, loc="upper right")
    return ax
