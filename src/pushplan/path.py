"""The robot's path for a planned push: waypoints in the world frame, and the grasp after it.

A :class:`~pushplan.planning.PushPlan` says where the tool frame G starts, in which direction
ψ it moves and how far. A robot program wants more: where to go first without touching
anything, where the first finger meets the part, where the push ends, how to back off, and,
as the paper's conclusion suggests (Balorda & Bajd 1994, §IV: "the object can be grasped by
reorienting the gripper and closing the fingers"), where to close the fingers on the part at
its predicted final pose. :func:`robot_path` computes all of that; :func:`write_path` writes
it as JSON or CSV (mm, degrees, seconds; poses also as x, y, z and a quaternion), each file
with a header naming the part, the tool, the plan's status and the pushplan version.

Waypoints, in order (``docs/tutorial.md``); z is the finger tips' height above the support:

``transit-start``
    Above the approach at the transit height, the tool already turned to the push's γ.
``above-approach``
    The same place at the approach height (where the robot slows for the last descent).
``approach``
    Down at the push height, ``clearance`` of travel before the earliest contact that any
    pose of the uncertainty set allows (round fingers swept along the push against the
    outline), and at least ``clearance`` from every such pose in the plane.
``first-contact``
    At the nominal pose, where the first finger touches the outline (computed geometrically:
    each finger's disc swept along ψ until it meets the outline; stage 2 begins).
``end-of-push``
    The end of the planned push: both fingers on the corner's two facets at the predicted
    final pose.
``retreat``
    Back along the push by ``clearance`` or more, until the fingers are ``clearance`` from
    the part in the plane (pushing contacts open when the tool backs off).
``lift``
    Straight up to the transit height.
``above-pre-grasp``
    At the transit height, turned and opened for the grasp: the only turn of the tool near
    the part happens here, above it.
``pre-grasp`` and ``grasp``
    Down with the fingers open on the grasp line, ``clearance`` outside the outline (further
    if a finger would come down nearer the part), then closed on it.

Between waypoints the robot moves linearly (position, height, the tool's angle the shorter
way round, each finger's place in the tool's frame). :func:`check_segments` sweeps the
fingers along every segment that is not a contact on purpose and the path is refused if
one comes within ``clearance`` of the part in the plane while lower than the part's height
+ ``clearance``: before the push against every sampled pose of the uncertainty set, after
it against the predicted final pose. The part's height is not in the part file: give it
(``part_height``), else a quarter of the part's size is assumed and the path says so. With
a wiggle the fingers move as ``push_height + A sin(2π f t)`` with ``push_height ≥ A``, so
they never go below the support. An optional ``workspace`` box is checked for every finger
at every waypoint and profile sample.

The tool pose of each waypoint is the pose of the tool's own frame (the frame the tool file
gives the fingers in, at γ = 0) in the world: during the push it is G turned by γ, so the
fingers are ``tool.apply(finger_at_gamma_0)``; at the grasp it is turned so that the line
N → M lies along the grasp line, with the fingers' midpoint at the grasp centre.

How the grasp is chosen: the grasp line passes through the centre of mass (no torque when the
part is lifted), and the fingers close along it from outside until their discs touch the
outline. Among the lines through the CoM normal to an edge of the outline and 180 more
directions, the chosen one needs the least finger friction (tan of the largest angle between
the grasp line and a contact normal): among those that need no more than the plan's μ_c it is
the narrowest, else the one that needs the least friction. Parallel facets give grasps that
need no friction.
"""

from __future__ import annotations

import csv
import io
import json
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ._serialize import SCHEMA_VERSION, _plain, to_dict
from .errors import InputError
from .geometry import FloatArray, Pose, box_samples, check_finite, rotate, unit, wrap_angle
from .polygon import outline_distance, signed_outline_distance
from .tool import Wiggle

if TYPE_CHECKING:  # pragma: no cover
    import os

    from .part import Part
    from .planning import PushPlan

__all__ = ["SweepHit", "sweep_contact", "Waypoint", "Grasp", "RobotPath",
           "SegmentCheck", "robot_path", "check_segments", "check_workspace", "choose_grasp",
           "quaternion", "path_header", "path_to_json", "path_to_csv", "write_path",
           "PATH_FORMATS", "CONTACT_SEGMENTS", "PART_HEIGHT_FRACTION", "SPEED_FRACTION"]

#: The file formats :func:`write_path` writes, by suffix.
PATH_FORMATS = (".json", ".csv")
#: Wiggle samples per period in the time profile, and at most this many samples in all.
_SAMPLES_PER_PERIOD = 16
_MAX_SAMPLES = 20000


class SweepHit(NamedTuple):
    """Where discs moving in a straight line first touch a polygon (arrays over the discs).

    Attributes
    ----------
    travel : ndarray, shape (k,)
        Distance moved until contact (inf: never).
    edge : ndarray of int, shape (k,)
        The touched edge (from vertex ``edge`` to ``edge + 1``), −1 for a vertex contact or
        none.
    vertex : ndarray of int, shape (k,)
        The touched vertex, −1 for an edge contact or none.
    point : ndarray, shape (k, 2)
        The contact point on the outline.
    normal : ndarray, shape (k, 2)
        The outline's outward unit normal at the contact (towards the disc's centre).
    """

    travel: FloatArray
    edge: np.ndarray
    vertex: np.ndarray
    point: FloatArray
    normal: FloatArray


def sweep_contact(polygon: ArrayLike, centres: ArrayLike, radius: float,
                  direction: ArrayLike) -> SweepHit:
    """Move discs of ``radius`` along ``direction`` and find where each first meets a polygon.

    A disc touches a straight edge when its centre reaches the edge moved outwards by the
    radius, and a vertex when its centre comes within the radius of it; the first of these
    along the motion is the contact. Discs that already overlap the outline are not
    detected (start them outside). Leading dimensions broadcast (many placed outlines, or
    many directions, in one call).

    Parameters
    ----------
    polygon : array_like, shape (..., n, 2)
        A simple polygon, counter-clockwise (as :attr:`pushplan.part.Part.vertices`).
    centres : array_like, shape (..., k, 2) or (2,)
        The discs' centres at the start.
    radius : float
        The discs' radius (0: points).
    direction : array_like, shape (..., 2)
        The direction of motion (any length > 0).

    Returns
    -------
    SweepHit
        Arrays of shape (..., k) (points and normals (..., k, 2)).

    Examples
    --------
    >>> hit = sweep_contact([(0, 0), (10, 0), (10, 10), (0, 10)], [(5, -5)], 1.0, (0, 1))
    >>> float(hit.travel[0]), int(hit.edge[0])
    (4.0, 0)
    """
    p0 = np.asarray(polygon, dtype=float)
    c0 = np.asarray(centres, dtype=float)
    if c0.ndim == 1:
        c0 = c0[None, :]
    d = np.asarray(direction, dtype=float)
    u0 = d / np.hypot(d[..., 0], d[..., 1])[..., None]
    lead = np.broadcast_shapes(p0.shape[:-2], c0.shape[:-2], u0.shape[:-1])
    p = np.broadcast_to(p0, lead + p0.shape[-2:])
    c = np.broadcast_to(c0, lead + c0.shape[-2:])
    u = np.broadcast_to(u0, lead + (2,))
    xr = np.stack([u[..., 1], -u[..., 0]], axis=-1)  # to the right of the motion

    def along(q: FloatArray, axis: FloatArray) -> FloatArray:
        return np.asarray(np.einsum("...ji,...i->...j", q, axis))

    px, py = along(p, xr), along(p, u)  # (..., n)
    cx, cy = along(c, xr), along(c, u)  # (..., k)
    r = float(radius)
    size = float(np.max(np.ptp(p0.reshape(-1, 2), axis=0)))
    tol = 1e-9 * max(size, 1.0)
    # Vertices: the centre's line passes within r of the vertex.
    dx = px[..., None, :] - cx[..., :, None]  # (..., k, n)
    h2 = r * r - dx * dx
    tv = np.where(h2 >= 0.0, py[..., None, :] - np.sqrt(np.maximum(h2, 0.0))
                  - cy[..., :, None], np.inf)
    # Edges: the outer side of each edge, moved out by r, met while moving against its normal.
    nxt = np.roll(p, -1, axis=-2)
    e = nxt - p
    length = np.hypot(e[..., 0], e[..., 1])
    n_out = np.stack([e[..., 1], -e[..., 0]], axis=-1) / length[..., None]
    facing = np.einsum("...ni,...i->...n", n_out, u) < 0.0
    ao, bo = p + r * n_out, nxt + r * n_out
    aox, aoy, box, boy = along(ao, xr), along(ao, u), along(bo, xr), along(bo, u)
    span = box - aox
    ok_edge = facing & (span != 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (cx[..., :, None] - aox[..., None, :]) / np.where(ok_edge, span, 1.0)[..., None, :]
        te = np.where(ok_edge[..., None, :] & (s >= 0.0) & (s <= 1.0),
                      aoy[..., None, :] + s * (boy - aoy)[..., None, :] - cy[..., :, None],
                      np.inf)
    tv = np.where(tv >= -tol, tv, np.inf)
    te = np.where(te >= -tol, te, np.inf)
    iv = np.argmin(tv, axis=-1)
    ie = np.argmin(te, axis=-1)
    bv = np.take_along_axis(tv, iv[..., None], axis=-1)[..., 0]
    be = np.take_along_axis(te, ie[..., None], axis=-1)[..., 0]
    use_edge = be <= bv
    travel = np.maximum(np.where(use_edge, be, bv), 0.0)
    hit = np.isfinite(travel)
    edge = np.where(hit & use_edge, ie, -1)
    vertex = np.where(hit & ~use_edge, iv, -1)
    at = c + np.where(hit, travel, 0.0)[..., None] * u[..., None, :]

    def pick(q: FloatArray, idx: np.ndarray) -> FloatArray:
        full = np.broadcast_to(idx[..., None], idx.shape + (2,))
        return np.asarray(np.take_along_axis(q, full, axis=-2))

    rad = at - pick(p, iv)
    nr = np.hypot(rad[..., 0], rad[..., 1])[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        vn = np.where(nr > 0, rad / np.where(nr > 0, nr, 1.0), -u[..., None, :])
    normal = np.where(use_edge[..., None], pick(n_out, ie), vn)
    point = np.where(hit[..., None], at - r * normal, np.nan)
    normal = np.where(hit[..., None], normal, np.nan)
    return SweepHit(travel, edge, vertex, point, normal)


@dataclass(frozen=True)
class Waypoint:
    """One point of the robot's path, in the world frame.

    Attributes
    ----------
    name : str
        ``approach``, ``first-contact``, ``end-of-push``, ``retreat``, ``pre-grasp`` or
        ``grasp``.
    travel : float
        The tool's travel along the push from the plan's start (NaN off the push line).
    time : float
        Seconds from the approach at the push speed (NaN for the grasp).
    z : float
        The fingers' height from the wiggle profile at that time (0 without wiggling).
    tool : Pose
        The tool's own frame (its fingers at γ = 0) in the world.
    finger_n, finger_m : (x, y)
        The finger centres in the world.
    """

    name: str
    travel: float
    time: float
    z: float
    tool: Pose
    finger_n: tuple[float, float]
    finger_m: tuple[float, float]

    @property
    def opening(self) -> float:
        """The distance between the finger centres."""
        return math.dist(self.finger_n, self.finger_m)


@dataclass(frozen=True)
class Grasp:
    """The fingers closed on the part at its predicted final pose (world frame).

    Attributes
    ----------
    axis : float
        World angle of the grasp line, from N's side to M's.
    centre : (x, y)
        The centre of mass at the final pose; the grasp line passes through it.
    contact_n, contact_m : (x, y)
        Where the fingers touch the outline.
    finger_n, finger_m : (x, y)
        The finger centres when closed.
    width : float
        The distance between the two contact points.
    friction_needed : float
        tan of the largest angle between the grasp line and a contact normal: the finger
        friction the grasp needs to hold (0 for parallel facets).
    edges : (int, int)
        The touched edges of the outline as given (source index of each edge's first
        vertex, the edge running to the next vertex counter-clockwise), −1 for a vertex.
    """

    axis: float
    centre: tuple[float, float]
    contact_n: tuple[float, float]
    contact_m: tuple[float, float]
    finger_n: tuple[float, float]
    finger_m: tuple[float, float]
    width: float
    friction_needed: float
    edges: tuple[int, int]


#: Waypoint pairs where the fingers touch the part on purpose (the push, its release, the
#: grasp closing); every other segment must keep the clearance (:func:`check_segments`).
CONTACT_SEGMENTS = frozenset({("approach", "first-contact"), ("first-contact", "end-of-push"),
                              ("end-of-push", "retreat"), ("pre-grasp", "grasp")})
#: The part's height assumed when none is given, as a fraction of its largest extent.
PART_HEIGHT_FRACTION = 0.25
#: The push speed assumed when none is given: this fraction of the part's largest extent
#: per second.
SPEED_FRACTION = 0.1


@dataclass(frozen=True)
class SegmentCheck:
    """How close the fingers come to the part along one segment of the path.

    Attributes
    ----------
    start, end : str
        The segment's waypoints.
    obstacle : str
        ``uncertainty set`` (before the push: every sampled pose of the start box) or
        ``final pose`` (after it).
    horizontal : float
        The smallest distance, in the plane, between a finger's disc and the part's outline
        over the segment (< 0: overlapping in the plane).
    lowest : float
        The lowest finger-tip height over the segment.
    clear : bool
        ``horizontal >= clearance`` or ``lowest >= part_height + clearance``; contact
        segments (:data:`CONTACT_SEGMENTS`) count as clear.
    contact : bool
        A segment where the fingers touch the part on purpose.
    """

    start: str
    end: str
    obstacle: str
    horizontal: float
    lowest: float
    clear: bool
    contact: bool


@dataclass(frozen=True)
class RobotPath:
    """The robot's path for one plan (world frame, the part's length unit, radians).

    Attributes
    ----------
    part_name : str
    corner_index : int
    m_facet, n_facet : (int, int)
        The pushed corner's facets as the outline's source vertex indices (the corner, then
        the facet's far end).
    push_direction : float
        ψ, the world angle of the push.
    gamma : float
        The tool rotation γ.
    finger_radius : float
    speed : float
        The push speed (length per second).
    wiggle : Wiggle or None
    clearance : float
    earliest_contact : float
        The travel from the plan's start at which the first contact is possible for some pose
        of the uncertainty set.
    first_finger : str
        ``N`` or ``M``: the finger that touches first at the nominal pose.
    first_contact : (x, y)
        Its contact point on the outline (world).
    first_edge : (int, int)
        The touched edge as source vertex indices (−1, −1 for a vertex contact).
    start_pose, final_pose : Pose
        The part's nominal start pose and predicted final pose (body frame B in W).
    waypoints : tuple of Waypoint
    profile : tuple of (t, travel, z)
        With wiggling: the time profile of the push from the approach to its end.
    grasp : Grasp
    warnings : tuple of str
        About the path (an assumed part height, a first contact off the facet, a grasp that
        needs more friction than μ_c).
    status : str
        The plan's status (``ok`` or ``no-plan``); a path of a ``no-plan`` is written only
        when asked (``--force-path``).
    plan_warnings : tuple of str
        The plan's own warnings.
    tool_name : str
    part_height, push_height, approach_height, transit_height : float
        The heights above the support (finger tips), in the part's unit.
    part_height_assumed : bool
        The part's height was not given (:data:`PART_HEIGHT_FRACTION` of its size).
    segments : tuple of SegmentCheck
        The sweep of the fingers along every segment (:func:`check_segments`).
    workspace : ((x0, x1), (y0, y1), (z0, z1)) or None
        The box the fingers were checked against.
    """

    part_name: str
    corner_index: int
    m_facet: tuple[int, int]
    n_facet: tuple[int, int]
    push_direction: float
    gamma: float
    finger_radius: float
    speed: float
    wiggle: Wiggle | None
    clearance: float
    earliest_contact: float
    first_finger: str
    first_contact: tuple[float, float]
    first_edge: tuple[int, int]
    start_pose: Pose
    final_pose: Pose
    waypoints: tuple[Waypoint, ...]
    profile: tuple[tuple[float, float, float], ...]
    grasp: Grasp
    warnings: tuple[str, ...]
    status: str = "ok"
    plan_warnings: tuple[str, ...] = ()
    tool_name: str = ""
    part_height: float = math.nan
    part_height_assumed: bool = False
    push_height: float = 0.0
    approach_height: float = math.nan
    transit_height: float = math.nan
    segments: tuple[SegmentCheck, ...] = ()
    workspace: tuple[tuple[float, float], tuple[float, float],
                     tuple[float, float]] | None = None
    schema_version: int = SCHEMA_VERSION

    def waypoint(self, name: str) -> Waypoint:
        """The waypoint called ``name``."""
        for w in self.waypoints:
            if w.name == name:
                return w
        raise KeyError(name)

    def to_dict(self) -> dict[str, Any]:
        return to_dict(self)


def _pt(a: ArrayLike) -> tuple[float, float]:
    v = np.asarray(a, dtype=float)
    return (float(v[0]), float(v[1]))


def choose_grasp(outline: ArrayLike, com: ArrayLike, finger_radius: float, *,
                 clearance: float | None = None,
                 source_index: tuple[int, ...] | None = None,
                 directions: int = 180) -> tuple[Grasp, tuple[float, float], tuple[float, float]]:
    """The grasp on a placed outline (see the module's docstring for the rule).

    Parameters
    ----------
    outline : array_like, shape (n, 2)
        The part's outline where it lies, counter-clockwise.
    com : array_like, shape (2,)
        The centre of mass there.
    finger_radius : float
    clearance : float, optional
        How far outside the outline the open fingers come down (the pre-grasp). Default
        L / 10, L the outline's largest extent (as :func:`robot_path`).
    source_index : tuple of int, optional
        The vertices' indices as given (for :attr:`Grasp.edges`).
    directions : int
        Grasp directions tried besides the edge normals.

    Returns
    -------
    grasp : Grasp
    open_n, open_m : (x, y)
        The finger centres at the pre-grasp.

    Examples
    --------
    >>> g, _, _ = choose_grasp([(0, 0), (100, 0), (100, 80), (0, 80)], (40, 30), 0.0)
    >>> round(math.degrees(g.axis)), round(g.width), g.friction_needed
    (90, 80, 0.0)
    """
    p = np.asarray(outline, dtype=float)
    t = np.asarray(com, dtype=float)
    r = float(finger_radius)
    src = source_index or tuple(range(len(p)))
    e = np.roll(p, -1, axis=0) - p
    normals = np.arctan2(-e[:, 0], e[:, 1])  # outward normal angles of a CCW outline
    phi = np.concatenate([normals % math.pi,
                          np.linspace(0.0, math.pi, directions, endpoint=False)])
    d = unit(phi)  # (C, 2)
    size = float(np.max(np.ptp(p, axis=0)))
    if clearance is None:
        clearance = 0.1 * size
    tol = 1e-9 * max(size, 1.0)
    # The line T + s d crosses edge j at s; the nearest crossing on each side is where the
    # line leaves the part.
    den = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]  # (C, n)
    rel = p - t
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (rel[:, 0] * e[:, 1] - rel[:, 1] * e[:, 0])[None, :] / den
        w = (rel[None, :, 0] * d[:, None, 1] - rel[None, :, 1] * d[:, None, 0]) / den
    crossing = (den != 0.0) & (w >= 0.0) & (w <= 1.0)
    exits = (np.where(crossing & (s > 0), s, np.inf).min(axis=1),
             np.where(crossing & (s < 0), s, -np.inf).max(axis=1))
    offsets = np.linspace(0.0, max(40.0 * r, 1e-3 * size), 321)
    valid = np.isfinite(exits[0]) & np.isfinite(exits[1])
    sides = []
    for sign, s_exit in zip((1.0, -1.0), exits, strict=True):
        out = sign * d  # (C, 2)
        s_e = np.where(valid, s_exit, 0.0)
        # The first free disc position beyond the exit, then close the finger from there.
        cs = (t + s_e[:, None] * d)[:, None, :] + offsets[None, :, None] * out[:, None, :]
        free = outline_distance(cs, p) > r + tol  # (C, K)
        ok = valid & np.any(free, axis=1)
        start = cs[np.arange(len(phi)), np.argmax(free, axis=1)]
        hit = sweep_contact(p, start[:, None, :], r, -out)
        travel = hit.travel[:, 0]
        ok &= np.isfinite(travel)
        centre = start - np.where(ok, travel, 0.0)[:, None] * out
        open_c = centre + clearance * out
        back = sweep_contact(p, open_c[:, None, :], r, -out).travel[:, 0]
        ok &= (outline_distance(open_c, p) > r + tol) & (back >= clearance - 1e-6 * size)
        cosang = np.clip(np.sum(hit.normal[:, 0] * out, axis=1), -1.0, 1.0)
        sides.append((ok, centre, open_c, hit.point[:, 0], np.arccos(np.where(ok, cosang, 1.0)),
                      hit.edge[:, 0], hit.vertex[:, 0]))
    (ok_m, cm, om, pm, am, em, vm), (ok_n, cn, on, pn, an, en, vn) = sides
    usable = ok_m & ok_n
    if not np.any(usable):
        raise InputError("part", "outline", "an outline the fingers can close on through "
                         "the centre of mass")
    need = np.tan(np.minimum(np.maximum(am, an), math.radians(89.9)))
    width = np.hypot(*(pm - pn).T)
    # Facet contacts before vertex contacts, then the least friction (to 0.001), then the
    # narrowest.
    vertices = (vm >= 0).astype(float) + (vn >= 0)
    idx = np.flatnonzero(usable)
    k = int(idx[np.lexsort((width[idx], np.round(need[idx], 3), vertices[idx]))[0]])
    g = Grasp(axis=float(phi[k]), centre=_pt(t), contact_n=_pt(pn[k]), contact_m=_pt(pm[k]),
              finger_n=_pt(cn[k]), finger_m=_pt(cm[k]), width=float(width[k]),
              friction_needed=float(need[k]),
              edges=(src[en[k]] if en[k] >= 0 else -1, src[em[k]] if em[k] >= 0 else -1))
    return g, _pt(on[k]), _pt(om[k])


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


class _PathOptions(NamedTuple):
    """The options of :func:`robot_path` checked, the defaults filled in from the part's
    size L (its largest extent)."""

    size: float
    speed: float
    clearance: float
    part_height: float
    part_height_assumed: bool
    push_height: float
    approach_height: float
    transit_height: float


def _path_options(part: Part, wiggle: Wiggle | None, speed: float | None,
                  clearance: float | None, part_height: float | None,
                  push_height: float | None, approach_height: float | None,
                  transit_height: float | None) -> _PathOptions:
    """The push speed, the clearance and the heights of :func:`robot_path`, each checked in
    turn (InputError naming the option); the support, the push, the approach and the
    transit heights in order."""
    size = float(np.max(np.ptp(part.vertices, axis=0)))
    v_speed = SPEED_FRACTION * size if speed is None else check_finite("speed", speed)
    if v_speed <= 0:
        raise InputError("speed", speed, "a push speed > 0")
    gap = 0.1 * size if clearance is None else check_finite("clearance", clearance)
    if gap <= 0:
        raise InputError("clearance", clearance, "a clearance > 0")
    height_assumed = part_height is None
    h_part = PART_HEIGHT_FRACTION * size if part_height is None else \
        check_finite("part_height", part_height)
    if h_part <= 0:
        raise InputError("part_height", part_height, "the part's height above the support > 0")
    amp = 0.0 if wiggle is None else wiggle.amplitude
    h_push = amp if push_height is None else check_finite("push_height", push_height)
    if h_push < amp:
        raise InputError("push_height", push_height,
                         f"a height >= the wiggle's amplitude {amp:g} (the fingers must not "
                         "go below the support)")
    if h_push >= h_part:
        raise InputError("push_height", h_push, f"a height below the part's height {h_part:g}")
    h_approach = h_part + gap if approach_height is None else \
        check_finite("approach_height", approach_height)
    h_transit = h_part + 2 * gap if transit_height is None else \
        check_finite("transit_height", transit_height)
    if h_transit < h_part + gap * (1 - 1e-9):
        raise InputError("transit_height", h_transit,
                         f"a height >= the part's height + the clearance ({h_part + gap:g}): "
                         "the tool turns at the transit height")
    if not h_push <= h_approach <= h_transit:
        raise InputError("approach_height", h_approach,
                         f"a height between the push height {h_push:g} and the transit "
                         f"height {h_transit:g}")
    return _PathOptions(size, v_speed, gap, h_part, height_assumed, h_push, h_approach,
                        h_transit)


def _earliest_contact(plan: PushPlan, outline: FloatArray,
                      samples: int) -> tuple[float, FloatArray]:
    """The least tool travel at which a finger may meet the part over the plan's uncertainty
    set (``samples`` orientations), and the sampled outlines in the world, shape
    (k, n, 2)."""
    poses = box_samples(plan.pose, plan.uncertainty, num=samples)
    worlds = rotate(outline[None, :, :], poses[:, None, 2]) + poses[:, None, :2]
    hits = sweep_contact(worlds, plan.fingers_world(0.0), plan.finger_radius, unit(plan.psi))
    earliest = float(np.min(hits.travel))
    if not math.isfinite(earliest):
        raise InputError("plan", plan.part_name, "a plan whose fingers meet the part")
    return earliest, worlds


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


class _FirstContact(NamedTuple):
    """Where the push first meets the part at the nominal pose."""

    finger: str  # "N" or "M"
    travel: float
    edge: tuple[int, int]  # the file's vertex indices; (-1, -1) at a vertex
    on_edge: bool
    point: tuple[float, float]


def _first_contact(plan: PushPlan, outline: FloatArray, src: tuple[int, ...]) -> _FirstContact:
    """The finger that first meets the part at the plan's nominal pose, the travel, the
    outline's edge (as in the file) and the point of contact."""
    nominal = plan.pose.apply(outline)
    hit = sweep_contact(nominal, plan.fingers_world(0.0), plan.finger_radius, unit(plan.psi))
    k = int(np.argmin(hit.travel))
    edge = int(hit.edge[k])
    first_edge = (src[edge], src[(edge + 1) % len(outline)]) if edge >= 0 else (-1, -1)
    return _FirstContact("NM"[k], float(hit.travel[k]), first_edge, edge >= 0,
                         _pt(hit.point[k]))


def _push_warnings(plan: PushPlan, wiggle: Wiggle | None, opts: _PathOptions,
                   first: _FirstContact, m_facet: tuple[int, int],
                   n_facet: tuple[int, int]) -> list[str]:
    """The path's warnings about the push: a wiggle the plan was not checked with, an
    assumed part height, a first contact off the finger's facet."""
    warnings: list[str] = []
    if wiggle is not None and (plan.verified is None or plan.verified.wiggle is None):
        warnings.append("the push distance and the plan's check are for pushes without "
                        "wiggling; `pushplan simulate --wiggle` or `--simulate-distance` "
                        "with the wiggle options checks wiggled ones")
    if opts.part_height_assumed:
        warnings.append(f"the part's height was not given: {opts.part_height:g} assumed "
                        f"({PART_HEIGHT_FRACTION:g} of its size; --part-height-mm)")
    own = m_facet if first.finger == "M" else n_facet
    if set(first.edge) != set(own):
        warnings.append(f"at the nominal pose finger {first.finger} first meets the outline "
                        f"at {'edge ' + str(first.edge) if first.on_edge else 'a vertex'}, "
                        f"not its facet {own}")
    return warnings


def _finger_height(t: float, push_height: float, wiggle: Wiggle | None) -> float:
    """The finger tips' height at time ``t`` of the push (§II-C: wiggled if ``wiggle``)."""
    if wiggle is None:
        return push_height
    return float(push_height
                 + wiggle.amplitude * math.sin(2 * math.pi * wiggle.frequency * t))


def _push_pose(plan: PushPlan, travel: float) -> Pose:
    """The tool's pose in the world after ``travel`` along the push."""
    g = np.asarray(plan.path_start, dtype=float) + travel * unit(plan.psi)
    return Pose(float(g[0]), float(g[1]), plan.psi - math.pi / 2 + plan.gamma)


def _waypoint(name: str, tool: Pose, z: float, base: FloatArray, travel: float = math.nan,
              t: float = math.nan, fingers: FloatArray | None = None) -> Waypoint:
    """A waypoint of the tool at ``tool`` and height ``z``; the fingers are ``base`` (N, M
    in G at γ = 0) moved by the tool unless given."""
    f = tool.apply(base) if fingers is None else fingers
    return Waypoint(name, float(travel), float(t), float(z), tool, _pt(f[0]), _pt(f[1]))


def _push_waypoints(plan: PushPlan, base: FloatArray, stops: list[tuple[str, float]],
                    times: list[float], opts: _PathOptions,
                    wiggle: Wiggle | None) -> list[Waypoint]:
    """Down at the approach from the transit height, then along the push: the approach,
    the first contact, the end of the push and the retreat (``stops``, at ``times``)."""
    start = _push_pose(plan, stops[0][1])
    wps = [_waypoint("transit-start", start, opts.transit_height, base),
           _waypoint("above-approach", start, opts.approach_height, base)]
    for (name, s), t in zip(stops, times, strict=True):
        z = _finger_height(t, opts.push_height, wiggle) \
            if name in ("first-contact", "end-of-push") else opts.push_height
        wps.append(_waypoint(name, _push_pose(plan, s), z, base, s, t))
    return wps


def _open_fingers(grasp: Grasp, opened: FloatArray, final_outline: FloatArray, r: float,
                  gap: float, back: float) -> FloatArray:
    """The open fingers (``opened``, N and M) further out along the grasp line, in steps of
    ``back``, until they come down ``gap`` from the part in the plane as well."""
    closed_f = np.array([grasp.finger_n, grasp.finger_m])
    outward = (opened - closed_f) / np.hypot(*(opened - closed_f).T)[:, None]
    for _ in range(10_000):
        # Relative slack: where the first opening lies exactly `gap` out, rounding must not
        # decide whether one more step is taken (the path then scales with the part).
        if float(np.min(_outline_distance(opened, final_outline))) - r >= gap * (1 - 1e-9):
            return opened
        opened = opened + back * outward
    raise InputError("clearance", gap, "a clearance the open fingers can keep at the grasp")


def _grasp_pose(grasp: Grasp, base: FloatArray, fn: ArrayLike, fm: ArrayLike) -> Pose:
    """The tool's pose that puts the fingers ``base`` (N, M in G at γ = 0) on the grasp
    line with their midpoint at that of ``fn`` and ``fm``."""
    base_n, base_m = base
    base_axis = math.atan2(float(base_m[1] - base_n[1]), float(base_m[0] - base_n[0]))
    mid0 = 0.5 * (base_n + base_m)
    th = grasp.axis - base_axis
    mid = 0.5 * (np.asarray(fn) + np.asarray(fm))
    org = mid - rotate(mid0, th)
    return Pose(float(org[0]), float(org[1]), th)


def _grasp_waypoints(plan: PushPlan, part: Part, final_outline: FloatArray, retreat: Pose,
                     base: FloatArray, opts: _PathOptions,
                     back: float) -> tuple[Grasp, list[Waypoint]]:
    """The grasp at the predicted final pose (:func:`choose_grasp`) and the moves to it
    from the retreat: lift, over the open fingers at the transit height, down, close."""
    r = plan.finger_radius
    gap = opts.clearance
    com = plan.final_pose.apply(np.asarray(part.com))
    grasp, open_n, open_m = choose_grasp(final_outline[0], com, r, clearance=gap,
                                         source_index=part.source_index)
    opened = _open_fingers(grasp, np.array([open_n, open_m]), final_outline, r, gap, back)
    open_pose = _grasp_pose(grasp, base, _pt(opened[0]), _pt(opened[1]))
    closed = _grasp_pose(grasp, base, grasp.finger_n, grasp.finger_m)
    return grasp, [
        _waypoint("lift", retreat, opts.transit_height, base),
        _waypoint("above-pre-grasp", open_pose, opts.transit_height, base, fingers=opened),
        _waypoint("pre-grasp", open_pose, opts.push_height, base, fingers=opened),
        Waypoint("grasp", math.nan, math.nan, opts.push_height, closed, grasp.finger_n,
                 grasp.finger_m)]


def _raise_unclear(segments: tuple[SegmentCheck, ...], gap: float) -> None:
    """InputError for the first segment that comes within the clearance of the part."""
    for seg in segments:
        if not seg.clear:
            raise InputError("clearance", gap,
                             f"a path whose {seg.start} -> {seg.end} segment keeps the "
                             f"fingers that far from the part (they come within "
                             f"{seg.horizontal:.3g} of its {seg.obstacle} at height "
                             f"{seg.lowest:.3g})")


def _wiggle_profile(wiggle: Wiggle | None, duration: float, s_approach: float,
                    speed: float, push_height: float) -> tuple[tuple[float, float, float], ...]:
    """(time, travel, finger height) sampled over the push from the approach, enough
    samples a wiggle period; empty without a wiggle."""
    if wiggle is None:
        return ()
    count = int(min(_MAX_SAMPLES, max(2, math.ceil(duration * wiggle.frequency
                                                   * _SAMPLES_PER_PERIOD) + 1)))
    return tuple((float(t), float(s_approach + speed * t),
                  _finger_height(float(t), push_height, wiggle))
                 for t in np.linspace(0.0, duration, count))


def robot_path(plan: PushPlan, part: Part, *, speed: float | None = None,
               wiggle: Wiggle | None = None, clearance: float | None = None,
               part_height: float | None = None, push_height: float | None = None,
               approach_height: float | None = None, transit_height: float | None = None,
               workspace: tuple[tuple[float, float], tuple[float, float],
                                tuple[float, float]] | None = None,
               tool_name: str = "", samples: int = 61) -> RobotPath:
    """The robot's path for ``plan`` of ``part`` (see the module's docstring).

    Lengths are in the part's unit; the defaults scale with the part's size L (its largest
    extent), so a part given in metres gets a path in metres.

    Parameters
    ----------
    plan : PushPlan
    part : Part
        The part the plan is for.
    speed : float, optional
        Push speed (length per second), > 0. Default L / 10 per second (``SPEED_FRACTION``
        × L; 10 mm/s for a part 100 mm across).
    wiggle : Wiggle or None
        Vertical finger oscillation during the push (§II-C, Fig. 12): the finger tips move
        as ``push_height + amplitude sin(2π f t)``, never below the support.
    clearance : float, optional
        Travel left before the earliest possible contact at the approach; the least distance
        in the plane between a finger and the part on every segment that is not a contact
        (and, at the transit height, above the part). Default L / 10. > 0.
    part_height : float, optional
        The part's height above the support (default ``PART_HEIGHT_FRACTION`` × L, stated
        in the path as assumed).
    push_height : float, optional
        The finger tips' height during the push (default: the wiggle's amplitude, else 0);
        at least the amplitude, below ``part_height``.
    approach_height : float, optional
        The height from which the tool comes down at the approach and the pre-grasp
        (default ``part_height + clearance``).
    transit_height : float, optional
        The height of every move between the push and the grasp (default
        ``part_height + 2 clearance``); at least ``part_height + clearance``. The tool
        turns only at this height.
    workspace : ((x0, x1), (y0, y1), (z0, z1)), optional
        A box every finger must stay in, at every waypoint and profile sample.
    tool_name : str
        Named in the path's header.
    samples : int
        Orientations of the uncertainty set sampled for the earliest contact.

    Returns
    -------
    RobotPath

    Raises
    ------
    InputError
        A height out of order, a segment that comes within the clearance of the part, or a
        finger outside the workspace (the message names the option to change).

    Examples
    --------
    >>> from pushplan.part import Part
    >>> from pushplan.planning import plan_push
    >>> from pushplan.tool import Tool
    >>> part = Part([(0, 0), (100, 0), (100, 80), (0, 80)], (39.6, 30.2))
    >>> plan = plan_push(part, Tool((-28.5, -2.5), (29.4, -2.5)), (200, 100, 0.2),
    ...                  (2, 2, 0.1), target=0.0)
    >>> path = robot_path(plan, part)
    >>> [w.name for w in path.waypoints][:6]
    ['transit-start', 'above-approach', 'approach', 'first-contact', 'end-of-push', 'retreat']
    >>> min(w.z for w in path.waypoints) >= 0.0
    True
    """
    opts = _path_options(part, wiggle, speed, clearance, part_height, push_height,
                         approach_height, transit_height)
    gap = opts.clearance
    distance = plan.push_distance
    if not math.isfinite(distance):
        raise InputError("plan.push_distance", distance, "a finite push distance")
    r = plan.finger_radius
    gamma = plan.gamma
    base = np.array([rotate(plan.finger_n, -gamma), rotate(plan.finger_m, -gamma)])
    outline = part.vertices
    src = part.source_index
    pc = part.corner(plan.corner_index, r)
    m_facet = (src[pc.index], src[pc.m_neighbour])
    n_facet = (src[pc.index], src[pc.n_neighbour])
    earliest, worlds = _earliest_contact(plan, outline, samples)
    final_outline = plan.final_pose.apply(outline)[None]
    # The approach and the retreat: `clearance` of travel, and further back along the push
    # until the fingers are `clearance` from the part in the plane as well.
    back = gap / 8
    s_approach = _clear_back(plan, earliest - gap, worlds, gap, back)
    s_retreat = _clear_back(plan, distance - gap, final_outline, gap, back)
    first = _first_contact(plan, outline, src)
    warnings = _push_warnings(plan, wiggle, opts, first, m_facet, n_facet)
    stops = [("approach", s_approach), ("first-contact", first.travel),
             ("end-of-push", distance), ("retreat", s_retreat)]
    # Times: at the push speed from the approach; the retreat follows the end.
    times = [(s - s_approach) / opts.speed for _, s in stops[:3]]
    times.append(times[2] + (distance - s_retreat) / opts.speed)
    wps = _push_waypoints(plan, base, stops, times, opts, wiggle)
    grasp, to_grasp = _grasp_waypoints(plan, part, final_outline, wps[-1].tool, base, opts,
                                       back)
    if grasp.friction_needed > plan.mu_contact + 1e-9:
        warnings.append(f"the grasp needs finger friction {grasp.friction_needed:.2f}, more "
                        f"than μ_c = {plan.mu_contact:g}")
    wps += to_grasp
    segments = check_segments(tuple(wps), r, worlds, final_outline, clearance=gap,
                              part_height=opts.part_height,
                              step=max(gap / 4, 1e-6 * opts.size))
    _raise_unclear(segments, gap)
    result = RobotPath(
        part_name=plan.part_name, corner_index=plan.corner_index, m_facet=m_facet,
        n_facet=n_facet, push_direction=plan.psi, gamma=gamma, finger_radius=r,
        speed=opts.speed, wiggle=wiggle, clearance=gap, earliest_contact=earliest,
        first_finger=first.finger, first_contact=first.point, first_edge=first.edge,
        start_pose=plan.pose, final_pose=plan.final_pose, waypoints=tuple(wps),
        profile=_wiggle_profile(wiggle, times[2], s_approach, opts.speed, opts.push_height),
        grasp=grasp, warnings=tuple(warnings), status=plan.status.value,
        plan_warnings=plan.warnings, tool_name=tool_name, part_height=opts.part_height,
        part_height_assumed=opts.part_height_assumed, push_height=opts.push_height,
        approach_height=opts.approach_height, transit_height=opts.transit_height,
        segments=segments, workspace=workspace)
    if workspace is not None:
        check_workspace(result, workspace)
    return result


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
    from ._version import __version__

    return {"pushplan_version": __version__, "part": path.part_name, "tool": path.tool_name,
            "status": path.status, "plan_warnings": list(path.plan_warnings)}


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

    from .output import write_atomic

    suffix = Path(file).suffix.lower()
    if suffix not in PATH_FORMATS:
        raise InputError(field, str(file), "a file name ending in .json or .csv")
    if suffix == ".json":
        text = json.dumps(path_to_json(path), indent=2, allow_nan=False) + "\n"
    else:
        text = path_to_csv(path)
    write_atomic(file, text, force=force, field=field)
