"""Figures of the paper drawn from pushplan's results (the ``plot`` extra).

matplotlib is imported only inside these functions, so ``import pushplan`` stays light.
Every ``plot_*`` function takes a result and an optional Axes and returns the Axes.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import InputError, MissingExtraError
from .geometry import Pose
from .mechanics.stage3 import Stage3Result, com_height, com_path, vertex_position

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from .capture_set import CaptureSet
    from .mechanics.friction import FrictionAmbiguity
    from .mechanics.stage2 import CaptureRegion
    from .part import Part
    from .planning import PushPlan
    from .sim.scene import PushOutcome, PushScene
    from .tool import Tool

__all__ = [
    "pyplot",
    "plot_com_path",
    "plot_com_height",
    "plot_stage3",
    "save_stage3_figure",
    "save_figure",
    "plot_capture_region",
    "plot_capture_set",
    "save_capture_figure",
    "paper_fig13_14_starts",
    "plot_uncertainty_set",
    "plot_push_world",
    "plot_rest_pose",
    "plot_wiggle_friction",
    "plot_monte_carlo",
    "save_plan_figures",
    "check_figure_path",
    "plan_figure_paths",
    "plan_figures",
    "plot_part",
    "plot_tool",
    "figure_png",
    "repr_png",
    "register_hooks",
    "plot_friction_ambiguity",
    "plot_push_outcomes",
    "plot_fig13_14",
    "animate_push",
]

#: The files :func:`save_plan_figures` writes.
_PLAN_FIGURES = ("fig4-capture-region.png", "push-world.png", "fig8-stage3.png")


def pyplot() -> Any:
    """matplotlib.pyplot with the non-interactive Agg backend, or MissingExtraError."""
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt
    except ImportError:
        raise MissingExtraError("plot", "matplotlib") from None
    return plt


def _axes(ax: Any) -> Any:
    if ax is None:
        plt = pyplot()
        _, ax = plt.subplots(figsize=(5, 4))
    return ax


def _xy(p: Any) -> tuple[float, float]:
    """A point as a pair of floats (for matplotlib's typed text/annotate)."""
    a = np.asarray(p, dtype=float)
    return float(a[0]), float(a[1])


def _theta_grid(r: Stage3Result, num: int = 400) -> np.ndarray:
    lo, hi = r.domain
    return np.linspace(lo, hi, num)


def plot_com_path(r: Stage3Result, ax: Axes | None = None, *, step_deg: float = 15.0,
                  label: str | None = None, color: str = "C0") -> Axes:
    """Fig. 8(a): the CoM path ᴳT(ϑ) of eq. (12) with a dot every ``step_deg``.

    The fingers are drawn as crosses and the part's two facets at rest (if stable) as lines.
    """
    ax = _axes(ax)
    lo, hi = r.domain
    if not (math.isfinite(lo) and hi > lo):
        ax.text(0.5, 0.5, f"status: {r.status.value}", ha="center", transform=ax.transAxes)
        return ax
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
    lo, hi = r.domain
    if not (math.isfinite(lo) and hi > lo):
        ax.text(0.5, 0.5, f"status: {r.status.value}", ha="center", transform=ax.transAxes)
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


def check_figure_path(path: str | os.PathLike[str], *, force: bool = False,
                      field: str = "--plot") -> str:
    """Check that a figure may be written to ``path`` before anything is drawn or written.

    The suffix must name a format matplotlib writes (none: PNG), the folder must exist and
    an existing file needs ``force``. Returns the format.
    """
    from .output import check_output_path

    fmt = os.path.splitext(str(path))[1].lstrip(".").lower() or "png"
    pyplot()
    from matplotlib.backend_bases import FigureCanvasBase

    known = FigureCanvasBase.get_supported_filetypes()
    if fmt not in known:
        raise InputError(field, str(path), "a figure file ending in ." + ", .".join(
            sorted(known)))
    check_output_path(path, force=force, field=field)
    return fmt


def plan_figure_paths(folder: str | os.PathLike[str], *, force: bool = False,
                      field: str = "--plot") -> list[str]:
    """The figure files :func:`save_plan_figures` writes into ``folder``, checked first.

    ``folder`` may be new (it is made when the figures are saved) but its parent must
    exist; figures already in it need ``force``.
    """
    from .output import check_output_path

    out = os.fspath(folder)
    if os.path.exists(out) and not os.path.isdir(out):
        raise InputError(field, out, "a folder")
    parent = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(parent):
        raise InputError(field, out, f"a folder in an existing folder ({parent!r} does not "
                         "exist)")
    names = [os.path.join(out, n) for n in _PLAN_FIGURES]
    if os.path.isdir(out):
        for n in names:
            check_output_path(n, force=force, field=field)
    return names


def save_figure(fig: Any, path: str | os.PathLike[str], *, force: bool = False,
                field: str = "--plot", dpi: int = 120) -> None:
    """Save a Figure atomically; the format follows the file's suffix (default PNG)."""
    from .output import write_with

    try:
        fmt = check_figure_path(path, force=force, field=field)
    except BaseException:
        pyplot().close(fig)
        raise

    def _w(tmp: Any) -> None:
        fig.savefig(tmp, format=fmt, dpi=dpi)

    try:
        write_with(path, _w, force=force, field=field)
    finally:
        pyplot().close(fig)


def save_stage3_figure(r: Stage3Result, path: str | os.PathLike[str], *,
                       force: bool = False) -> None:
    """Draw :func:`plot_stage3` to ``path``; a failing result gets the best γ beside it."""
    better = None
    if not r.stable:
        from .corner import Corner
        from .mechanics.symmetry import best_tool_rotation
        from .tool import Tool

        # r.finger_* are after γ; the search turns them further by the γ it finds.
        res = best_tool_rotation(Corner(r.alpha, r.com_part), Tool(r.finger_n, r.finger_m))
        if res.stage3.stable:
            better = res.stage3
    save_figure(plot_stage3(r, better), path, force=force)


def figure_png(fig: Any, *, dpi: int = 100) -> bytes:
    """A Figure as PNG bytes (the Figure is closed)."""
    import io

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=dpi)
    finally:
        pyplot().close(fig)
    return buf.getvalue()


def repr_png(draw: Any) -> bytes | None:
    """PNG bytes of what ``draw()`` plots (a Figure or an Axes), for Jupyter's
    ``_repr_png_``; None when matplotlib is not installed (Jupyter then shows the text)."""
    try:
        pyplot()
    except MissingExtraError:
        return None
    out = draw()
    fig = out.figure if hasattr(out, "figure") and not hasattr(out, "savefig") else out
    return figure_png(fig)


def register_hooks() -> None:
    """Register the results' ``.plot()`` and ``_repr_png_`` (:mod:`pushplan._display`):
    Fig. 4 for a capture region, Fig. 8 for stage 3, Fig. 11 for the friction ambiguity and
    the push in the world for a plan."""
    from . import _display
    from .mechanics.friction import FrictionAmbiguity
    from .mechanics.stage2 import CaptureRegion
    from .planning import PushPlan

    _display.plot.register(CaptureRegion, plot_capture_region)
    _display.plot.register(Stage3Result, plot_com_height)
    _display.plot.register(FrictionAmbiguity, plot_friction_ambiguity)
    _display.plot.register(PushPlan, plot_push_world)
    _display.repr_png.register(CaptureRegion,
                               lambda region: repr_png(lambda: plot_capture_region(region)))
    _display.repr_png.register(Stage3Result, lambda r: repr_png(lambda: plot_stage3(r)))


def plot_wiggle_friction(data: dict[str, Any]) -> Any:
    """Fig. 12 from :func:`pushplan.figures.figure_12`'s numbers; returns the Figure.

    (a) at one instant: the contact's velocity (sliding v_t along the facet, the finger's
    vertical v_z) and the friction force against it; (b) the in-plane share of the friction
    over a wiggle period.
    """
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    ins = data["instant"]
    mu = ins["mu_contact"]
    v = np.asarray(ins["velocity"], dtype=float)
    f = np.asarray(ins["friction"], dtype=float)
    kw: dict[str, Any] = {"arrowstyle": "->", "lw": 1.6}
    a1.plot([-1.2, 1.2], [0, 0], color="0.3", lw=3)
    a1.text(-1.15, -0.18, "facet (tangent t in the plane)", fontsize=8)
    a1.annotate("", xy=(1.0, 0.0), xytext=(0, 0), arrowprops={**kw, "color": "C0"})
    a1.text(0.55, 0.07, "v_t = r × ϑ̇", color="C0", fontsize=9)
    a1.annotate("", xy=(0.0, float(v[1]) / 3), xytext=(0, 0), arrowprops={**kw, "color": "C1"})
    a1.text(0.04, float(v[1]) / 3, "v_z (wiggle)", color="C1", fontsize=9)
    tip = v / float(np.hypot(*v)) * 1.1
    a1.annotate("", xy=_xy(tip), xytext=(0, 0), arrowprops={**kw, "color": "C2"})
    a1.text(float(tip[0]) + 0.03, float(tip[1]), "relative velocity", color="C2", fontsize=9)
    ft = f / mu * 0.9
    a1.annotate("", xy=_xy(ft), xytext=(0, 0), arrowprops={**kw, "color": "C3"})
    a1.text(float(ft[0]) - 0.5, float(ft[1]) - 0.12, "friction μ_c F_n", color="C3",
            fontsize=9)
    a1.plot([0, float(ft[0])], [float(ft[1]), float(ft[1])], ":", color="C3")
    a1.text(float(ft[0]) - 0.05, float(ft[1]) + 0.04,
            f"in the plane: {ins['in_plane_share']:.2f}", color="C3", fontsize=8, ha="right")
    a1.set_xlim(-1.3, 1.4)
    a1.set_ylim(-1.1, 1.2)
    a1.set_aspect("equal")
    a1.set_xticks([])
    a1.set_yticks([])
    a1.set_title(f"(a) at the contact: V/v_t = {ins['ratio']:g}, phase {ins['phase_deg']:g}°",
                 fontsize=10)
    ph = np.asarray(data["phase_deg"])
    for k, c in enumerate(data["curves"]):
        a2.plot(ph, c["share"], color=f"C{k}",
                label=f"V/v_t = {c['ratio']:g} (mean {c['mean']:.2f})")
    a2.set_xlabel("wiggle phase [deg]")
    a2.set_ylabel("in-plane friction / μ_c F_n")
    a2.set_ylim(0, 1.35)
    a2.set_xlim(0, 360)
    a2.legend(fontsize=8, loc="upper center", ncol=2)
    a2.set_title("(b) the friction left in the plane over a period", fontsize=10)
    fig.suptitle("Fig. 12: the forces at a contact with friction, fingers wiggled", fontsize=10)
    fig.tight_layout()
    return fig


def plot_friction_ambiguity(r: FrictionAmbiguity, theta: float | None = None) -> Any:
    """Fig. 11: the forces with finger friction, the friction cones, the lines u and v, and
    the interval of rest orientations (eq. 17).

    Left: the corner at orientation ``theta`` (default: the upper end of the interval,
    where a part turning clockwise comes to rest) between the fingers, the contact normals
    through the ICR, both friction cones, and the lines u and v along the push through the
    crossings of the like-sided cone edges; the CoM lies on v. Right: ᴳT_x(ϑ), the ICR's
    x and u(ϑ), v(ϑ) over the domain, with the interval where the CoM lies between u and v.
    Returns the matplotlib Figure.
    """
    from .mechanics.friction import contact_normals, rest_lines

    plt = pyplot()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6))
    lo_d, hi_d = r.domain
    if not (math.isfinite(lo_d) and hi_d > lo_d):
        ax.text(0.5, 0.5, f"status: {r.status.value}", ha="center", transform=ax.transAxes)
        return fig
    th = r.interval[1] if theta is None and math.isfinite(r.interval[1]) else \
        (theta if theta is not None else (lo_d + hi_d) / 2)
    n = np.asarray(r.finger_n)
    m = np.asarray(r.finger_m)
    c = vertex_position(th, r.alpha, n, m)
    t = com_path(th, r.alpha, r.com_part, n, m)
    n_m, n_n = contact_normals(th, r.alpha)
    reach = 1.3 * float(np.hypot(*(m - n))) + float(np.hypot(*r.com_part))
    for ang in (th, th + r.alpha):
        e = c + reach * np.array([math.cos(ang), math.sin(ang)])
        ax.plot([c[0], e[0]], [c[1], e[1]], color="0.3", lw=1.5)
    # The contact normals meet at the ICR.
    a_mat = np.column_stack([n_m, -n_n])
    try:
        s_icr = np.linalg.solve(a_mat, n - m)
        icr = m + s_icr[0] * n_m
    except np.linalg.LinAlgError:
        icr = None
    length = 0.9 * reach
    mu = r.mu_contact
    for p, nn, name in ((m, n_m, "M"), (n, n_n, "N")):
        tt = np.array([-nn[1], nn[0]])
        ax.plot([p[0], p[0] + length * nn[0]], [p[1], p[1] + length * nn[1]], "--",
                color="C0", lw=1)
        for sgn, style in ((1, "-"), (-1, "-")):
            d = nn + sgn * mu * tt
            d = d / np.hypot(*d)
            ax.plot([p[0], p[0] + length * d[0]], [p[1], p[1] + length * d[1]], style,
                    color="C1" if sgn > 0 else "C2", lw=1)
        ax.plot(*p, "ko", ms=6)
        ax.annotate(name, (float(p[0]), float(p[1])), textcoords="offset points",
                    xytext=(4, -12))
    u, v = rest_lines(th, r.alpha, n, m, mu)
    ylo = min(float(c[1]), float(n[1]), float(m[1])) - 5
    yhi = float(t[1]) + 0.4 * reach
    for x, name, col in ((float(u), "u", "C1"), (float(v), "v", "C2")):
        if math.isfinite(x):
            ax.plot([x, x], [ylo, yhi], ":", color=col, lw=1.5)
            ax.annotate(name, (x, yhi), textcoords="offset points", xytext=(2, -10),
                        color=col)
    if icr is not None and np.all(np.isfinite(icr)) and np.hypot(*(icr - t)) < 4 * reach:
        ax.plot(*icr, "x", color="C0", ms=8, label="ICR")
    ax.plot(*t, "*", color="C3", ms=12, label="CoM T")
    ax.annotate("", xy=(float(t[0]), float(t[1]) - 0.25 * reach),
                xytext=(float(t[0]), float(t[1])),
                arrowprops={"arrowstyle": "->", "color": "C3"})
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x_G")
    ax.set_ylabel("y_G (push)")
    ax.set_title(f"Fig. 11: ϑ = {math.degrees(th):.1f}°, μ_c = {mu:g}")
    ax.legend(fontsize=8, loc="upper left")
    grid = np.linspace(lo_d, hi_d, 400)
    uu, vv = rest_lines(grid, r.alpha, n, m, mu)
    uf, vf = rest_lines(grid, r.alpha, n, m, 0.0)
    tx = com_path(grid, r.alpha, r.com_part, n, m)[..., 0]
    deg = np.degrees(grid)
    bx.plot(deg, tx, color="C3", label="ᴳT_x(ϑ)")
    bx.plot(deg, uf, "--", color="C0", lw=1, label="ICR_x (μ_c = 0)")
    bx.plot(deg, uu, color="C1", lw=1, label="u")
    bx.plot(deg, vv, color="C2", lw=1, label="v")
    for a0, a1 in r.rest_set:
        bx.axvspan(math.degrees(a0), math.degrees(a1), color="0.85", zorder=0)
    if math.isfinite(r.theta_f):
        bx.axvline(math.degrees(r.theta_f), color="k", lw=1)
        bx.annotate(f"ϑ_f = {math.degrees(r.theta_f):.2f}°", (math.degrees(r.theta_f),
                    float(np.nanmin(tx))), textcoords="offset points", xytext=(4, 4),
                    fontsize=8)
    lo_i, hi_i = r.interval
    bx.set_title(f"rest where u <= ᴳT_x <= v: ϑ in [{math.degrees(lo_i):.1f}°, "
                 f"{math.degrees(hi_i):.1f}°]")
    bx.set_xlabel("ϑ [deg]")
    bx.set_ylabel("x_G")
    span = float(np.ptp(tx)) + 1.0
    bx.set_ylim(float(np.min(tx)) - span, float(np.max(tx)) + span)
    bx.legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_monte_carlo(plan: PushPlan, runs: Any) -> Any:
    """Monte Carlo pushes of a plan: each push's final orientation against its start, and
    the final position of the part's frame against the plan's prediction; one colour per
    engine (``runs``: :class:`pushplan.report.EngineRuns`). Returns the Figure.
    """
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for k, r in enumerate(runs):
        ok = np.asarray(r.success, dtype=bool)
        st, fi = np.asarray(r.starts), np.asarray(r.finals)
        col = f"C{k}"
        a1.plot(np.degrees(st[ok, 2]), np.degrees(fi[ok, 2]), "o", color=col, ms=4,
                label=f"{r.engine} ({ok.sum()}/{ok.size} succeeded)")
        if (~ok).any():
            a1.plot(np.degrees(st[~ok, 2]), np.degrees(fi[~ok, 2]), "x", color=col, ms=6)
        a2.plot(fi[ok, 0] - plan.final_pose.x, fi[ok, 1] - plan.final_pose.y, "o", color=col,
                ms=4, label=r.engine)
    a1.axhline(math.degrees(plan.final_pose.theta), color="0.4", ls="--", lw=1,
               label="predicted")
    a1.set_xlabel("start orientation θ [deg]")
    a1.set_ylabel("final orientation θ [deg]")
    a1.set_title("(a) final against start orientation", fontsize=10)
    a1.legend(fontsize=8)
    a2.axhline(0, color="0.7", lw=0.8)
    a2.axvline(0, color="0.7", lw=0.8)
    a2.set_xlabel("final x − predicted [mm]")
    a2.set_ylabel("final y − predicted [mm]")
    a2.set_title("(b) final position of the part frame", fontsize=10)
    a2.legend(fontsize=8)
    fig.tight_layout()
    return fig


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
    from .geometry import unit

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


def plot_conventions(ax: Axes | None = None, *, alpha: float = math.radians(100),
                     com: tuple[float, float] = (39.6, 30.2), theta: float = math.radians(35),
                     gamma: float = math.radians(15)) -> Axes:
    """The conventions figure: frames G and P, fingers N and M, ϑ, (η_T, ξ_T) and γ.

    Drawn with the stage-3 kinematics (eqs. 10–12), so the picture is a real configuration:
    the part touches both fingers at the orientation ``theta``.
    """
    from matplotlib.patches import Arc, FancyArrowPatch, Polygon

    from .geometry import rotate, unit

    ax = _axes(ax)
    n0, m0 = np.array([-28.5, -2.5]), np.array([29.4, -2.5])
    n, m = rotate(n0, gamma), rotate(m0, gamma)
    c = vertex_position(theta, alpha, n, m)
    um, un = unit(theta), unit(theta + alpha)
    far = 110.0
    part = Polygon([c, c + far * um, c + far * um + far * un, c + far * un], closed=True,
                   fc="0.92", ec="0.3", lw=1.2)
    ax.add_patch(part)
    t = c + rotate(com, theta)
    # Frame G.
    kw: dict[str, Any] = dict(arrowstyle="-|>", mutation_scale=12, lw=1.5)
    ax.add_patch(FancyArrowPatch((0, 0), (30, 0), color="k", **kw))
    ax.add_patch(FancyArrowPatch((0, 0), (0, 30), color="k", **kw))
    ax.text(24, 3, "x_G", fontsize=9)
    ax.text(-9, 31, "y_G (push)", fontsize=9)
    # Fingers at γ = 0 (faint) and after γ.
    ax.plot(*np.array([n0, m0]).T, "o", mfc="none", mec="0.6", ms=8)
    ax.plot(*np.array([n, m]).T, "o", color="C0", ms=8)
    ax.annotate("N (left)", (float(n[0]), float(n[1])), xytext=(-44, -14),
                textcoords="offset points", fontsize=9)
    ax.annotate("M (right)", (float(m[0]), float(m[1])), xytext=(6, -14),
                textcoords="offset points", fontsize=9)
    ax.add_patch(Arc((0, 0), 2 * float(np.hypot(*m0)), 2 * float(np.hypot(*m0)), theta1=-5,
                     theta2=math.degrees(gamma) - 5, color="C0", lw=1))
    ax.text(float(m[0]) + 3, float(m[1]) - 12, "γ > 0: counter-clockwise", color="C0",
            fontsize=8)
    # Frame P at C.
    ax.add_patch(FancyArrowPatch(tuple(c), tuple(c + 30 * um), color="C3", **kw))
    ax.add_patch(FancyArrowPatch(tuple(c), tuple(c + 30 * unit(theta + math.pi / 2)),
                                 color="C3", **kw))
    ax.text(*_xy(c + 33 * um), "x_P", color="C3", fontsize=9)
    ax.text(*_xy(c + 33 * unit(theta + math.pi / 2)), "y_P", color="C3", fontsize=9)
    ax.plot([c[0], c[0] + 35], [c[1], c[1]], ":", color="C3", lw=1)
    ax.add_patch(Arc(tuple(c), 40, 40, theta1=0, theta2=math.degrees(theta), color="C3"))
    ax.text(c[0] + 22, c[1] + 2, "ϑ", color="C3", fontsize=11)
    ax.add_patch(Arc(tuple(c), 24, 24, theta1=math.degrees(theta),
                     theta2=math.degrees(theta + alpha), color="0.3"))
    ax.text(*_xy(c + 15 * unit(theta + alpha / 2)), "α", fontsize=11)
    foot = c + com[0] * um
    ax.plot([c[0], foot[0], t[0]], [c[1], foot[1], t[1]], "--", color="C2", lw=1)
    ax.text(*_xy(c + 0.6 * com[0] * um + 7 * unit(theta - math.pi / 2)), "η_T", color="C2")
    ax.text(*_xy(0.5 * (foot + t) + 3 * um), "ξ_T", color="C2")
    ax.plot(*t, "*", color="C2", ms=12)
    ax.text(t[0] + 3, t[1] + 3, "T (CoM)", color="C2", fontsize=9)
    ax.plot(*c, "ks", ms=5)
    ax.text(c[0] + 3, c[1] - 8, "C (pushed vertex)", fontsize=9)
    ax.set_xlim(-70, 90)
    ax.set_ylim(-45, 95)
    ax.set_aspect("equal")
    ax.set_title("pushplan conventions: tool frame G, part frame P")
    ax.set_xlabel("mm")
    return ax


def plot_capture_region(region: CaptureRegion, ax: Axes | None = None, *,
                        frictionless: bool = True, color: str = "C0") -> Axes:
    """Fig. 4: the capture region in the (C_x, ϑ) plane (eqs. 2–7).

    The region for the region's μ_c is drawn solid and, with ``frictionless``, the region
    for μ_c = 0 dashed, as in the paper.

    A part's facets are finite (the paper's are not), and the region then pinches to a
    point where a facet lies along the push, at ϑ = 90° − α (N's facet) and ϑ = 90° (M's),
    drawn as dash-dotted lines: on one side the facet faces away and its finger passes
    beside the part; on the other the finger must land on the facet, whose width across
    the push, L |cos|, shrinks to nothing there (a finger passing beyond the facet's end
    would meet the outline, which eqs. 2–7 do not know). The pieces beyond those lines
    look detached; they are the starts where one finger misses the part.
    """
    ax = _axes(ax)
    sets = [(region, "-", f"μ_c = {region.mu_contact:g}")]
    if frictionless and region.mu_contact > 0:
        sets.append((region.frictionless(), "--", "μ_c = 0"))
    for reg, style, label in sets:
        for k, poly in enumerate(reg.polygons()):
            ax.plot(poly[:, 0], np.degrees(poly[:, 1]), style, color=color,
                    label=label if k == 0 else None)
    lo, hi = region.theta_range
    pinch = [(0.5 * math.pi - region.alpha, region.reach_n[1]),
             (0.5 * math.pi, region.reach_m[1])]
    shown = False
    for th, length in pinch:
        if math.isfinite(length) and lo < th < hi:
            ax.axhline(math.degrees(th), color="0.5", lw=0.8, ls="-.",
                       label=None if shown else "facet along the push (pinch)")
            shown = True
    ax.axvline(region.finger_n[0], color="0.6", lw=0.8, ls=":")
    ax.axvline(region.finger_m[0], color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("C_x [mm]")
    ax.set_ylabel("ϑ [deg]")
    ax.set_title("Fig. 4: the capture region of stage 2")
    ax.legend(fontsize=8)
    return ax


def paper_fig13_14_starts(cs: CaptureSet) -> dict[str, list[tuple[float, float]]]:
    """The starts of the paper's Figs. 13 (ϑ0 = 20°, 44°, 81°) and 14 (23°, 67°, 87°) in
    the set's (C_x, ϑ0): the vertex where both fingers would meet the facets together
    (eq. 10), as :func:`pushplan.sim.corner_scene.corner_scene` places them."""
    out: dict[str, list[tuple[float, float]]] = {}
    n, m = np.asarray(cs.finger_n), np.asarray(cs.finger_m)
    for fig, degs in (("Fig. 13", (20.0, 44.0, 81.0)), ("Fig. 14", (23.0, 67.0, 87.0))):
        pts = []
        for d in degs:
            th = math.radians(d)
            pts.append((float(vertex_position(th, cs.alpha, n, m)[0]), th))
        out[fig] = pts
    return out


def plot_capture_set(cs: CaptureSet, ax: Axes | None = None, *,
                     plan: PushPlan | None = None, part: Part | None = None,
                     starts: dict[str, list[tuple[float, float]]] | None = None) -> Axes:
    """Fig. 4 with the capture set's three tiers (``docs/capture.md``).

    Each grid start is a cell coloured by the largest tier that holds it (simulated,
    guaranteed, analytic: eqs. 2–7), in the (C_x, ϑ0) of the real vertex. With ``plan``
    (and its ``part``), the plan's uncertainty band is drawn on it; ``starts`` adds marked
    starts (e.g. :func:`paper_fig13_14_starts`).
    """
    from matplotlib.colors import ListedColormap

    ax = _axes(ax)
    vx = np.asarray(cs.vertex_x)
    th = np.degrees(np.asarray(cs.theta))
    code = (cs.tier("simulated").astype(int) + cs.tier("guaranteed").astype(int)
            + cs.tier("analytic").astype(int))
    # 0 none, 1 simulated only, 2 + guaranteed (or analytic), 3 all three.
    level = np.where(cs.tier("guaranteed") & cs.tier("simulated"), 3,
                     np.where(cs.tier("analytic") & cs.tier("simulated"), 2,
                              np.where(cs.tier("simulated"), 1,
                                       np.where(code > 0, 4, 0))))
    cmap = ListedColormap(["white", "#a6cee3", "#1f78b4", "#08306b", "#fb9a99"])

    def edges(c: np.ndarray) -> np.ndarray:
        mid = 0.5 * (c[1:] + c[:-1])
        return np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]])

    ax.pcolormesh(edges(vx), edges(th), level, cmap=cmap, vmin=-0.5, vmax=4.5,
                  shading="flat")
    from matplotlib.patches import Patch

    handles: list[Any] = [Patch(color="#a6cee3", label=f"simulated ({cs.count('simulated')})"),
               Patch(color="#1f78b4", label=f"analytic, eqs. 2-7 ({cs.count('analytic')})"),
               Patch(color="#08306b", label=f"guaranteed ({cs.count('guaranteed')})")]
    if np.any(level == 4):
        handles.append(Patch(color="#fb9a99", label="proven but not simulated"))
    ax.axvline(cs.finger_n[0], color="0.5", lw=0.8, ls=":")
    ax.axvline(cs.finger_m[0], color="0.5", lw=0.8, ls=":")
    ax.axhline(math.degrees(cs.theta_f), color="C2", lw=0.8, ls="--")
    if plan is not None and part is not None:
        from .geometry import rotate

        pc = part.corner(plan.corner_index, plan.finger_radius)
        ex, ey, et = plan.uncertainty
        u = np.array([math.sin(plan.psi), -math.cos(plan.psi)])
        tt = plan.pose.theta + np.linspace(-et, et, 61)
        c = (rotate(np.asarray(pc.vertex), tt) + np.array([plan.pose.x, plan.pose.y])
             - np.asarray(plan.path_start)) @ u
        w = ex * abs(u[0]) + ey * abs(u[1])
        vt = np.degrees(tt + pc.frame.theta - plan.psi + math.pi / 2)
        ax.plot(np.concatenate([c - w, (c + w)[::-1], [c[0] - w]]),
                np.concatenate([vt, vt[::-1], [vt[0]]]), color="C3", lw=1.5)
        handles.append(Patch(color="C3", label="uncertainty band"))
    markers = iter(("o", "s", "^", "D"))
    for label, pts in (starts or {}).items():
        arr = np.asarray(pts, dtype=float)
        h = ax.plot(arr[:, 0], np.degrees(arr[:, 1]), next(markers, "o"), color="C1",
                    mfc="none", ms=7, label=f"{label} starts")[0]
        handles.append(h)
    ax.set_xlabel("C_x, the vertex across the push [mm]")
    ax.set_ylabel("ϑ0 [deg]")
    ax.set_title(f"Capture set: corner {cs.corner_index} (α = {math.degrees(cs.alpha):.0f}°), "
                 f"μ_c = {cs.mu_contact:g}")
    ax.legend(handles=handles, fontsize=7, loc="upper right")
    return ax


def save_capture_figure(cs: CaptureSet, part: Part, path: str | os.PathLike[str], *,
                        force: bool = False, plan: PushPlan | None = None,
                        field: str = "--plot") -> None:
    """Draw :func:`plot_capture_set` to ``path`` (the paper's Fig. 13/14 starts for a
    90° corner such as Table I row 5's)."""
    fig = pyplot().figure(figsize=(7.5, 6))
    ax = fig.add_subplot(111)
    starts = paper_fig13_14_starts(cs) if abs(math.degrees(cs.alpha) - 90) < 1e-6 else None
    plot_capture_set(cs, ax, plan=plan, part=part, starts=starts)
    fig.tight_layout()
    save_figure(fig, path, force=force, field=field)


def _plan_geometry(plan: PushPlan, part: Part, tool: Tool) -> tuple[Any, Any]:
    from .mechanics.stage2 import capture_region

    pc = part.corner(plan.corner_index, tool.finger_radius)
    reg = capture_region(pc, tool.with_rotation(plan.gamma), plan.mu_contact)
    return pc, reg


def plot_uncertainty_set(plan: PushPlan, part: Part, ax: Axes | None = None, *,
                         color: str = "C3", num: int = 61) -> Axes:
    """The plan's uncertainty set mapped exactly into (C_x, ϑ) of the chosen corner
    (:func:`pushplan.planning.uncertainty_band`)."""
    from .planning import uncertainty_band

    ax = _axes(ax)
    xs, ys = uncertainty_band(plan, part, num)
    ax.plot(xs, ys, color=color, lw=1.5, label="uncertainty set")
    ax.plot(*plan.nominal[:1], math.degrees(plan.nominal[1]), "+", color=color, ms=10)
    ax.legend(fontsize=8)
    return ax


def plot_push_world(plan: PushPlan, part: Part | None = None, ax: Axes | None = None) -> Axes:
    """The part and the tool at the start and at the end of the push, in the world frame.

    Without ``part`` (a plan does not hold the outline) the part's body frame B is drawn at
    its start and final poses instead of its outline.
    """
    from .geometry import Pose

    ax = _axes(ax)
    if part is not None:
        outline = part.vertices
        closed = np.vstack([outline, outline[:1]])
        ex, ey, et = plan.uncertainty
        for dth in (-et, et):
            p = Pose(plan.pose.x, plan.pose.y, plan.pose.theta + dth).apply(closed)
            ax.plot(p[:, 0], p[:, 1], color="0.75", lw=0.8)
        start = plan.pose.apply(closed)
        end = plan.final_pose.apply(closed)
        ax.fill(start[:, 0], start[:, 1], color="C0", alpha=0.25, label="part at the start")
        ax.fill(end[:, 0], end[:, 1], color="C2", alpha=0.35, label="part at the end")
        _holes(part, ax, plan.pose, color="C0")
        _holes(part, ax, plan.final_pose, color="C2")
        for pose, col in ((plan.pose, "C0"), (plan.final_pose, "C2")):
            t = pose.apply(np.asarray(part.com))
            ax.plot(t[0], t[1], "*", color=col, ms=9)
    else:
        size = max(20.0, 0.1 * plan.push_distance if math.isfinite(plan.push_distance)
                   else 20.0)
        for pose, col, label in ((plan.pose, "C0", "part frame B at the start"),
                                 (plan.final_pose, "C2", "part frame B at the end")):
            o = np.array([pose.x, pose.y])
            for ang in (pose.theta, pose.theta + math.pi / 2):
                tip = o + size * np.array([math.cos(ang), math.sin(ang)])
                ax.annotate("", xy=_xy(tip), xytext=_xy(o),
                            arrowprops={"arrowstyle": "->", "color": col, "lw": 1.5})
            ax.plot(*o, "o", color=col, ms=4, label=label)
    r = max(plan.finger_radius, 1.0)
    for travelled, col in ((0.0, "C0"), (plan.push_distance, "C2")):
        if not math.isfinite(travelled):
            continue
        fingers = np.asarray(plan.fingers_world(travelled), dtype=float)
        for f in fingers:
            ax.add_patch(_circle((float(f[0]), float(f[1])), r, col))
            ax.plot(float(f[0]), float(f[1]), "o", color=col, ms=5, mfc="none")
        if travelled == 0.0:  # N and M at the start, each outside its disc
            for f, name in zip(fingers, ("N", "M"), strict=True):
                _finger_label(ax, f, r, name, fingers.mean(axis=0), color=col)
    s, e = np.asarray(plan.path_start), np.asarray(plan.path_end)
    if np.all(np.isfinite(e)):
        ax.annotate("", xy=(float(e[0]), float(e[1])), xytext=(float(s[0]), float(s[1])),
                    arrowprops={"arrowstyle": "->", "color": "k", "lw": 1})
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"push of corner {plan.corner_index}: ψ = {math.degrees(plan.psi):.1f}°, "
                 f"γ = {math.degrees(plan.gamma):.1f}°, {plan.push_distance:.0f} mm")
    ax.legend(fontsize=8, loc="best")
    return ax


def _circle(centre: Any, radius: float, color: str, *, fill: bool = True) -> Any:
    pyplot()
    from matplotlib.patches import Circle

    if fill:
        return Circle(_xy(centre), radius, color=color)
    return Circle(_xy(centre), radius, color=color, fill=False, lw=1.5)


def _holes(part: Part, ax: Any, pose: Pose | None = None, *, color: str = "C0",
           label: str | None = None) -> list[Any]:
    """The part's round holes (``Part.holes``, in B) as white discs with an edge, moved by
    ``pose`` (B in the world) if given; returns the patches."""
    out = []
    for k, (centre, radius) in enumerate(part.holes):
        c = np.asarray(centre, dtype=float) if pose is None else pose.apply(np.asarray(centre))
        patch = _circle(_xy(c), radius, color, fill=False)
        patch.set_facecolor("white")
        patch.set_fill(True)
        patch.set_zorder(2.5)
        if k == 0 and label:
            patch.set_label(label)
        out.append(ax.add_patch(patch))
    return out


def _finger_label(ax: Any, centre: Any, radius: float, name: str, away: Any, *,
                  color: str = "k", gap_points: float = 3.0) -> Any:
    """Label a finger disc outside it: at the disc's edge on the side facing away from
    ``away`` (the other finger, or the midpoint of both), ``gap_points`` further out, the
    text's near edge there. Returns the Annotation."""
    c = np.asarray(centre, dtype=float)
    d = c - np.asarray(away, dtype=float)
    n = float(np.hypot(*d))
    d = d / n if n > 0 else np.array([0.0, 1.0])
    ha = "left" if d[0] > 0.38 else "right" if d[0] < -0.38 else "center"
    va = "bottom" if d[1] > 0.38 else "top" if d[1] < -0.38 else "center"
    return ax.annotate(name, _xy(c + radius * d), textcoords="offset points",
                       xytext=(float(gap_points * d[0]), float(gap_points * d[1])),
                       ha=ha, va=va, color=color, fontweight="bold")


def plot_part(part: Part, ax: Axes | None = None, *, pushed: int | None = None) -> Axes:
    """The part in its body frame B: the outline with its holes and its vertex numbers (as
    in the file), the centre of mass, and the pushed corner if given."""
    ax = _axes(ax)
    v = part.vertices
    closed = np.vstack([v, v[:1]])
    ax.fill(closed[:, 0], closed[:, 1], color="C0", alpha=0.2)
    ax.plot(closed[:, 0], closed[:, 1], color="C0", lw=1.2)
    _holes(part, ax, label=f"holes ({len(part.holes)})")
    centre = v.mean(axis=0)
    for k, p in enumerate(v):
        out = p - centre
        out = out / max(float(np.hypot(*out)), 1e-12)
        ax.annotate(str(part.source_index[k]), _xy(p), textcoords="offset points",
                    xytext=(float(8 * out[0]) - 3, float(8 * out[1]) - 3), fontsize=8)
    if pushed is not None:
        c = v[part.source_index.index(pushed)]
        ax.plot(*c, "o", color="C3", ms=8, mfc="none", mew=2, label=f"pushed corner {pushed}")
    ax.plot(*part.com, "*", color="C2", ms=11, label="centre of mass")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x_B [mm]")
    ax.set_ylabel("y_B [mm]")
    ax.set_title(f"part {part.name}", fontsize=10)
    ax.legend(fontsize=7, loc="best")
    return ax


def plot_tool(tool: Tool, ax: Axes | None = None, *, gamma: float | None = None) -> Axes:
    """The tool in its frame G: the fingers at γ = 0 and, if given, after the rotation γ."""
    ax = _axes(ax)
    r = max(tool.finger_radius, 0.8)
    base = tool.with_rotation(0.0)
    sets = [(base, "0.6", "γ = 0")]
    if gamma is not None:
        sets.append((tool.with_rotation(gamma), "C0", f"γ = {math.degrees(gamma):.1f}°"))
    for t, col, label in sets:
        mid = 0.5 * (np.asarray(t.n, dtype=float) + np.asarray(t.m, dtype=float))
        for k, (f, name) in enumerate(((t.n, "N"), (t.m, "M"))):
            ax.add_patch(_circle(_xy(f), r, col))
            # Outside the disc, away from the other finger: a 5 mm disc hid a label put a
            # fixed number of points from the centre.
            _finger_label(ax, f, r, name, mid, color=col)
            if k == 0:
                ax.plot([], [], "o", color=col, label=label)
    span = max(abs(float(base.m[0] - base.n[0])), 10.0)
    ax.annotate("", xy=(0.0, 0.4 * span), xytext=(0.0, 0.0),
                arrowprops={"arrowstyle": "->", "color": "k"})
    ax.text(2.0, 0.3 * span, "y_G (push)", fontsize=8)
    ax.plot(0, 0, "k+", ms=8)
    ax.set_xlim(-0.8 * span, 0.8 * span)
    ax.set_ylim(-0.4 * span, 0.5 * span)
    ax.set_aspect("equal")
    ax.set_xlabel("x_G [mm]")
    ax.set_ylabel("y_G [mm]")
    ax.set_title("tool: fingers N (left), M (right)", fontsize=10)
    ax.legend(fontsize=7, loc="lower right")
    return ax


def plan_figures(plan: PushPlan, part: Part, tool: Tool) -> dict[str, Any]:
    """The plan's figures as matplotlib Figures, by file stem: ``fig4-capture-region`` (Fig. 4
    with the uncertainty set), ``push-world`` (the push in the world) and ``fig8-stage3``."""
    from .mechanics.stage3 import analyze_stage3

    plt = pyplot()
    pc, reg = _plan_geometry(plan, part, tool)
    figs: dict[str, Any] = {}
    fig, ax = plt.subplots(figsize=(6, 4.5))
    plot_capture_region(reg, ax)
    plot_uncertainty_set(plan, part, ax)
    figs["fig4-capture-region"] = fig
    fig, ax = plt.subplots(figsize=(7, 6))
    plot_push_world(plan, part, ax)
    figs["push-world"] = fig
    r = analyze_stage3(pc.corner, tool.with_rotation(plan.gamma))
    figs["fig8-stage3"] = plot_stage3(r)
    return figs


def save_plan_figures(plan: PushPlan, part: Part, tool: Tool,
                      folder: str | os.PathLike[str], *, force: bool = False) -> list[str]:
    """Draw Fig. 4 with the uncertainty set, the world-frame push and Fig. 8 into ``folder``.

    Returns the paths written: ``fig4-capture-region.png``, ``push-world.png`` and
    ``fig8-stage3.png``.
    """
    names = plan_figure_paths(folder, force=force)
    try:
        os.makedirs(os.fspath(folder), exist_ok=True)
    except OSError as exc:
        raise InputError("--plot", os.fspath(folder),
                         f"a folder that can be made ({exc.strerror})") from None
    figs = plan_figures(plan, part, tool)
    stems = ("fig4-capture-region", "push-world", "fig8-stage3")
    for stem, name in zip(stems, names, strict=True):
        save_figure(figs[stem], name, force=force)
    return names


def _outline_world(scene: PushScene, pose: Pose) -> np.ndarray:
    pts = np.asarray(scene.outline, dtype=float)
    w = pose.apply(pts)
    return np.vstack([w, w[:1]])


def plot_push_outcomes(scenes: Sequence[PushScene], outcomes: Sequence[PushOutcome],
                       ax: Axes | None = None, *, title: str | None = None,
                       labels: Sequence[str] | None = None) -> Axes:
    """Figs. 13–14: the part's outline at the start (dashed) and the end (solid) of each
    push, overlaid, with the tool at the start and the push direction.

    Parameters
    ----------
    scenes, outcomes : sequences of the same length
        The pushes (one initial pose each) and what the simulator returned.
    labels : sequence of str, optional
        Numbers at the initial outlines (default 1, 2, 3, …).
    """
    ax = _axes(ax)
    for i, (sc, out) in enumerate(zip(scenes, outcomes, strict=True)):
        col = f"C{i % 10}"
        start = _outline_world(sc, sc.part_pose)
        end = _outline_world(sc, out.final_pose)
        ax.plot(start[:, 0], start[:, 1], "--", color=col, lw=1)
        ax.plot(end[:, 0], end[:, 1], "-", color=col, lw=1.5)
        lab = labels[i] if labels is not None else str(i + 1)
        cen = start[:-1].mean(axis=0)
        ax.annotate(lab, (float(cen[0]), float(cen[1])), color=col, ha="center",
                    va="center", fontsize=10, weight="bold")
        if i == 0:
            f0 = sc.fingers_world(0.0)
            f1 = sc.fingers_world(sc.push_distance)
            r = max(sc.finger_radius, 1.0)
            for p in f0:
                ax.add_patch(_circle(p, r, "0.2", fill=False))
            for p in f1:
                ax.add_patch(_circle(p, r, "0.6", fill=False))
            mid = f0.mean(axis=0)
            d = np.array([math.cos(sc.push_direction), math.sin(sc.push_direction)])
            arrow = 0.25 * sc.push_distance
            ax.annotate("", xy=(float(mid[0] + arrow * d[0]), float(mid[1] + arrow * d[1])),
                        xytext=(float(mid[0]), float(mid[1])),
                        arrowprops={"arrowstyle": "->", "lw": 1.5})
    spread = [math.degrees(o.final_pose.theta) for o in outcomes]
    if spread:
        dth = max(spread) - min(spread)
        ax.text(0.02, 0.02, f"Δϑ_f = {dth:.2f}°", transform=ax.transAxes, fontsize=9)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    if title:
        ax.set_title(title)
    return ax


def plot_fig13_14(without: tuple[Sequence[PushScene], Sequence[PushOutcome]],
                  with_wiggle: tuple[Sequence[PushScene], Sequence[PushOutcome]]) -> Any:
    """Figs. 13 and 14 side by side: the same push without and with wiggling.

    Returns the matplotlib Figure.
    """
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 5))
    plot_push_outcomes(*without, ax=a1, title="Fig. 13: without wiggling")
    plot_push_outcomes(*with_wiggle, ax=a2, title="Fig. 14: with wiggling")
    fig.tight_layout()
    return fig


def animate_push(scene: PushScene, outcome: PushOutcome, path: str | os.PathLike[str], *,
                 force: bool = False, fps: int = 15, frames: int = 60) -> None:
    """Write a GIF of one push (needs the ``plot`` extra: matplotlib and pillow).

    ``outcome`` must carry the trajectory (simulate with ``record=True``). Frames are
    spaced evenly in tool travel; the part's outline, the fingers and the trace of the
    CoM are drawn.
    """
    from .output import write_with

    if not outcome.travel:
        from .errors import InputError

        raise InputError("outcome.travel", (), "a recorded trajectory (record=True)")
    plt = pyplot()
    try:
        from matplotlib.animation import FuncAnimation, PillowWriter
    except ImportError:  # pragma: no cover
        raise MissingExtraError("plot", "pillow") from None
    trav = np.asarray(outcome.travel)
    poses = np.asarray(outcome.poses)
    grid = np.linspace(0.0, float(trav[-1]), max(int(frames), 2))
    # Interpolate the pose at each frame (θ unwrapped).
    th = np.unwrap(poses[:, 2])
    px = np.interp(grid, trav, poses[:, 0])
    py = np.interp(grid, trav, poses[:, 1])
    pt = np.interp(grid, trav, th)
    com = np.array([Pose(float(a), float(b), float(c)).apply(scene.com)
                    for a, b, c in zip(px, py, pt, strict=True)])
    outl = [_outline_world(scene, Pose(float(a), float(b), float(c)))
            for a, b, c in zip(px, py, pt, strict=True)]
    fing = [scene.fingers_world(float(s)) for s in grid]
    allp = np.vstack(outl + fing)
    fig, ax = plt.subplots(figsize=(5, 5))
    pad = 10.0
    ax.set_xlim(float(allp[:, 0].min()) - pad, float(allp[:, 0].max()) + pad)
    ax.set_ylim(float(allp[:, 1].min()) - pad, float(allp[:, 1].max()) + pad)
    ax.set_aspect("equal")
    (part_line,) = ax.plot([], [], "-", color="C0")
    (trace,) = ax.plot([], [], ":", color="C3", lw=1)
    (fingers,) = ax.plot([], [], "ko", ms=6)
    text = ax.text(0.02, 0.95, "", transform=ax.transAxes, fontsize=8)
    ax.set_title("quasi-static push")

    def draw(i: int) -> tuple[Any, ...]:
        o = outl[i]
        part_line.set_data(o[:, 0], o[:, 1])
        trace.set_data(com[: i + 1, 0], com[: i + 1, 1])
        fingers.set_data(fing[i][:, 0], fing[i][:, 1])
        text.set_text(f"travel {grid[i]:.1f}, ϑ = {math.degrees(pt[i]):.2f}°")
        return part_line, trace, fingers, text

    anim = FuncAnimation(fig, draw, frames=len(grid), blit=False)

    def _w(tmp: Any) -> None:
        anim.save(str(tmp), writer=PillowWriter(fps=fps))

    try:
        write_with(path, _w, force=force, field="animation")
    finally:
        plt.close(fig)
