"""The explorer: a local web page to explore a push (``pushplan explore``, docs/explore.md).

A Dash app (the ``explore`` extra) over the library: pick or upload a part and a tool, set
the pose, its uncertainty, μ_c and the target ω, and see the plan of
:func:`pushplan.planning.plan_push` in the paper's stage-2 region (eqs. 2–7, Fig. 4) with
its capture map, the plan's table and warnings, an animation of the push in the own
simulator for a few starts drawn from the uncertainty set, checks in MuJoCo and in the own
simulator, and the downloads (plan JSON, robot path CSV, HTML report).

Every part, picked or uploaded, is read by :func:`pushplan.io.load_part_spec` (an upload is
first written to a temporary file with its own name and suffix), every tool by
:func:`pushplan.io.load_tool`. The page binds 127.0.0.1 only and loads nothing from the
network: Dash serves its scripts itself (``serve_locally``).

Lengths on the page are millimetres, angles degrees; the library works in radians.
"""

from __future__ import annotations

import base64
import binascii
import json
import math
import re
import shutil
import socket
import socketserver
import tempfile
import threading
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, TextIO, TypeVar

import numpy as np

from ._serialize import _plain
from .errors import InputError, MissingExtraError, PushplanError
from .geometry import FloatArray, Pose
from .io import PartSpec, ToolSpec, load_part_spec, load_tool
from .output import write_atomic
from .planning import PushPlan, plan_push, plan_to_json, uncertainty_band

__all__ = ["Explorer", "create_app", "serve", "uncertainty_band", "capture_figure",
           "push_animation", "outcome_summary", "replan_outputs", "downloads", "Animation",
           "PART_SUFFIXES", "TOOL_SUFFIXES", "HOST"]

#: The files the part picker lists and the upload takes (through ``load_part_spec``).
PART_SUFFIXES = (".yaml", ".yml", ".json", ".dxf", ".svg", ".stl", ".obj", ".ply")
#: The files the tool picker lists.
TOOL_SUFFIXES = (".yaml", ".yml", ".json")
#: The only address the page binds.
HOST = "127.0.0.1"
#: Starts the animation pushes (the nominal pose and seeded draws from the set).
ANIMATION_STARTS = 5
#: Frames of the animation (the push resampled evenly along the tool's travel).
ANIMATION_FRAMES = 40
#: MuJoCo pushes of the "check in MuJoCo" button (about a second each).
MUJOCO_TRIALS = 4
#: Own-simulator pushes of the downloaded report's Monte Carlo section.
REPORT_TRIALS = 32
#: The grid of ``pushplan capture`` (5 mm, 5°) and its clearance: a capture set stored
#: with these options is drawn on the capture map.
CAPTURE_RESOLUTION = (5.0, math.radians(5.0))
CAPTURE_CLEARANCE = 5.0
#: The simulated pushes' tool speed (mm/s, as the command line's).
SIM_SPEED = 10.0

#: What the page's plan rests on (docs/planning.md's tiers), by the plan's status.
VERDICT = {
    "ok": "analytic: the paper's stage-2 region (eqs. 2–7) holds the uncertainty set; stage "
          "3 is not proven and the plan is not checked in a simulator (pushplan plan checks "
          "it, as the button below does; the animation and the MuJoCo check push it)",
    "no-plan": "none: the paper's stage-2 region (eqs. 2–7) of no corner holds the "
               "uncertainty set; shown is the best corner, which tolerates the uncertainty "
               "scale below (pushplan plan tries the capture sets too)",
}


def _dash() -> Any:
    try:
        import dash
    except ImportError:  # pragma: no cover - the extra is installed in the tests
        raise MissingExtraError("explore", "dash") from None
    return dash


# --------------------------------------------------------------------------- geometry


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


# --------------------------------------------------------------------------- figures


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
        for name, colour in (("simulated", "#a6cee3"), ("analytic", "#1f78b4"),
                             ("guaranteed", "#08306b")):
            i, j = np.nonzero(capture_set.tier(name))
            traces.append({"type": "scatter", "mode": "markers", "x": vx[j].tolist(),
                           "y": th[i].tolist(), "name": f"{name} tier ({len(i)} starts)",
                           "marker": {"symbol": "square", "size": 7, "color": colour},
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
    from .planning import final_orientation
    from .sim.capture import ORIENTATION_TOLERANCE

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
    from .sim.plan_scene import scene_from_plan
    from .sim.quasistatic import simulate_pushes
    from .sim.verify import verification_poses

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


# --------------------------------------------------------------------------- the state


@dataclass
class _Job:
    """A check of the plan running in a thread: its progress and, at the end, its result."""

    total: int
    plan: str = ""
    done: int = 0
    result: str = ""
    error: str = ""
    finished: bool = False
    lock: threading.Lock = field(default_factory=threading.Lock)


_SAFE_NAME = re.compile(r"[^A-Za-z0-9._-]+")


class Explorer:
    """The page's state: the part and tool files, uploads, caches and the checks' jobs.

    Parameters
    ----------
    parts, tools : sequence of path
        The files the pickers offer (the first of each is selected).
    """

    def __init__(self, parts: Sequence[str | Path], tools: Sequence[str | Path]) -> None:
        self.parts: dict[str, str] = {str(p): Path(p).name for p in parts}
        self.tools: dict[str, str] = {str(t): Path(t).name for t in tools}
        self._specs: dict[str, tuple[int, PartSpec]] = {}
        self._tools: dict[str, tuple[int, ToolSpec]] = {}
        self._regions: dict[tuple[Any, ...], Any] = {}
        self._capture_sets: dict[tuple[Any, ...], Any] = {}
        self._uploads: Path | None = None
        self.jobs: dict[str, _Job] = {}

    # ---------------------------------------------------------------- files

    def part(self, key: str) -> PartSpec:
        """The part file ``key`` through :func:`pushplan.io.load_part_spec`, read again when
        the file has changed on disk since."""
        spec: PartSpec = self._read(key, self._specs, load_part_spec)
        return spec

    def tool(self, key: str) -> ToolSpec:
        """The tool file ``key`` through :func:`pushplan.io.load_tool`, read again when the
        file has changed on disk since."""
        tool: ToolSpec = self._read(key, self._tools, load_tool)
        return tool

    def _read(self, key: str, store: dict[str, tuple[int, Any]],
              reader: Callable[[str], Any]) -> Any:
        try:
            stamp = Path(key).stat().st_mtime_ns
        except OSError:
            stamp = -1  # the reader says what is wrong
        held = store.get(key)
        if held is None or held[0] != stamp:
            store[key] = (stamp, reader(key))
            if held is not None:  # changed: forget what was computed from the old file
                self._regions = {k: v for k, v in self._regions.items() if key not in k[:2]}
                self._capture_sets = {k: v for k, v in self._capture_sets.items()
                                      if key not in k[:2]}
        return store[key][1]

    def upload(self, kind: str, filename: str, contents: str) -> str:
        """Store an uploaded file under its own name in a temporary folder and read it.

        ``contents`` is the upload's data URL (``data:...;base64,...``). Returns the key of
        the new picker entry; a file that does not load raises its error, with the upload's
        name in place of the temporary path.
        """
        suffixes = PART_SUFFIXES if kind == "part" else TOOL_SUFFIXES
        name = _SAFE_NAME.sub("_", Path(filename or "upload").name) or "upload"
        if Path(name).suffix.lower() not in suffixes:
            raise InputError(f"{kind} upload", filename, "a file ending in "
                             + ", ".join(suffixes))
        try:
            data = base64.b64decode(contents.split(",", 1)[1], validate=True)
        except (IndexError, binascii.Error, ValueError):
            raise InputError(f"{kind} upload", filename, "a file's contents") from None
        if self._uploads is None:
            self._uploads = Path(tempfile.mkdtemp(prefix="pushplan-explore-"))
        folder = self._uploads / uuid.uuid4().hex[:8]
        folder.mkdir()
        path = folder / name
        write_atomic(path, data, field=f"{kind} upload")
        key = str(path)
        try:
            if kind == "part":
                self.part(key)
            else:
                self.tool(key)
        except PushplanError as exc:
            shutil.rmtree(folder, ignore_errors=True)
            raise PushplanError(str(exc).replace(key, name)) from None
        (self.parts if kind == "part" else self.tools)[key] = f"{name} (uploaded)"
        return key

    def close(self) -> None:
        """Remove the uploads' temporary folder."""
        if self._uploads is not None:
            shutil.rmtree(self._uploads, ignore_errors=True)
            self._uploads = None

    # ---------------------------------------------------------------- planning

    def replan(self, part_key: str, tool_key: str, pose: Sequence[float],
               uncertainty: Sequence[float], mu_contact: float,
               target_deg: float | None) -> PushPlan:
        """:func:`pushplan.planning.plan_push` for the page's values (mm and degrees)."""
        spec = self.part(part_key)
        tool = self.tool(tool_key)
        x, y, th = (float(v) for v in pose)
        ex, ey, et = (float(v) for v in uncertainty)
        return plan_push(spec.part, tool.tool, (x, y, math.radians(th)),
                         (ex, ey, math.radians(et)), mu_contact=float(mu_contact),
                         target=None if target_deg is None else math.radians(target_deg),
                         corner=spec.corner, clearance=CAPTURE_CLEARANCE)

    def region(self, part_key: str, tool_key: str, plan: PushPlan) -> Any:
        """The capture region (eqs. 2–7) of the plan's corner at its γ and μ_c, cached."""
        from .mechanics.stage2 import capture_region

        key = (part_key, tool_key, plan.corner_index, plan.gamma, plan.mu_contact)
        if key not in self._regions:
            part, tool = self.part(part_key).part, self.tool(tool_key).tool
            pc = part.corner(plan.corner_index, tool.finger_radius)
            self._regions[key] = capture_region(pc, tool.with_rotation(plan.gamma),
                                                plan.mu_contact)
        return self._regions[key]

    def stored_capture_set(self, part_key: str, tool_key: str, plan: PushPlan) -> Any | None:
        """The capture set that ``pushplan capture`` stored for the plan's corner and μ_c
        (its default grid), if there is one; None otherwise (never computed here)."""
        key = (part_key, tool_key, plan.corner_index, plan.mu_contact)
        if key not in self._capture_sets:
            from .capture_set import CaptureSet
            from .sim.capture import CaptureCache

            part, tool = self.part(part_key).part, self.tool(tool_key).tool
            cache = CaptureCache()
            opts = {"corner": plan.corner_index, "mu_contact": plan.mu_contact,
                    "resolution": CAPTURE_RESOLUTION, "clearance": CAPTURE_CLEARANCE}
            path = cache.folder / f"capture-{cache.key(part, tool, opts)}.json"
            found = None
            try:
                if path.is_file():
                    found = CaptureSet.from_dict(json.loads(path.read_text()))
            except (OSError, ValueError):
                found = None
            self._capture_sets[key] = found
        return self._capture_sets[key]

    def capture_map(self, part_key: str, tool_key: str, plan: PushPlan) -> dict[str, Any]:
        """:func:`capture_figure` for the plan, with the cached region and capture set."""
        return capture_figure(plan, self.part(part_key).part,
                              self.region(part_key, tool_key, plan),
                              self.stored_capture_set(part_key, tool_key, plan))

    # ---------------------------------------------------------------- checks

    def start_check(self, plan: PushPlan, part_key: str, engine: str, *,
                    trials: int = MUJOCO_TRIALS, seed: int = 0) -> str:
        """Check the plan in a thread; returns the job's id (see :attr:`jobs`).

        ``engine`` ``"mujoco"`` pushes it in MuJoCo (:func:`pushplan.sim.mujoco.run_push`)
        from ``trials`` starts: the nominal pose, then seeded draws from the set.
        ``"own"`` runs the check ``pushplan plan`` runs
        (:func:`pushplan.sim.verify.verify_plan`: the box's corners and seeded draws,
        under every support pressure of the family) in the own simulator.
        """
        if engine not in ("mujoco", "own"):
            raise InputError("engine", engine, "'mujoco' or 'own'")
        job = _Job(total=trials if engine == "mujoco" else 1)
        jid = uuid.uuid4().hex
        self.jobs[jid] = job
        part = self.part(part_key).part
        label = "MuJoCo" if engine == "mujoco" else "own-simulator"

        def work() -> None:
            try:
                job.result = (_mujoco_check(plan, part, trials, seed, job)
                              if engine == "mujoco" else _own_check(plan, part, job))
            except (PushplanError, ImportError) as exc:
                job.error = f"{label} check not run: {exc}"
            except Exception as exc:  # a failure in the thread is shown, not lost
                job.error = f"{label} check failed: {type(exc).__name__}: {exc}"
            finally:
                job.finished = True

        threading.Thread(target=work, daemon=True, name=f"check-{jid[:8]}").start()
        return jid


def _mujoco_check(plan: PushPlan, part: Any, trials: int, seed: int, job: _Job) -> str:
    from .sim.mujoco import run_push
    from .sim.plan_scene import scene_from_plan
    from .sim.verify import verification_poses

    scene = scene_from_plan(plan, part, speed=SIM_SPEED)
    draws = verification_poses(plan, samples=max(trials - 1, 0), seed=seed)[8:]
    poses = np.vstack([[plan.pose.x, plan.pose.y, plan.pose.theta], draws])
    outcomes = []
    for p in poses[:trials]:
        outcomes.append(run_push(replace(scene, part_pose=Pose(*map(float, p)))))
        with job.lock:
            job.done += 1
    return outcome_summary(plan, part, outcomes, "MuJoCo")


def _own_check(plan: PushPlan, part: Any, job: _Job) -> str:
    from .sim.verify import verify_plan

    if not plan.ok:
        raise InputError("plan", plan.status.value, "an ok plan (only those are checked)")
    v = verify_plan(plan, part, speed=SIM_SPEED).verified
    assert v is not None
    with job.lock:
        job.done = 1
    worst = (f"{math.degrees(v.worst_error):.2f}°" if math.isfinite(v.worst_error)
             else "a push that did not end between the fingers")
    return (f"own simulator, the check of pushplan plan: {v.succeeded} of {v.pushes} pushes "
            f"ended as planned under {len(v.pressure_models)} support pressures "
            f"({', '.join(v.pressure_models)}); worst final orientation off the plan's: "
            f"{worst} (tolerance {math.degrees(v.tolerance):.2f}°): "
            f"{'passed' if v.passed else 'failed'}")


# --------------------------------------------------------------------------- the page

_CSS = """
body { font-family: system-ui, sans-serif; margin: 0; color: #222; }
header { background: #123; color: #fff; padding: 8px 16px; }
header h1 { font-size: 18px; margin: 0; display: inline; }
header span { margin-left: 12px; font-size: 13px; color: #cde; }
.main { display: flex; gap: 12px; padding: 10px; }
.controls { width: 330px; flex: none; font-size: 13px; }
.controls label.field { display: block; font-weight: 600; margin-top: 8px; }
.controls input[type=number] { width: 80px; }
.views { flex: 1; min-width: 0; }
.row { display: flex; gap: 10px; }
.row > div { flex: 1; min-width: 0; }
.upload { border: 1px dashed #889; padding: 6px; text-align: center; margin-top: 4px;
          cursor: pointer; font-size: 12px; }
table.plan { border-collapse: collapse; font-size: 12px; }
table.plan th { text-align: left; padding: 2px 8px 2px 0; font-weight: 500; color: #555; }
table.plan td { padding: 2px 0; font-family: ui-monospace, monospace; }
.warn { color: #8a4b00; font-size: 12px; margin: 2px 0; }
.error { color: #b00020; font-size: 13px; }
.verdict { font-size: 12px; background: #eef3f8; padding: 4px 6px; margin: 4px 0; }
.badge { display: inline-block; padding: 1px 8px; border-radius: 8px; color: #fff; }
.badge.ok { background: #2e7d32; } .badge.no-plan { background: #c62828; }
button { margin: 2px 4px 2px 0; }
"""


_F = TypeVar("_F", bound=Callable[..., Any])


def _callback(app: Any, *dependencies: Any, **options: Any) -> Callable[[_F], _F]:
    """``app.callback(...)`` as a typed decorator (Dash's is untyped)."""
    def register(f: _F) -> _F:
        app.callback(*dependencies, **options)(f)
        return f
    return register


def _plan_key(store: dict[str, Any]) -> str:
    """The identity of the page's plan (its part, tool and numbers)."""
    return json.dumps(store, sort_keys=True)


def _options(table: dict[str, str]) -> list[dict[str, str]]:
    return [{"label": label, "value": key} for key, label in table.items()]


def _slider(dcc: Any, ident: str, low: float, high: float, step: float, value: float,
            marks: Sequence[float]) -> Any:
    return dcc.Slider(id=ident, min=low, max=high, step=step, value=value,
                      marks={m: f"{m:g}" for m in marks}, updatemode="drag")


def _part_info(spec: PartSpec) -> str:
    part = spec.part
    holes = f", {len(part.holes)} holes" if part.holes else ""
    return (f"{part.name}: {len(part.outline)} vertices{holes}, centre of mass "
            f"({part.com[0]:.3f}, {part.com[1]:.3f}) mm")


def _plan_table(html: Any, plan: PushPlan) -> Any:
    from .report import plan_rows

    rows = [html.Tr([html.Th(k), html.Td(v, id=f"plan-{_SAFE_NAME.sub('-', k)}")])
            for k, v in plan_rows(plan)]
    return html.Table(rows, className="plan", id="plan-rows")


_ANIMATE_JS = """
function(n, data) {
    if (!data) { return [window.dash_clientside.no_update, ""]; }
    const k = (n || 0) % data.frames.length;
    const frame = data.frames[k];
    const traces = data.figure.data.map(function(t, i) {
        const f = frame[String(i)];
        return f ? Object.assign({}, t, {x: f.x, y: f.y}) : t;
    });
    return [{data: traces, layout: data.figure.layout}, String(k + 1)];
}
"""


def create_app(explorer: Explorer, *, pose: Sequence[float] = (200.0, 100.0, 10.0),
               uncertainty: Sequence[float] = (2.0, 2.0, 5.0),
               target_deg: float | None = 0.0) -> Any:
    """The Dash app of the page for ``explorer``'s files (mm and degrees)."""
    dash = _dash()
    from dash import Input, Output, State, dcc, html

    app = dash.Dash(__name__, serve_locally=True, title="pushplan explore",
                    update_title=None, assets_ignore=".*")
    app.index_string = app.index_string.replace("{%css%}", "{%css%}<style>" + _CSS + "</style>")
    first_part = next(iter(explorer.parts), None)
    first_tool = next(iter(explorer.tools), None)
    mu0 = 0.0
    if first_tool is not None:
        try:
            mu0 = explorer.tool(first_tool).mu_contact or 0.0
        except PushplanError:
            mu0 = 0.0

    def number(ident: str, value: float, step: float) -> Any:
        return dcc.Input(id=ident, type="number", value=value, step=step, debounce=False)

    controls = html.Div(className="controls", children=[
        html.Label(className="field", children="Part"),
        dcc.Dropdown(id="part", options=_options(explorer.parts), value=first_part,
                     clearable=False),
        dcc.Upload(id="part-upload", className="upload", children=html.Div(
            "Drop or choose a part file (YAML, JSON, DXF, SVG, STL)")),
        html.Div(id="part-info", style={"fontSize": "12px", "marginTop": "4px"}),
        html.Label(className="field", children="Tool"),
        dcc.Dropdown(id="tool", options=_options(explorer.tools), value=first_tool,
                     clearable=False),
        dcc.Upload(id="tool-upload", className="upload",
                   children=html.Div("Drop or choose a tool file (YAML, JSON)")),
        html.Label(className="field", children="Nominal pose x, y [mm], θ [deg]"),
        html.Div([number("pose-x", pose[0], 1), number("pose-y", pose[1], 1),
                  number("pose-theta", pose[2], 1)]),
        html.Label(className="field", children="Uncertainty ε_x [mm]"),
        _slider(dcc, "unc-x", 0, 20, 0.1, uncertainty[0], (0, 5, 10, 15, 20)),
        html.Label(className="field", children="Uncertainty ε_y [mm]"),
        _slider(dcc, "unc-y", 0, 20, 0.1, uncertainty[1], (0, 5, 10, 15, 20)),
        html.Label(className="field", children="Uncertainty ε_θ [deg]"),
        _slider(dcc, "unc-theta", 0, 45, 0.5, uncertainty[2], (0, 15, 30, 45)),
        html.Label(className="field", children="Finger friction μ_c"),
        _slider(dcc, "mu", 0, 1, 0.01, mu0, (0, 0.25, 0.5, 0.75, 1)),
        html.Label(className="field", children="Target orientation ω [deg]"),
        dcc.Checklist(id="free-target", options=[
            {"label": " let the planner choose ψ", "value": "free"}],
            value=[] if target_deg is not None else ["free"]),
        _slider(dcc, "target", -180, 180, 1, 0.0 if target_deg is None else target_deg,
                (-180, -90, 0, 90, 180)),
        html.Div(id="message", className="error"),
    ])
    views = html.Div(className="views", children=[
        html.Div(className="row", children=[
            html.Div([dcc.Graph(id="capture-map", config={"displaylogo": False})]),
            html.Div([
                html.Div(id="status"),
                html.Div(id="verdict", className="verdict"),
                html.Div(id="plan-table"),
                html.Div(id="warnings"),
            ]),
        ]),
        html.Div(className="row", children=[
            html.Div([
                dcc.Graph(id="animation", config={"displaylogo": False}),
                html.Div([html.Button("pause", id="play"), " frame ",
                          html.Span("0", id="anim-frame"),
                          f" of {ANIMATION_FRAMES} · ", html.Span(id="anim-summary")]),
                dcc.Interval(id="anim-tick", interval=150),
                dcc.Store(id="anim-data"),
            ]),
            html.Div([
                html.H4("Check the plan"),
                html.Div([html.Button("check in MuJoCo", id="mujoco"),
                          f" {MUJOCO_TRIALS} pushes (the nominal pose and draws from the set)"]),
                html.Div([html.Button("check in the own simulator", id="check-own"),
                          " the check of pushplan plan (a few seconds)"]),
                html.Div(html.Progress(id="check-progress", value="0", max="1")),
                html.Div(id="check-result"),
                dcc.Interval(id="check-poll", interval=500, disabled=True),
                dcc.Store(id="check-job"),
                html.H4("Downloads"),
                html.Button("plan JSON", id="get-plan"),
                html.Button("robot path CSV", id="get-path"),
                html.Button("HTML report", id="get-report"),
                dcc.Loading(html.Div(id="download-message", className="error")),
                dcc.Download(id="download"),
            ]),
        ]),
        dcc.Store(id="plan-store"),
    ])
    app.layout = html.Div([
        html.Header([html.H1("pushplan explore"),
                     html.Span("Balorda & Bajd 1994: plan a sensorless two-finger push")]),
        html.Div(className="main", children=[controls, views]),
    ])

    def uploader(kind: str) -> Callable[[str | None, str | None], Any]:
        def upload(contents: str | None, filename: str | None) -> Any:
            return _upload(kind, contents, filename)
        return upload

    for kind in ("part", "tool"):
        app.callback(Output(kind, "options"), Output(kind, "value"),
                     Output("message", "children", allow_duplicate=True),
                     Input(f"{kind}-upload", "contents"), State(f"{kind}-upload", "filename"),
                     prevent_initial_call=True)(uploader(kind))

    def _upload(kind: str, contents: str | None, filename: str | None) -> Any:
        if not contents:
            raise dash.exceptions.PreventUpdate
        try:
            key = explorer.upload(kind, filename or "", contents)
        except PushplanError as exc:
            return dash.no_update, dash.no_update, f"{kind} upload: {exc}"
        table = explorer.parts if kind == "part" else explorer.tools
        return _options(table), key, ""

    @_callback(app, Output("part-info", "children"), Input("part", "value"))
    def part_info(key: str | None) -> str:
        if key is None:
            return "no part"
        try:
            return _part_info(explorer.part(key))
        except PushplanError as exc:
            return f"error: {exc}"

    @_callback(app, Output("target", "disabled"), Input("free-target", "value"))
    def free_target(free: list[str] | None) -> bool:
        return bool(free)

    @_callback(app, Output("mu", "value"), Input("tool", "value"), prevent_initial_call=True)
    def tool_friction(key: str | None) -> float:
        try:
            return explorer.tool(key).mu_contact or 0.0 if key else 0.0
        except PushplanError:
            return 0.0

    @_callback(app,
               Output("capture-map", "figure"), Output("status", "children"),
               Output("verdict", "children"), Output("plan-table", "children"),
               Output("warnings", "children"), Output("plan-store", "data"),
               Output("message", "children"),
               Input("part", "value"), Input("tool", "value"), Input("pose-x", "value"),
               Input("pose-y", "value"), Input("pose-theta", "value"), Input("unc-x", "value"),
               Input("unc-y", "value"), Input("unc-theta", "value"), Input("mu", "value"),
               Input("target", "value"), Input("free-target", "value"))
    def update(part_key: str | None, tool_key: str | None, *values: Any) -> Any:
        out = replan_outputs(explorer, part_key, tool_key, *values)
        return (out["figure"], out["status"], out["verdict"], out["table"], out["warnings"],
                out["store"], out["message"])

    @_callback(app, Output("anim-data", "data"), Output("anim-summary", "children"),
               Output("anim-tick", "n_intervals"), Input("plan-store", "data"),
               prevent_initial_call=True)
    def animate(store: dict[str, Any] | None) -> Any:
        if not store:
            raise dash.exceptions.PreventUpdate
        plan = PushPlan.from_dict(store["plan"])
        try:
            anim = push_animation(plan, explorer.part(store["part"]).part)
        except Exception as exc:  # shown on the page, not lost in the server's log
            return None, f"no animation: {exc}", 0
        return {"figure": anim.figure, "frames": anim.frames}, anim.summary, 0

    @_callback(app, Output("check-result", "children"),
               Output("check-progress", "value", allow_duplicate=True),
               Input("plan-store", "data"), State("check-job", "data"),
               prevent_initial_call=True)
    def clear_check(store: dict[str, Any] | None, jid: str | None) -> Any:
        # A new plan: the result of a check of another plan goes (check_poll drops a
        # running one).
        job = explorer.jobs.get(jid or "")
        if store and job is not None and job.plan == _plan_key(store):
            raise dash.exceptions.PreventUpdate
        return "", "0"

    app.clientside_callback(_ANIMATE_JS, Output("animation", "figure"),
                            Output("anim-frame", "children"),
                            Input("anim-tick", "n_intervals"), Input("anim-data", "data"))

    @_callback(app, Output("anim-tick", "disabled"), Output("play", "children"),
               Input("play", "n_clicks"), prevent_initial_call=True)
    def play(n: int | None) -> Any:
        paused = bool((n or 0) % 2)
        return paused, "play" if paused else "pause"

    buttons = (Output("mujoco", "disabled", allow_duplicate=True),
               Output("check-own", "disabled", allow_duplicate=True))

    @_callback(app, Output("check-job", "data"), Output("check-poll", "disabled"),
               Output("check-result", "children", allow_duplicate=True), *buttons,
               Input("mujoco", "n_clicks"), Input("check-own", "n_clicks"),
               State("plan-store", "data"), prevent_initial_call=True)
    def check(_a: Any, _b: Any, store: dict[str, Any] | None) -> Any:
        if not store:
            return None, True, "no plan to check", False, False
        engine = "mujoco" if dash.ctx.triggered_id == "mujoco" else "own"
        plan = PushPlan.from_dict(store["plan"])
        jid = explorer.start_check(plan, store["part"], engine)
        explorer.jobs[jid].plan = _plan_key(store)
        return jid, False, "running ...", True, True

    @_callback(app, Output("check-progress", "value"), Output("check-progress", "max"),
               Output("check-result", "children", allow_duplicate=True),
               Output("check-poll", "disabled", allow_duplicate=True), *buttons,
               Input("check-poll", "n_intervals"), State("check-job", "data"),
               State("plan-store", "data"), prevent_initial_call=True)
    def check_poll(_n: Any, jid: str | None, store: dict[str, Any] | None) -> Any:
        job = explorer.jobs.get(jid or "")
        if job is None or store is None or job.plan != _plan_key(store):
            return "0", "1", "", True, False, False  # none, or a check of another plan
        with job.lock:
            done = job.done
        if not job.finished:
            return (str(done), str(job.total), f"pushing: {done} of {job.total} done", False,
                    True, True)
        return str(done), str(job.total), job.error or job.result, True, False, False

    @_callback(app, Output("download", "data"), Output("download-message", "children"),
               Input("get-plan", "n_clicks"), Input("get-path", "n_clicks"),
               Input("get-report", "n_clicks"), State("plan-store", "data"),
               prevent_initial_call=True)
    def download(_a: Any, _b: Any, _c: Any, store: dict[str, Any] | None) -> Any:
        if not store:
            return dash.no_update, "no plan to download"
        which = dash.ctx.triggered_id
        try:
            name, text = downloads(explorer, store, str(which))
        except PushplanError as exc:
            return dash.no_update, str(exc)
        return {"content": text, "filename": name}, ""

    return app


def replan_outputs(ex: Explorer, part_key: str | None, tool_key: str | None, x: Any,
                   y: Any, th: Any, ux: Any, uy: Any, ut: Any, mu: Any, target: Any,
                   free: Any) -> dict[str, Any]:
    """What the page shows after a change of its values: the plan of :meth:`Explorer.replan`
    (the paper's region; :data:`VERDICT` says what it rests on), its capture map, status,
    table and warnings, and the plan for the other callbacks (``store``); ``message`` is the
    one-line error of bad values (the other outputs then stay as they are)."""
    dash = _dash()
    from dash import html

    nothing = dash.no_update
    blank = {"figure": nothing, "status": nothing, "verdict": nothing, "table": nothing,
             "warnings": nothing, "store": nothing}
    if part_key is None or tool_key is None:
        return {**blank, "message": "pick a part and a tool"}
    numbers = {"pose x": x, "pose y": y, "pose θ": th, "ε_x": ux, "ε_y": uy, "ε_θ": ut,
               "μ_c": mu}
    for label, v in numbers.items():
        if not isinstance(v, (int, float)) or not math.isfinite(v):
            return {**blank, "message": f"{label}: expected a number, got {v!r}"}
    try:
        plan = ex.replan(part_key, tool_key, (x, y, th), (ux, uy, ut), mu,
                         None if free else float(target))
        figure = ex.capture_map(part_key, tool_key, plan)
    except PushplanError as exc:
        return {**blank, "message": str(exc)}
    status = html.Span(plan.status.value, className=f"badge {plan.status.value}",
                       id="plan-status")
    warnings = [html.P(f"warning: {w}", className="warn") for w in plan.warnings]
    store = {"plan": _plain(plan.to_dict()), "part": part_key, "tool": tool_key}
    return {"figure": figure, "status": status,
            "verdict": "verdict tier: " + VERDICT[plan.status.value],
            "table": _plan_table(html, plan), "warnings": warnings, "store": store,
            "message": ""}



def downloads(explorer: Explorer, store: dict[str, Any], which: str) -> tuple[str, str]:
    """The file a download button gives: ``get-plan`` (the plan's JSON,
    :func:`pushplan.planning.plan_to_json`), ``get-path`` (the robot path's CSV,
    :func:`pushplan.path.path_to_csv`, for an ``ok`` plan) or ``get-report`` (the HTML report,
    :func:`pushplan.report.report_html`, with REPORT_TRIALS own-simulator pushes and no
    MuJoCo); returns (file name, text)."""
    plan = PushPlan.from_dict(store["plan"])
    spec = explorer.part(store["part"])
    tool = explorer.tool(store["tool"])
    stem = _SAFE_NAME.sub("_", plan.part_name)
    if which == "get-plan":
        return (f"{stem}-plan.json",
                json.dumps(_plain(plan_to_json(plan)), indent=2, allow_nan=False) + "\n")
    if which == "get-path":
        if not plan.ok:
            raise InputError("robot path", plan.status.value,
                             "an ok plan (the uncertainty set does not fit)")
        from .path import path_to_csv, robot_path

        return f"{stem}-path.csv", path_to_csv(robot_path(plan, spec.part, tool_name=tool.name))
    from .report import report_html

    return (f"{stem}-report.html", report_html(plan, spec.part, tool.tool, tool_name=tool.name,
                                               trials=REPORT_TRIALS, mujoco_trials=0))


def serve(app: Any, port: int, *, stream: TextIO | None = None,
          ready: threading.Event | None = None) -> None:
    """Serve ``app`` on http://127.0.0.1:``port``/ until interrupted (Ctrl-C).

    The address is printed to ``stream`` once the socket is bound (a port in use is an
    :class:`InputError` naming ``--port``); request logging is off. ``KeyboardInterrupt``
    closes the socket and propagates (the command line then exits with status 130).
    """
    import logging
    import sys

    from werkzeug.serving import make_server

    logging.getLogger("werkzeug").setLevel(logging.ERROR)
    # werkzeug reports a port in use on stderr and exits; one line naming --port instead.
    with socket.socket() as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((HOST, port))
        except OSError as exc:
            raise InputError("--port", port, f"a free port ({exc.strerror})") from None
    server = make_server(HOST, port, app.server, threaded=True)
    out = stream if stream is not None else sys.stdout
    out.write(f"pushplan explore: http://{HOST}:{server.port}/ (Ctrl-C stops it)\n")
    out.flush()
    if ready is not None:
        ready.set()
    try:
        # socketserver's loop, not werkzeug's: werkzeug's serve_forever swallows
        # KeyboardInterrupt, so a Ctrl-C during serving would exit with status 0.
        socketserver.BaseServer.serve_forever(server)
    finally:
        server.server_close()
