"""Simulated pushes: the outlines before and after (Figs. 13–14), an animation of one push,
and Monte Carlo pushes of a plan against its prediction."""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import MissingExtraError
from ..geometry import Pose
from ._common import _axes, _circle, pyplot

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..planning import PushPlan
    from ..sim.scene import PushOutcome, PushScene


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
    from ..output import write_with

    if not outcome.travel:
        from ..errors import InputError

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
