"""The explorer's figures, as plotly figures (plain dicts): Fig. 4 for the plan's corner
(:func:`capture_figure`, the paper's stage-2 region of eqs. 2–7 with its capture set and
the plan's uncertainty band) and the push of a few starts in the own simulator
(:func:`push_animation`), with the one-line summary of pushes (:func:`outcome_summary`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..geometry import FloatArray, Pose
from ..planning import PushPlan, uncertainty_band
from .settings import ANIMATION_FRAMES, ANIMATION_STARTS, SIM_SPEED


def _closed(points: FloatArray) -> FloatArray:
    return np.vstack([points, points[:1]])


def _xy(points: FloatArray, *, gap: bool = False) -> tuple[list[float | None], ...]:
    """x and y lists for plotly; NaN rows and ``gap`` (one after the points) break the line
    (None)."""
    xs: list[float | None] = [None if math.isnan(v) else float(v) for v in points[:, 0]]
    ys: list[float | None] = [None if math.isnan(v) else float(v) for v in points[:, 1]]
    if gap:
        xs.append(None)
        ys.append(None)
    return xs, ys


def capture_figure(plan: PushPlan, part: Any, region: Any,
                   capture_set: Any | None = None) -> dict[str, Any]:
    """Fig. 4 for the plan's corner as a plotly figure (a plain dict).

    ``region`` is the corner's stage-2 capture region at the plan's γ and μ_c
    (:func:`pushplan.mechanics.stage2.capture_region`): drawn solid, with the μ_c = 0 region
    dashed as in the paper. With a stored ``capture_set`` (:mod:`pushplan.capture_set`) its
    tiers are drawn as grid cells under it (docs/capture.md). The plan's uncertainty band
    (:func:`uncertainty_band`) and its nominal start (the cross) go on top.
    """
    traces: list[dict[str, Any]] = []
    if capture_set is not None:
        vx = np.asarray(capture_set.vertex_x)
        th = np.degrees(np.asarray(capture_set.theta))
        # The colours of pushplan.plotting.regions.TIER_COLOURS; analytic as open squares
        # (hatched there).
        for name, colour, symbol in (("simulated", "#a6cee3", "square"),
                                     ("guaranteed", "#1f78b4", "square"),
                                     ("analytic", "#08306b", "square-open")):
            i, j = np.nonzero(capture_set.tier(name))
            traces.append({"type": "scatter", "mode": "markers", "x": vx[j].tolist(),
                           "y": th[i].tolist(), "name": f"{name} tier ({len(i)} starts)",
                           "marker": {"symbol": symbol, "size": 7, "color": colour},
                           "hoverinfo": "name"})
    sets = [(region, "solid", f"capture region, μ_c = {region.mu_contact:g} (eqs. 2–7)")]
    if region.mu_contact > 0:
        sets.append((region.frictionless(), "dash", "capture region, μ_c = 0"))
    for reg, dash, label in sets:
        xs: list[float | None] = []
        ys: list[float | None] = []
        for poly in reg.polygons():
            px, py = _xy(np.column_stack([poly[:, 0], np.degrees(poly[:, 1])]), gap=True)
            xs += px
            ys += py
        traces.append({"type": "scatter", "mode": "lines", "x": xs, "y": ys, "name": label,
                       "line": {"color": "#1f77b4", "dash": dash}})
    bx, by = uncertainty_band(plan, part)
    traces.append({"type": "scatter", "mode": "lines", "x": bx.tolist(), "y": by.tolist(),
                   "name": "uncertainty band", "line": {"color": "#d62728", "width": 2}})
    traces.append({"type": "scatter", "mode": "markers", "x": [plan.nominal[0]],
                   "y": [math.degrees(plan.nominal[1])], "name": "nominal start",
                   "marker": {"symbol": "cross-thin", "size": 12,
                              "line": {"color": "#d62728", "width": 2}}})
    title = (f"Fig. 4: corner {plan.corner_index} (α = {math.degrees(plan.alpha):.1f}°), "
             f"γ = {math.degrees(plan.gamma):.2f}°")
    # The fingers' x_G (dotted) and the pinches where a facet lies along the push, at
    # ϑ = 90° − α (N's facet) and 90° (M's), as plotting.plot_capture_region draws them.
    shapes = [{"type": "line", "xref": "x", "yref": "paper", "x0": x, "x1": x, "y0": 0,
               "y1": 1, "line": {"color": "#999", "dash": "dot", "width": 1}}
              for x in (region.finger_n[0], region.finger_m[0])]
    lo, hi = region.theta_range
    for th0, length in ((0.5 * math.pi - region.alpha, region.reach_n[1]),
                        (0.5 * math.pi, region.reach_m[1])):
        if math.isfinite(length) and lo < th0 < hi:
            shapes.append({"type": "line", "xref": "paper", "yref": "y", "x0": 0, "x1": 1,
                           "y0": math.degrees(th0), "y1": math.degrees(th0),
                           "line": {"color": "gray", "dash": "dashdot", "width": 1}})
    return {"data": traces, "layout": {
        "title": {"text": title, "font": {"size": 14}, "x": 0.02}, "height": 420,
        "margin": {"l": 55, "r": 10, "t": 40, "b": 45}, "shapes": shapes,
        "xaxis": {"title": {"text": "C_x, the vertex across the push [mm]"}},
        "yaxis": {"title": {"text": "ϑ [deg]"}},
        "legend": {"font": {"size": 10}, "bgcolor": "rgba(255,255,255,0.7)"},
        "uirevision": "capture"}}


def outcome_summary(plan: PushPlan, part: Any, outcomes: Sequence[Any], engine: str) -> str:
    """One line on pushes of ``plan``: how many ended with the corner between the fingers
    (``success``), how many of those at rest inside the plan's final orientation interval
    (:func:`pushplan.planning.final_orientation`: eq. 17's rest interval with finger
    friction, to within ORIENTATION_TOLERANCE, the plan check's), and the spread of their
    final orientations."""
    from ..planning import final_orientation
    from ..sim.capture import ORIENTATION_TOLERANCE

    fo = final_orientation(plan, part)
    lo, hi = fo.interval
    tol = ORIENTATION_TOLERANCE
    theta = [plan.final_pose.theta + math.remainder(o.final_pose.theta - plan.final_pose.theta,
                                                    2 * math.pi) for o in outcomes]
    ok = [t for o, t in zip(outcomes, theta, strict=True) if o.success]
    inside = sum(lo - tol <= t <= hi + tol for t in ok)
    spread = (f"; final orientations {math.degrees(min(theta)):.1f} to "
              f"{math.degrees(max(theta)):.1f} deg" if theta else "")
    return (f"{engine}: {len(ok)} of {len(outcomes)} pushes ended with the corner between "
            f"the fingers, {inside} at rest at {fo.describe()}{spread}")


@dataclass(frozen=True)
class Animation:
    """The push of a few starts in the own simulator, resampled for the page.

    Attributes
    ----------
    figure : dict
        A plotly figure; the traces named in ``frames`` move.
    frames : list of dict
        Per frame, the moving traces' ``x`` and ``y`` (trace index -> lists).
    summary : str
        :func:`outcome_summary` of the pushes.
    outcomes : list of PushOutcome
    """

    figure: dict[str, Any]
    frames: list[dict[str, Any]]
    summary: str
    outcomes: list[Any]


def push_animation(plan: PushPlan, part: Any, *, starts: int = ANIMATION_STARTS,
                   frames: int = ANIMATION_FRAMES, seed: int = 0) -> Animation:
    """Push ``part`` as ``plan`` says from ``starts`` poses of the uncertainty set.

    The starts are the nominal pose and seeded draws from inside the box
    (:func:`pushplan.sim.verify.verification_poses`), each pushed by the own quasi-static
    simulator (:func:`pushplan.sim.quasistatic.simulate_pushes`, a uniform support
    pressure) over the plan's push distance; the recorded poses are interpolated at
    ``frames`` even steps of the tool's travel.
    """
    from ..sim.plan_scene import scene_from_plan
    from ..sim.quasistatic import simulate_pushes
    from ..sim.verify import verification_poses

    scene = scene_from_plan(plan, part, speed=SIM_SPEED)
    draws = verification_poses(plan, samples=max(starts - 1, 0), seed=seed)[8:]
    poses = np.vstack([[plan.pose.x, plan.pose.y, plan.pose.theta], draws])[:starts]
    scenes = [replace(scene, part_pose=Pose(*map(float, p))) for p in poses]
    outcomes = simulate_pushes(scenes)
    travel = np.linspace(0.0, scene.push_distance, frames)
    # The outline, then each round hole, as one line broken at NaN rows (plotly: a gap).
    ring = np.column_stack([np.cos(np.linspace(0, 2 * np.pi, 25)),
                            np.sin(np.linspace(0, 2 * np.pi, 25))])
    pieces = [_closed(part.vertices)]
    for centre, radius in part.holes:
        pieces += [np.full((1, 2), np.nan), np.asarray(centre) + radius * ring]
    outline = np.vstack(pieces)
    fingers = np.array([plan.finger_n, plan.finger_m], dtype=float)
    static: list[dict[str, Any]] = []
    for p in poses:
        xs, ys = _xy(Pose(*map(float, p)).apply(outline))
        static.append({"type": "scatter", "mode": "lines", "x": xs, "y": ys,
                       "line": {"color": "#bbb", "width": 1}, "showlegend": False,
                       "hoverinfo": "skip"})
    static[0]["showlegend"] = True
    static[0]["name"] = "starts"
    fx, fy = _xy(plan.final_pose.apply(outline))
    static.append({"type": "scatter", "mode": "lines", "x": fx, "y": fy,
                   "name": "planned final pose", "line": {"color": "#2ca02c", "dash": "dash"}})
    path = np.array([plan.path_start, plan.path_end])
    static.append({"type": "scatter", "mode": "lines", "x": path[:, 0].tolist(),
                   "y": path[:, 1].tolist(), "name": "tool path (G's origin)",
                   "line": {"color": "#999", "dash": "dot"}})
    first = len(static)
    colours = ("#1f77b4", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf")
    moving: list[dict[str, Any]] = []
    for k in range(len(scenes)):
        moving.append({"type": "scatter", "mode": "lines", "name": "pushed part",
                       "line": {"color": colours[k % len(colours)], "width": 2},
                       "legendgroup": "pushes", "showlegend": k == 0})
    # Point fingers as dots, round ones as their discs' outlines (to scale).
    r = plan.finger_radius
    moving.append({"type": "scatter", "mode": "lines" if r > 0 else "markers",
                   "name": "fingers N, M", "marker": {"color": "black", "size": 7},
                   "line": {"color": "black", "width": 1.5}})
    out_frames: list[dict[str, Any]] = []
    tracks = []
    for o in outcomes:
        tv = np.asarray(o.travel)
        q = np.asarray(o.poses)
        q[:, 2] = np.unwrap(q[:, 2])
        tracks.append(np.column_stack([np.interp(travel, tv, q[:, i]) for i in range(3)]))
    for f, s in enumerate(travel):
        data: dict[str, Any] = {}
        for k, track in enumerate(tracks):
            xs, ys = _xy(Pose(*map(float, track[f])).apply(outline))
            data[str(first + k)] = {"x": xs, "y": ys}
        fw = plan.tool_start.apply(fingers + np.array([0.0, s]))
        if r > 0:
            fx_, fy_ = _xy(fw[0] + r * ring, gap=True)
            gx, gy = _xy(fw[1] + r * ring)
            data[str(first + len(tracks))] = {"x": fx_ + gx, "y": fy_ + gy}
        else:
            data[str(first + len(tracks))] = {"x": fw[:, 0].tolist(), "y": fw[:, 1].tolist()}
        out_frames.append(data)
    for idx, trace in enumerate(moving):
        trace.update(out_frames[0][str(first + idx)])
    figure = {"data": static + moving, "layout": {
        "title": {"text": "The push in the own simulator (world frame)", "font": {"size": 14},
                  "x": 0.02},
        "height": 420, "margin": {"l": 50, "r": 10, "t": 40, "b": 40},
        "xaxis": {"title": {"text": "x [mm]"}},
        "yaxis": {"title": {"text": "y [mm]"}, "scaleanchor": "x", "scaleratio": 1},
        "legend": {"font": {"size": 10}}, "uirevision": "animation"}}
    return Animation(figure, out_frames,
                     outcome_summary(plan, part, outcomes, "own simulator"), outcomes)
