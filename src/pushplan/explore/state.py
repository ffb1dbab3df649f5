"""The explorer's state (:class:`Explorer`): the part and tool files and uploads, read
again when they change, the plans and capture regions (eqs. 2–7) they give, and the checks
of a plan in MuJoCo or the own simulator running in threads.
"""

from __future__ import annotations

import base64
import binascii
import json
import math
import shutil
import tempfile
import threading
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError, PushplanError
from ..geometry import Pose
from ..io import PartSpec, ToolSpec, load_part_spec, load_tool
from ..output import write_atomic
from ..planning import PushPlan, plan_push
from .figures import capture_figure, outcome_summary
from .settings import (
    _SAFE_NAME,
    CAPTURE_CLEARANCE,
    CAPTURE_RESOLUTION,
    MUJOCO_TRIALS,
    PART_SUFFIXES,
    SIM_SPEED,
    TOOL_SUFFIXES,
)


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
        from ..mechanics.stage2 import capture_region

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
            from ..capture_set import CaptureSet
            from ..sim.capture import CaptureCache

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
    from ..sim.mujoco import run_push
    from ..sim.plan_scene import scene_from_plan
    from ..sim.verify import verification_poses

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
    from ..sim.verify import verify_plan

    if not plan.ok:
        raise InputError("plan", plan.status.value, "an ok plan (only those are checked)")
    v = verify_plan(plan, part, speed=SIM_SPEED).verified
    assert v is not None
    with job.lock:
        job.done = 1
    worst = (f"{math.degrees(v.worst_error):.2f}°" if math.isfinite(v.worst_error)
             else "a push that did not end between the fingers")
    return (f"own simulator, the check of pushplan plan: {v.succeeded} of {v.pushes} pushes "
            f"ended as planned under the support pressures "
            f"{', '.join(v.pressure_models)}; worst final orientation off the plan's: "
            f"{worst} (tolerance {math.degrees(v.tolerance):.2f}°): "
            f"{'passed' if v.passed else 'failed'}")
