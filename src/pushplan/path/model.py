"""The robot path's data model: :class:`Waypoint`, :class:`Grasp`, :class:`SegmentCheck` and
:class:`RobotPath` (frozen, serialised with ``schema_version``), and the waypoint pairs that
touch the part on purpose (:data:`CONTACT_SEGMENTS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._serialize import SCHEMA_VERSION, to_dict
from ..geometry import Pose
from ..plan_result import PlanStatus
from ..tool import Wiggle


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
    status : PlanStatus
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
    status: PlanStatus = PlanStatus.OK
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

    def __post_init__(self) -> None:
        if type(self.status) is not PlanStatus:
            object.__setattr__(self, "status", PlanStatus(self.status))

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

