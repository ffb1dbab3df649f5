"""The path's safety checks: the fingers swept along every segment against the part
(:func:`check_segments`), the clearance kept where the tool comes down or lifts off, and
the workspace box (:func:`check_workspace`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ..geometry import FloatArray, unit, wrap_angle
from ..polygon import signed_outline_distance
from .model import CONTACT_SEGMENTS, RobotPath, SegmentCheck, Waypoint, _pt

if TYPE_CHECKING:  # pragma: no cover

    from ..planning import PushPlan


def _outline_distance(points: FloatArray, outlines: FloatArray) -> FloatArray:
    """Distance from points (k, 2) to the nearest of several placed outlines (p, n, 2), < 0
    inside one (the plane's sweep test of :func:`check_segments`)."""
    d = np.stack([signed_outline_distance(points, o) for o in outlines])  # (p, k)
    return np.asarray(np.min(d, axis=0))


def check_segments(waypoints: tuple[Waypoint, ...], radius: float,
                   before: FloatArray, after: FloatArray, *, clearance: float,
                   part_height: float, step: float) -> tuple[SegmentCheck, ...]:
    """Sweep the fingers along every segment between waypoints and measure their distance
    to the part: the uncertainty set's outlines ``before`` the push, the final outline
    ``after`` it.

    A segment interpolates the tool's position, height and (shortest-way) rotation
    linearly, and the fingers' positions in the tool's frame (the gripper may open or
    close on the way); it is sampled so that no finger moves more than ``step`` between samples,
    and the distance is lowered by half a step (the most a disc can come closer between
    two samples), so the figure is a bound.
    """
    out = []
    pushed = False
    for a, b in zip(waypoints[:-1], waypoints[1:], strict=True):
        if a.name == "end-of-push":
            pushed = True
        contact = (a.name, b.name) in CONTACT_SEGMENTS
        fa = np.array([a.finger_n, a.finger_m])
        fb = np.array([b.finger_n, b.finger_m])
        # The fingers in the tool's frame at both ends (the opening may change on the way).
        la, lb = a.tool.inverse_apply(fa), b.tool.inverse_apply(fb)
        turn = float(wrap_angle(b.tool.theta - a.tool.theta))
        reach = float(np.max(np.hypot(*np.vstack([la, lb]).T)))
        move = max(float(np.max(np.hypot(*(fb - fa).T))), abs(turn) * reach
                   + float(np.max(np.hypot(*(lb - la).T))))
        count = max(2, int(math.ceil(move / step)) + 1)
        u = np.linspace(0.0, 1.0, count)
        x = a.tool.x + u * (b.tool.x - a.tool.x)
        y = a.tool.y + u * (b.tool.y - a.tool.y)
        th = a.tool.theta + u * turn
        c, sn = np.cos(th)[:, None], np.sin(th)[:, None]
        loc = la[None] + u[:, None, None] * (lb - la)[None]  # (count, 2, 2)
        pts = np.stack([c * loc[..., 0] - sn * loc[..., 1] + x[:, None],
                        sn * loc[..., 0] + c * loc[..., 1] + y[:, None]], axis=-1)
        obstacles = after if pushed else before
        gap = _outline_distance(pts.reshape(-1, 2), obstacles) - radius
        if count > 2:
            gap = gap - 0.5 * move / (count - 1)
        horizontal = float(np.min(gap))
        lowest = float(min(a.z, b.z))
        clear = contact or horizontal >= clearance * (1 - 1e-9) or \
            lowest >= part_height + clearance * (1 - 1e-9)
        out.append(SegmentCheck(a.name, b.name, "final pose" if pushed else "uncertainty set",
                                horizontal, lowest, bool(clear), contact))
    return tuple(out)


def _clear_back(plan: PushPlan, travel: float, obstacles: FloatArray, gap: float,
                back: float) -> float:
    """The tool travel ``travel`` or less, in steps of ``back``, where the fingers are at
    least ``gap`` from the outlines ``obstacles`` in the plane (a finger may pass beside the
    part), so the tool comes down or lifts off clear of it."""
    r = plan.finger_radius
    s = travel
    for _ in range(10_000):
        d = _outline_distance(plan.fingers_world(s), obstacles) - r
        if float(np.min(d)) >= gap:
            return s
        s -= back
    raise InputError("clearance", gap, "a clearance the fingers can reach behind the part")



def _raise_unclear(segments: tuple[SegmentCheck, ...], gap: float) -> None:
    """InputError for the first segment that comes within the clearance of the part."""
    for seg in segments:
        if not seg.clear:
            raise InputError("clearance", gap,
                             f"a path whose {seg.start} -> {seg.end} segment keeps the "
                             f"fingers that far from the part (they come within "
                             f"{seg.horizontal:.3g} of its {seg.obstacle} at height "
                             f"{seg.lowest:.3g})")



def check_workspace(path: RobotPath, workspace: tuple[tuple[float, float],
                                                      tuple[float, float],
                                                      tuple[float, float]]) -> None:
    """Every finger of every waypoint and profile sample inside the box ``workspace``."""
    box = np.asarray(workspace, dtype=float)
    if box.shape != (3, 2) or not np.all(np.isfinite(box)) or np.any(box[:, 0] >= box[:, 1]):
        raise InputError("workspace", workspace,
                         "three ranges (x0 < x1, y0 < y1, z0 < z1)")
    points = [(w.name, f, w.z) for w in path.waypoints for f in (w.finger_n, w.finger_m)]
    if path.profile:
        a = path.waypoint("approach")
        v = unit(path.push_direction)
        for i, (_, s, z) in enumerate(path.profile):
            for f in (a.finger_n, a.finger_m):
                p = np.asarray(f) + (s - a.travel) * v
                points.append((f"profile sample {i}", _pt(p), z))
    for name, (x, y), z in points:
        for axis, value, (lo, hi) in zip("xyz", (x, y, z), box, strict=True):
            if not lo <= value <= hi:
                raise InputError("workspace", f"{axis}0,{axis}1 = {lo:g},{hi:g}",
                                 f"a box that holds the {name} finger ({axis} = {value:.6g})")

