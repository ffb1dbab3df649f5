"""Computing a corner's capture set (``docs/capture.md``), with an on-disk cache.

:func:`capture_set` lays the grid of starts of :func:`pushplan.capture_set.start_grid` over
the paper's (C_x, ϑ) plane for one corner of a part and the tool at its eq. (16) rotation γ,
and fills the three tiers of :class:`~pushplan.capture_set.CaptureSet`:

* ``analytic``: eqs. (2)–(7) (:func:`pushplan.mechanics.stage2.capture_region`);
* ``guaranteed``: :func:`pushplan.mechanics.robust.guaranteed_capture`;
* ``simulated``: every start whose first contact falls on one of the corner's facets is
  pushed by the own quasi-static simulator, the real outline, under the pressure
  family's first model, and the starts it captures under all the others in one batch. It
  is captured when every push ends with that corner between the fingers, settled at the
  stage-3 rest (ϑ_f to within :data:`ORIENTATION_TOLERANCE`; with finger friction, in the
  rest interval of eq. 17), and both rest contacts at least the rest margin from their
  facets' ends. The worst settle distance over the models is kept per start.

:class:`CaptureCache` stores sets on disk keyed by the part, the tool, μ_c, the settings
and :data:`CAPTURE_VERSION`.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from ..capture_set import (
    REST_MARGIN,
    CaptureSet,
    first_contact,
    rest_contacts_clear,
    start_grid,
    start_poses,
    theta_rows,
)
from ..errors import InputError
from ..geometry import FloatArray, Pose, wrap_angle
from ..mechanics.friction import friction_ambiguity
from ..mechanics.robust import guaranteed_capture
from ..mechanics.stage2 import capture_region, check_friction
from ..mechanics.symmetry import ToolRotationResult, best_tool_rotations
from ..part import Part, PartCorner
from ..planning import default_clearance
from ..progress import Progress
from ..tool import Tool
from .montecarlo import simulate_parallel
from .pressure import PRESSURE_FAMILY, pressure_family
from .quasistatic import SimSettings
from .scene import PushScene, SupportPressure

__all__ = [
    "CAPTURE_VERSION",
    "ORIENTATION_TOLERANCE",
    "RESOLUTION_FRACTION",
    "ANGLE_RESOLUTION",
    "default_resolution",
    "capture_set",
    "default_corner",
    "CaptureCache",
]

#: Bumped whenever what a capture set holds changes (a cached set of another version is
#: computed again). 2: the guaranteed tier no longer takes eqs. 2–7 starts unproven.
CAPTURE_VERSION = 2
#: A simulated push ends at the plan's rest when its orientation is within this of ϑ_f.
ORIENTATION_TOLERANCE = math.radians(0.5)
#: The default grid spacing across the push, as a fraction of the part's radius ρ.
RESOLUTION_FRACTION = 0.1
#: The default grid spacing in the orientation ϑ0 (radians): 5 degrees.
ANGLE_RESOLUTION = math.radians(5.0)


def default_resolution(part: Part) -> tuple[float, float]:
    """The grid spacing :func:`capture_set` uses by default: (RESOLUTION_FRACTION · ρ,
    ANGLE_RESOLUTION), ρ the part's radius (:meth:`Part.radius`), in the part's unit.

    (The command line passes its own, 5 mm × 5° unless ``--resolution`` says otherwise.)
    """
    return (RESOLUTION_FRACTION * part.radius(), ANGLE_RESOLUTION)


def default_corner(part: Part, tool: Tool, mu_contact: float = 0.0) -> int:
    """The corner ``plan`` ranks first for the part at rest and known exactly."""
    from ..planning import plan_push

    return plan_push(part, tool, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
                     mu_contact=mu_contact).corner_index


def _rest_window(pc: PartCorner, tool_g: Tool, theta_f: float,
                 mu: float) -> tuple[float, float]:
    """The orientations the part may come to rest at: ϑ_f, or eq. (17)'s interval."""
    tol = ORIENTATION_TOLERANCE
    if mu <= 0:
        return (theta_f - tol, theta_f + tol)
    n, m = tool_g.n, tool_g.m
    amb = friction_ambiguity(pc.corner, Tool((float(n[0]), float(n[1])),
                                             (float(m[0]), float(m[1]))), mu)
    lo, hi = amb.interval
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return (theta_f - tol, theta_f + tol)
    return (min(lo, theta_f) - tol, max(hi, theta_f) + tol)


def _corner_rotation(part: Part, tool: Tool, corner: int | None,
                     mu: float) -> tuple[int, PartCorner, ToolRotationResult, Tool]:
    """The corner's index and model, the tool rotation γ as ``plan`` chooses it (eq. 16,
    moved where the rest contacts are too near the facets' ends) and the tool turned by it.

    Raises :class:`InputError` for a corner with no stable rest between the fingers.
    """
    r = tool.finger_radius
    k = default_corner(part, tool, mu) if corner is None else int(corner)
    pc = part.corner(k, r)
    base = tool.with_rotation(0.0)
    rot = best_tool_rotations([pc.corner], base)[0]
    if rot.stage3.stable and not bool(rest_contacts_clear(pc, base.with_rotation(rot.gamma),
                                                          rot.stage3.theta_f, REST_MARGIN)):
        from ..planning import clear_rest_rotation

        rot = clear_rest_rotation(pc, base, rot)  # γ as the planner chooses it
    if not rot.stage3.stable:
        raise InputError("corner", k, "a corner with a stable rest between the fingers "
                         f"(stage 3 of this one: {rot.stage3.status.value})")
    return k, pc, rot, base.with_rotation(rot.gamma)


def _analytic_tier(pc: PartCorner, tool_g: Tool, mu: float, cx: FloatArray,
                   tt: FloatArray) -> np.ndarray:
    """The analytic tier: eqs. (2)–(7) at the effective vertex C', over the (I, J) grid."""
    reg = capture_region(pc, tool_g, mu)
    off = pc.frame.inverse_apply(np.asarray(pc.effective_vertex))  # C' in P
    cx_eff = cx + off[0] * np.cos(tt) - off[1] * np.sin(tt)
    return reg.contains(cx_eff, tt)


def _push_under_models(template: PushScene, models: tuple[SupportPressure, ...],
                       alive: np.ndarray, poses: FloatArray, worst: FloatArray, *,
                       pc: PartCorner, tool_g: Tool, theta_f: float,
                       window: tuple[float, float], rest_margin: float, cfg: SimSettings,
                       workers: int, progress: bool | None) -> tuple[np.ndarray, int]:
    """Push the starts ``alive`` (flat grid indices) under the pressure models.

    A start stays alive while every push ends successfully, settled in the rest ``window``
    with both rest contacts clear of the facets' ends; ``worst`` (flat) takes the largest
    settle distance. The first model pushes every start; the starts it captures (most fail
    there) are then pushed under all the other models in one batch, which costs about half
    as much as one batch per model: a batch's cost is mostly per step, not per push.
    Returns the starts still alive and how many pushes were made.
    """
    pushes = 0
    total = len(alive) * len(models)
    with Progress(max(total, 1), "capture", enabled=progress) as bar:
        for stage, group in enumerate((models[:1], models[1:])):
            if alive.size == 0 or not group:
                continue
            scenes = [replace(template, pressure=model,
                              part_pose=Pose(float(poses[i, 0]), float(poses[i, 1]),
                                             float(poses[i, 2])))
                      for model in group for i in alive]
            out = simulate_parallel(scenes, cfg, workers=workers, bar=bar,
                                    stop_early=True)
            pushes += len(scenes)
            vt = out["pose"][:, 2] + pc.frame.theta
            vt = theta_f + wrap_angle(vt - theta_f)
            ok = np.asarray(out["valid"], dtype=bool) & np.asarray(out["success"], dtype=bool)
            ok &= np.isfinite(out["settle"]) & (vt >= window[0]) & (vt <= window[1])
            ok &= rest_contacts_clear(pc, tool_g, vt, rest_margin)
            ok = ok.reshape(len(group), alive.size)
            settle = np.where(ok, out["settle"].reshape(len(group), alive.size), 0.0)
            keep = np.all(ok, axis=0)
            worst[alive[keep]] = np.maximum(worst[alive[keep]], settle[:, keep].max(axis=0))
            if stage == 0:
                bar.advance(int(np.count_nonzero(~keep)) * (len(models) - 1))  # not pushed
            alive = alive[keep]
    return alive, pushes


def start_scene(part: Part, pc: PartCorner, tool_g: Tool, mu: float, push_distance: float,
                speed: float | None = None) -> PushScene:
    """The push a capture set makes from every start, the part still at pose 0 (the
    starts replace ``part_pose``): the tool at γ at the origin, pushing along y_G."""
    return PushScene(
        outline=part.outline, com=part.com, part_pose=Pose(0.0, 0.0, 0.0),
        finger_n=(float(tool_g.n[0]), float(tool_g.n[1])),
        finger_m=(float(tool_g.m[0]), float(tool_g.m[1])), tool_start=Pose(0.0, 0.0, 0.0),
        push_distance=push_distance, finger_radius=tool_g.finger_radius, mu_contact=mu,
        corner_index=pc.index, speed=speed)


def _simulated_tier(part: Part, pc: PartCorner, tool_g: Tool, theta_f: float, mu: float,
                    cx: FloatArray, tt: FloatArray, *, clearance: float,
                    pressure_models: tuple[str, ...], rest_margin: float,
                    push_distance: float | None, cfg: SimSettings, workers: int | None,
                    progress: bool | None) -> tuple[np.ndarray, np.ndarray, int]:
    """The simulated tier over the (I, J) grid, the worst settle distance of each captured
    start (NaN elsewhere) and how many pushes were made (see the module docstring)."""
    spread = float(np.hypot(*(tool_g.m - tool_g.n)))
    dist = 4.0 * (part.radius() + spread) if push_distance is None else float(push_distance)
    fc = first_contact(part, pc, tool_g, cx, tt)
    todo = np.flatnonzero((fc == 1).ravel())
    poses = start_poses(part, pc, tool_g, cx, tt, clearance).reshape(-1, 3)
    models = pressure_family(tuple(pressure_models), part.outline, part.com)
    window = _rest_window(pc, tool_g, theta_f, mu)
    clear_at = rest_contacts_clear(pc, tool_g, np.array([theta_f]), rest_margin)
    worst = np.zeros(cx.size)
    alive = todo if bool(clear_at[0]) else todo[:0]
    n_workers = int(workers) if workers is not None else (os.cpu_count() or 1)
    template = start_scene(part, pc, tool_g, mu, dist)
    alive, pushes = _push_under_models(
        template, models, alive, poses, worst, pc=pc, tool_g=tool_g, theta_f=theta_f,
        window=window, rest_margin=rest_margin, cfg=cfg, workers=n_workers, progress=progress)
    captured = np.zeros(cx.size, dtype=bool)
    captured[alive] = True
    simulated = captured.reshape(cx.shape)
    dmap = np.where(simulated, worst.reshape(cx.shape), np.nan)
    return simulated, dmap, pushes


def _grid(a: np.ndarray) -> tuple[tuple[bool, ...], ...]:
    return tuple(tuple(bool(v) for v in row) for row in a)


def capture_set(part: Part, tool: Tool, *, corner: int | None = None,
                mu_contact: float = 0.0,
                resolution: tuple[float, float] | None = None,
                clearance: float | None = None,
                pressure_models: tuple[str, ...] = PRESSURE_FAMILY,
                rest_margin: float = REST_MARGIN, push_distance: float | None = None,
                theta_window: tuple[float, float] | None = None,
                settings: SimSettings | None = None, workers: int | None = None,
                progress: bool | None = None) -> CaptureSet:
    """The capture set of one corner of ``part`` for ``tool`` (``docs/capture.md``).

    Parameters
    ----------
    part : Part
    tool : Tool
        Fingers at γ = 0 and the finger radius; γ is chosen by eq. (16) as ``plan`` does.
    corner : int, optional
        The vertex (index in the outline as given); default :func:`default_corner`.
    mu_contact : float
        Finger friction μ_c.
    resolution : (float, float), optional
        Largest grid spacing (ΔC_x in the part's unit, Δϑ in radians); default
        :func:`default_resolution`, (0.1 ρ, 5°).
    clearance : float, optional
        The gap between the nearer finger and the part at each start; default
        :func:`~pushplan.planning.default_clearance`, 0.1 ρ.
    pressure_models : tuple of str
        The pressure family (:func:`pushplan.sim.pressure.pressure_family`).
    rest_margin : float
        See :data:`pushplan.capture_set.REST_MARGIN`.
    push_distance : float, optional
        The simulated tool travel (default 4 (ρ + spread), ρ the part's radius).
    theta_window : (float, float), optional
        Only the grid's orientations ϑ0 within this window (and one row beyond each end).
    settings : SimSettings, optional
    workers : int, optional
        Processes (default: every core).
    progress : bool, optional
        A progress bar on a terminal (default: when stderr is a terminal).

    Returns
    -------
    CaptureSet
    """
    mu = check_friction("mu_contact", mu_contact)
    resolution = default_resolution(part) if resolution is None else resolution
    clearance = default_clearance(part) if clearance is None else clearance
    k, pc, rot, tool_g = _corner_rotation(part, tool, corner, mu)
    theta_f = float(rot.stage3.theta_f)
    vx, th = start_grid(pc, tool_g, resolution, theta_window)
    cx, tt = np.meshgrid(vx, th)  # (I, J)
    analytic = _analytic_tier(pc, tool_g, mu, cx, tt)
    # (The guaranteed tier takes the margin as a length: the shorter facet's share.)
    guaranteed = guaranteed_capture(part, k, tool_g, mu, cx, tt,
                                    rest_margin=rest_margin * min(pc.length_m, pc.length_n))
    cfg = settings or SimSettings()
    simulated, dmap, pushes = _simulated_tier(
        part, pc, tool_g, theta_f, mu, cx, tt, clearance=clearance,
        pressure_models=pressure_models, rest_margin=rest_margin, push_distance=push_distance,
        cfg=cfg, workers=workers, progress=progress)
    return CaptureSet(
        part_name=part.name, corner_index=k, alpha=pc.alpha, gamma=float(rot.gamma),
        finger_n=(float(tool_g.n[0]), float(tool_g.n[1])),
        finger_m=(float(tool_g.m[0]), float(tool_g.m[1])), finger_radius=tool.finger_radius,
        mu_contact=mu, clearance=float(clearance), theta_f=theta_f,
        vertex_x=tuple(float(v) for v in vx), theta=tuple(float(v) for v in th),
        analytic=_grid(analytic), guaranteed=_grid(guaranteed), simulated=_grid(simulated),
        push_distance=tuple(tuple(float(v) for v in row) for row in dmap),
        pressure_models=tuple(pressure_models), rest_margin=rest_margin,
        settle_tolerance=cfg.settle_tolerance, pushes=pushes)


def _cache_dir() -> Path:
    env = os.environ.get("PUSHPLAN_CACHE")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "pushplan"


class DiskCache:
    """A folder of cached JSON files: ``$PUSHPLAN_CACHE``, else ``$XDG_CACHE_HOME/pushplan``,
    else ``~/.cache/pushplan``. ``enabled=False`` neither reads nor writes; ``hits`` and
    ``misses`` count the reads."""

    def __init__(self, folder: str | os.PathLike[str] | None = None, *,
                 enabled: bool = True) -> None:
        self.folder = Path(folder) if folder is not None else _cache_dir()
        self.enabled = enabled
        self.hits = 0
        self.misses = 0

    def _write(self, path: Path, text: str) -> None:
        """Keep ``text`` at ``path`` when enabled (a cache that cannot be written only
        costs time)."""
        if not self.enabled:
            return
        from ..output import write_atomic

        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            write_atomic(path, text, force=True, field="cache")
        except (OSError, InputError):
            pass


class CaptureCache(DiskCache):
    """Capture sets on disk, one JSON file each, keyed by everything they depend on
    (:class:`DiskCache`'s folder). A file that cannot be read is computed again.
    """

    @staticmethod
    def key(part: Part, tool: Tool, options: dict[str, Any]) -> str:
        doc = {"version": CAPTURE_VERSION, "outline": part.outline, "com": part.com,
               "name": part.name, "finger_n": tool.with_rotation(0.0).n.tolist(),
               "finger_m": tool.with_rotation(0.0).m.tolist(), "radius": tool.finger_radius,
               "options": options}
        return hashlib.sha256(json.dumps(doc, sort_keys=True, default=repr).encode()
                              ).hexdigest()[:32]

    def get(self, part: Part, tool: Tool, **options: Any) -> CaptureSet:
        """The capture set of :func:`capture_set` with ``options``, from disk if there.

        A grid or a clearance not given is keyed by its value for this part
        (:func:`default_resolution`, :func:`~pushplan.planning.default_clearance`).
        """
        if options.get("resolution") is None:
            options["resolution"] = default_resolution(part)
        if options.get("clearance") is None:
            options["clearance"] = default_clearance(part)
        opts = {k: v for k, v in options.items() if k not in ("progress", "workers")}
        window = options.get("theta_window")
        if window is not None:
            # Windows that select the same grid rows give the same set: key by the rows.
            k = options.get("corner")
            if k is None:
                k = default_corner(part, tool, float(options.get("mu_contact", 0.0)))
            alpha = part.corner(int(k), tool.finger_radius).alpha
            rows = theta_rows(alpha, float(options["resolution"][1]), window)
            if rows.size:
                opts["theta_window"] = ("rows", float(rows[0]), float(rows[-1]), rows.size)
        path = self.folder / f"capture-{self.key(part, tool, opts)}.json"
        if self.enabled and path.is_file():
            try:
                cs = CaptureSet.from_dict(json.loads(path.read_text()))
                self.hits += 1
                return cs
            except (OSError, ValueError, InputError):
                pass
        self.misses += 1
        cs = capture_set(part, tool, **options)
        self._write(path, json.dumps(cs.to_dict()))
        return cs
