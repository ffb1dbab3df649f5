"""The push in the world: the part and the tool as files give them, the push of a plan from
start to end, the plan's figure files, and the conventions figure (frames G and P)."""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError
from ..geometry import Pose
from ..mechanics.stage3 import vertex_position
from ._common import _axes, _circle, _xy, pyplot, save_figure
from .regions import capture_set_figure, plot_capture_region, plot_uncertainty_set
from .stage3 import plot_stage3

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..capture_set import CaptureSet
    from ..part import Part
    from ..planning import PushPlan
    from ..tool import Tool


#: The files :func:`save_plan_figures` writes.
_PLAN_FIGURES = ("fig4-capture-region.png", "push-world.png", "fig8-stage3.png")


def plot_conventions(ax: Axes | None = None, *, alpha: float = math.radians(100),
                     com: tuple[float, float] = (39.6, 30.2), theta: float = math.radians(35),
                     gamma: float = math.radians(15)) -> Axes:
    """The conventions figure: frames G and P, fingers N and M, ϑ, (η_T, ξ_T) and γ.

    Drawn with the stage-3 kinematics (eqs. 10–12), so the picture is a real configuration:
    the part touches both fingers at the orientation ``theta``.
    """
    from matplotlib.patches import Arc, FancyArrowPatch, Polygon

    from ..geometry import rotate, unit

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


def plot_push_world(plan: PushPlan, part: Part | None = None, ax: Axes | None = None) -> Axes:
    """The part and the tool at the start and at the end of the push, in the world frame.

    Without ``part`` (a plan does not hold the outline) the part's body frame B is drawn at
    its start and final poses instead of its outline.
    """
    from ..geometry import Pose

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


def _plan_geometry(plan: PushPlan, part: Part, tool: Tool) -> tuple[Any, Any]:
    from ..mechanics.stage2 import capture_region

    pc = part.corner(plan.corner_index, tool.finger_radius)
    reg = capture_region(pc, tool.with_rotation(plan.gamma), plan.mu_contact)
    return pc, reg


def plan_figure_paths(folder: str | os.PathLike[str], *, force: bool = False,
                      field: str = "--plot") -> list[str]:
    """The figure files :func:`save_plan_figures` writes into ``folder``, checked first.

    ``folder`` may be new (it is made when the figures are saved) but its parent must
    exist; figures already in it need ``force``.
    """
    from ..output import check_output_path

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


def plan_figures(plan: PushPlan, part: Part, tool: Tool, *,
                 capture_set: CaptureSet | None = None) -> dict[str, Any]:
    """The plan's figures as matplotlib Figures, by file stem: ``fig4-capture-region`` (Fig. 4
    with the uncertainty set), ``push-world`` (the push in the world) and ``fig8-stage3``;
    with the ``capture_set`` of the plan's corner also ``fig4-capture-tiers`` (its tiers, the
    paper's Fig. 13/14 starts for a 90° corner and the plan's band,
    :func:`~pushplan.plotting.regions.capture_set_figure`)."""
    from ..mechanics.stage3 import analyze_stage3

    plt = pyplot()
    pc, reg = _plan_geometry(plan, part, tool)
    figs: dict[str, Any] = {}
    if capture_set is not None:
        figs["fig4-capture-tiers"] = capture_set_figure(capture_set, plan=plan, part=part)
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
