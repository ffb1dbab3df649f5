"""The robot's path built: the push along its line from the approach to the retreat, the
grasp after it, every segment checked (:func:`robot_path`).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ..errors import InputError
from ..geometry import FloatArray, Pose, box_samples, rotate, unit
from ..tool import Wiggle
from .contact import sweep_contact
from .grasp import _grasp_pose, _open_fingers, choose_grasp
from .model import Grasp, RobotPath, Waypoint, _pt
from .options import PART_HEIGHT_FRACTION, _path_options, _PathOptions
from .safety import _clear_back, _raise_unclear, check_segments, check_workspace

if TYPE_CHECKING:  # pragma: no cover

    from ..part import Part
    from ..planning import PushPlan

#: Wiggle samples per period in the time profile, and at most this many samples in all.
_SAMPLES_PER_PERIOD = 16
_MAX_SAMPLES = 20000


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
    """The robot's path for ``plan`` of ``part`` (see :mod:`pushplan.path`).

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
    if not math.isfinite(plan.push_distance):
        raise InputError("plan.push_distance", plan.push_distance, "a finite push distance")
    push = _push_line(plan, part, opts, wiggle, samples)
    grasp, to_grasp = _grasp_waypoints(plan, part, push.final_outline, push.waypoints[-1].tool,
                                       push.base, opts, push.back)
    return _checked_path(plan, push, grasp, to_grasp, opts, wiggle, tool_name, workspace)


class _PushLine(NamedTuple):
    """The push along its line (:func:`_push_line`), in the world."""

    base: FloatArray  # the fingers N, M in the tool's frame at γ = 0, shape (2, 2)
    m_facet: tuple[int, int]
    n_facet: tuple[int, int]
    earliest: float  # the travel of the earliest contact over the uncertainty set
    worlds: FloatArray  # the uncertainty set's sampled outlines, shape (k, n, 2)
    final_outline: FloatArray  # the outline at the predicted final pose, shape (1, n, 2)
    back: float  # the step of the searches for a place clear of the part
    first: _FirstContact
    s_approach: float
    times: list[float]  # of the approach, the first contact, the end and the retreat
    waypoints: list[Waypoint]  # from the transit start to the retreat
    warnings: list[str]


def _push_line(plan: PushPlan, part: Part, opts: _PathOptions, wiggle: Wiggle | None,
               samples: int) -> _PushLine:
    """The push along its line: the pushed corner's facets, the earliest contact over the
    uncertainty set (``samples`` orientations), the approach and the retreat clear of the
    part, the first contact at the nominal pose, the waypoints from the transit height to
    the retreat with their times, and the push's warnings."""
    gap = opts.clearance
    distance = plan.push_distance
    gamma = plan.gamma
    base = np.array([rotate(plan.finger_n, -gamma), rotate(plan.finger_m, -gamma)])
    outline = part.vertices
    src = part.source_index
    pc = part.corner(plan.corner_index, plan.finger_radius)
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
    return _PushLine(base, m_facet, n_facet, earliest, worlds, final_outline, back, first,
                     s_approach, times, wps, warnings)


def _checked_path(plan: PushPlan, push: _PushLine, grasp: Grasp, to_grasp: list[Waypoint],
                  opts: _PathOptions, wiggle: Wiggle | None, tool_name: str,
                  workspace: tuple[tuple[float, float], tuple[float, float],
                                   tuple[float, float]] | None) -> RobotPath:
    """The path of the push and the grasp, every segment swept (InputError for one that
    comes within the clearance of the part) and the fingers checked against ``workspace``."""
    gap = opts.clearance
    r = plan.finger_radius
    warnings = list(push.warnings)
    if grasp.friction_needed > plan.mu_contact + 1e-9:
        warnings.append(f"the grasp needs finger friction {grasp.friction_needed:.2f}, more "
                        f"than μ_c = {plan.mu_contact:g}")
    wps = push.waypoints + to_grasp
    segments = check_segments(tuple(wps), r, push.worlds, push.final_outline, clearance=gap,
                              part_height=opts.part_height,
                              step=max(gap / 4, 1e-6 * opts.size))
    _raise_unclear(segments, gap)
    first = push.first
    result = RobotPath(
        part_name=plan.part_name, corner_index=plan.corner_index, m_facet=push.m_facet,
        n_facet=push.n_facet, push_direction=plan.psi, gamma=plan.gamma, finger_radius=r,
        speed=opts.speed, wiggle=wiggle, clearance=gap, earliest_contact=push.earliest,
        first_finger=first.finger, first_contact=first.point, first_edge=first.edge,
        start_pose=plan.pose, final_pose=plan.final_pose, waypoints=tuple(wps),
        profile=_wiggle_profile(wiggle, push.times[2], push.s_approach, opts.speed,
                                opts.push_height),
        grasp=grasp, warnings=tuple(warnings), status=plan.status,
        plan_warnings=plan.warnings, tool_name=tool_name, part_height=opts.part_height,
        part_height_assumed=opts.part_height_assumed, push_height=opts.push_height,
        approach_height=opts.approach_height, transit_height=opts.transit_height,
        segments=segments, workspace=workspace)
    if workspace is not None:
        check_workspace(result, workspace)
    return result
