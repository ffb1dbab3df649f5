"""The path's files: JSON (:func:`path_to_json`) and CSV (:func:`path_to_csv`) in mm, degrees
and seconds, poses also as x, y, z and a quaternion, each with a header naming the part,
the tool, the plan's status and the pushplan version (:func:`write_path`).
"""

from __future__ import annotations

import csv
import io
import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .._serialize import _plain
from ..errors import InputError
from ..geometry import Pose, unit
from .model import RobotPath, Waypoint, _pt

if TYPE_CHECKING:  # pragma: no cover
    import os


#: The file formats :func:`write_path` writes, by suffix.
PATH_FORMATS = (".json", ".csv")


def _pose_json(p: Pose) -> dict[str, float]:
    return {"x_mm": p.x, "y_mm": p.y, "theta_deg": math.degrees(p.theta)}


def quaternion(theta: float) -> tuple[float, float, float, float]:
    """The unit quaternion (x, y, z, w) of a turn by ``theta`` about the z axis."""
    return (0.0, 0.0, math.sin(theta / 2), math.cos(theta / 2))


def _pose3d(w: Waypoint) -> dict[str, float]:
    qx, qy, qz, qw = quaternion(w.tool.theta)
    return {"x_mm": w.tool.x, "y_mm": w.tool.y, "z_mm": w.z, "qx": qx, "qy": qy, "qz": qz,
            "qw": qw}


def path_header(path: RobotPath) -> dict[str, Any]:
    """What a path file is for: the part, the tool, the plan's status and warnings, and the
    version of pushplan that wrote it."""
    from .._version import __version__

    return {"pushplan_version": __version__, "part": path.part_name, "tool": path.tool_name,
            "status": path.status.value, "plan_warnings": list(path.plan_warnings)}


def _nan_none(x: float) -> float | None:
    return x if math.isfinite(x) else None


def path_to_json(path: RobotPath) -> dict[str, Any]:
    """The path in files' units (mm, degrees, seconds), with ``schema_version``."""
    deg = math.degrees
    g = path.grasp
    w = path.wiggle
    out: dict[str, Any] = _plain({
        "schema_version": path.schema_version,
        "header": path_header(path),
        "frame": "world; tool poses are the tool file's frame (fingers at gamma = 0); z is "
                 "the finger tips' height above the support; quaternions (x, y, z, w) turn "
                 "about the world's z axis",
        "part": path.part_name,
        "corner_index": path.corner_index,
        "m_facet": list(path.m_facet),
        "n_facet": list(path.n_facet),
        "start_pose": _pose_json(path.start_pose),
        "final_pose": _pose_json(path.final_pose),
        "push_direction_deg": deg(path.push_direction),
        "gamma_deg": deg(path.gamma),
        "finger_radius_mm": path.finger_radius,
        "speed_mm_s": path.speed,
        "wiggle": None if w is None else {
            "amplitude_mm": w.amplitude, "frequency_hz": w.frequency,
            "peak_vertical_speed_mm_s": 2 * math.pi * w.amplitude * w.frequency},
        "clearance_mm": path.clearance,
        "earliest_contact_travel_mm": path.earliest_contact,
        "first_contact": {"finger": path.first_finger, "point_mm": list(path.first_contact),
                          "edge": list(path.first_edge)},
        "heights_mm": {"part": path.part_height, "part_assumed": path.part_height_assumed,
                       "push": path.push_height, "approach": path.approach_height,
                       "transit": path.transit_height},
        "workspace_mm": None if path.workspace is None else [list(r) for r in path.workspace],
        "waypoints": [{
            "name": p.name, "t_s": _nan_none(p.time), "travel_mm": _nan_none(p.travel),
            "z_mm": p.z, "tool": _pose_json(p.tool), "pose": _pose3d(p),
            "finger_n_mm": list(p.finger_n),
            "finger_m_mm": list(p.finger_m), "opening_mm": p.opening} for p in path.waypoints],
        "segments": [{"from": c.start, "to": c.end, "obstacle": c.obstacle,
                      "horizontal_clearance_mm": c.horizontal, "lowest_z_mm": c.lowest,
                      "contact": c.contact, "clear": c.clear} for c in path.segments],
        "profile": [{"t_s": t, "travel_mm": s, "z_mm": z} for t, s, z in path.profile],
        "grasp": {
            "axis_deg": deg(g.axis), "centre_mm": list(g.centre),
            "contact_n_mm": list(g.contact_n), "contact_m_mm": list(g.contact_m),
            "finger_n_mm": list(g.finger_n), "finger_m_mm": list(g.finger_m),
            "width_mm": g.width, "friction_needed": g.friction_needed,
            "edges": list(g.edges),
            "rule": "grasp line through the centre of mass; facet contacts first, then the "
                    "least friction needed, then the narrowest"},
        "warnings": list(path.warnings),
    })
    return out


#: The CSV columns, in order.
CSV_COLUMNS = ("kind", "name", "t_s", "travel_mm", "z_mm", "tool_x_mm", "tool_y_mm",
               "tool_theta_deg", "qx", "qy", "qz", "qw", "finger_n_x_mm", "finger_n_y_mm",
               "finger_m_x_mm", "finger_m_y_mm", "opening_mm")


def path_to_csv(path: RobotPath) -> str:
    """The path as CSV: ``#`` comment lines naming the part, the tool, the plan's status and
    the pushplan version (:func:`path_header`), then a header row (:data:`CSV_COLUMNS`), the
    waypoints and the profile.

    Profile rows (``kind`` = ``profile``) give the tool's pose and height at each sample of
    the wiggle profile; empty cells are values that do not apply (the grasp's time).
    """
    buf = io.StringIO()
    head = path_header(path)
    buf.write(f"# pushplan {head['pushplan_version']} robot path; part: {head['part']}; "
              f"tool: {head['tool'] or '-'}; status: {head['status']}\n")
    for w in head["plan_warnings"]:
        buf.write("# plan warning: " + " ".join(str(w).split()) + "\n")
    buf.write("# world frame, mm, degrees, seconds; z: finger tips above the support\n")
    out = csv.writer(buf, lineterminator="\n")
    out.writerow(CSV_COLUMNS)

    def num(x: float) -> str:  # to a micrometre (mm files) and a millionth of a second
        return "" if not math.isfinite(x) else f"{x:.6f}"

    def row(kind: str, w: Waypoint) -> list[str]:
        return [kind, w.name, num(w.time), num(w.travel), num(w.z), num(w.tool.x),
                num(w.tool.y), num(math.degrees(w.tool.theta)),
                *(f"{q:.9f}" for q in quaternion(w.tool.theta)), num(w.finger_n[0]),
                num(w.finger_n[1]), num(w.finger_m[0]), num(w.finger_m[1]), num(w.opening)]

    for w in path.waypoints:
        out.writerow(row("waypoint", w))
    if path.profile:
        a = path.waypoint("approach")
        v = unit(path.push_direction)
        for i, (t, s, z) in enumerate(path.profile):
            shift = (s - a.travel) * v
            tool = Pose(a.tool.x + float(shift[0]), a.tool.y + float(shift[1]), a.tool.theta)
            w = Waypoint(f"sample-{i}", s, t, z, tool,
                         _pt(np.asarray(a.finger_n) + shift), _pt(np.asarray(a.finger_m) + shift))
            out.writerow(row("profile", w))
    return buf.getvalue()


def write_path(path: RobotPath, file: str | os.PathLike[str], *, force: bool = False,
               field: str = "--path") -> None:
    """Write ``path`` as JSON or CSV (by the file's suffix), atomically."""
    from pathlib import Path

    from ..output import json_text, write_atomic

    suffix = Path(file).suffix.lower()
    if suffix not in PATH_FORMATS:
        raise InputError(field, str(file), "a file name ending in .json or .csv")
    if suffix == ".json":
        text = json_text(path_to_json(path))
    else:
        text = path_to_csv(path)
    write_atomic(file, text, force=force, field=field)
