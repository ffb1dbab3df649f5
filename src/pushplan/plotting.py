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

from .errors import MissingExtraError
from .geometry import Pose
from .mechanics.stage3 import Stage3Result, com_height, com_path, vertex_position

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from .mechanics.friction import FrictionAmbiguity
    from .sim.scene import PushOutcome, PushScene

__all__ = [
    "pyplot",
    "plot_com_path",
    "plot_com_height",
    "plot_stage3",
    "save_stage3_figure",
    "save_figure",
    "plot_friction_ambiguity",
    "plot_push_outcomes",
    "plot_fig13_14",
    "animate_push",
]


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
        a1.set_title("Figs. 9–10: CoM paths, failing tool and a better one")
        a2.set_title("ᴳT_y(ϑ): no minimum (Fig. 9) and with a better γ (Fig. 10)")
        a2.legend(fontsize=8)
    fig.tight_layout()
    return fig


def save_figure(fig: Any, path: str | os.PathLike[str], *, force: bool = False,
                field: str = "--plot", dpi: int = 120) -> None:
    """Save a Figure atomically; the format follows the file's suffix (default PNG)."""
    from .output import write_with

    fmt = os.path.splitext(str(path))[1].lstrip(".").lower() or "png"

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

        res = best_tool_rotation(Corner(r.alpha, r.com_part),
                                 Tool(r.finger_n, r.finger_m).rotated(-0.0))
        # r.finger_* are after γ; the search rotates them further by the found γ.
        if res.stage3.stable:
            better = res.stage3
    save_figure(plot_stage3(r, better), path, force=force)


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
                ax.add_patch(_circle(p, r, "0.2"))
            for p in f1:
                ax.add_patch(_circle(p, r, "0.6"))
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


def _circle(p: np.ndarray, r: float, color: str) -> Any:
    from matplotlib.patches import Circle

    return Circle((float(p[0]), float(p[1])), r, color=color, fill=False, lw=1.5)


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
