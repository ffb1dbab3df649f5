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

The package holds one module per concept, all re-exported here:

- :mod:`.contact`: discs swept against a polygon (:class:`SweepHit`, :func:`sweep_contact`);
- :mod:`.model`: the path's data (:class:`Waypoint`, :class:`Grasp`, :class:`SegmentCheck`,
  :class:`RobotPath`, :data:`CONTACT_SEGMENTS`);
- :mod:`.options`: the options' defaults (:data:`PART_HEIGHT_FRACTION`,
  :data:`SPEED_FRACTION`) and their checks;
- :mod:`.safety`: the sweep of every segment (:func:`check_segments`) and the workspace
  (:func:`check_workspace`);
- :mod:`.grasp`: the grasp at the final pose (:func:`choose_grasp`);
- :mod:`.robot`: the path built (:func:`robot_path`);
- :mod:`.writers`: the files (:func:`path_header`, :func:`path_to_json`,
  :func:`path_to_csv`, :func:`write_path`, :func:`quaternion`).
"""

from __future__ import annotations

from .contact import SweepHit, sweep_contact
from .grasp import choose_grasp
from .model import CONTACT_SEGMENTS, Grasp, RobotPath, SegmentCheck, Waypoint
from .options import PART_HEIGHT_FRACTION, SPEED_FRACTION
from .robot import robot_path
from .safety import check_segments, check_workspace
from .writers import CSV_COLUMNS as CSV_COLUMNS  # the CSV file's columns, in order
from .writers import PATH_FORMATS, path_header, path_to_csv, path_to_json, quaternion, write_path

__all__ = ["SweepHit", "sweep_contact", "Waypoint", "Grasp", "RobotPath",
           "SegmentCheck", "robot_path", "check_segments", "check_workspace", "choose_grasp",
           "quaternion", "path_header", "path_to_json", "path_to_csv", "write_path",
           "PATH_FORMATS", "CONTACT_SEGMENTS", "PART_HEIGHT_FRACTION", "SPEED_FRACTION"]
