"""The engine-neutral description of one push and of its outcome.

Frames: the world frame W; the part's body frame B (the frame its outline is given in, for
instance a part file's own coordinates); the tool frame G (y_G the pushing direction, x_G to
the right, N the left finger, M the right finger). Poses map local coordinates to W.

Both engines — :mod:`pushplan.sim.quasistatic` (own) and :mod:`pushplan.sim.mujoco` — take a
:class:`PushScene` and return a :class:`PushOutcome`, so their predictions can be compared
one to one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._serialize import SCHEMA_VERSION, from_dict, to_dict
from ..errors import InputError
from ..geometry import FloatArray, Pose
from ..path.options import SPEED_FRACTION
from ..tool import Wiggle

__all__ = ["Wiggle", "SupportPressure", "PushScene", "PushOutcome", "default_speed"]


@dataclass(frozen=True)
class SupportPressure:
    """The support's pressure distribution as weighted points in the body frame B.

    Condition 4 of §II: the distribution is unknown, but all support forces point the same
    way; its centroid is the CoM (condition 3). ``weights`` sum to 1 and
    ``sum(weights * points) == com``.
    """

    points: tuple[tuple[float, float], ...]
    weights: tuple[float, ...]
    kind: str = "custom"

    def __post_init__(self) -> None:
        p = np.asarray(self.points, dtype=float)
        w = np.asarray(self.weights, dtype=float)
        if p.ndim != 2 or p.shape[1] != 2 or p.shape[0] < 1:
            raise InputError("pressure.points", self.points, "a list of (x, y) points")
        if w.shape != (p.shape[0],) or not np.all(np.isfinite(w)) or np.any(w < 0):
            raise InputError("pressure.weights", self.weights,
                             "one weight >= 0 per point")
        if not np.all(np.isfinite(p)):
            raise InputError("pressure.points", self.points, "finite coordinates")
        if not math.isclose(float(w.sum()), 1.0, rel_tol=1e-9):
            raise InputError("pressure.weights", float(w.sum()), "weights summing to 1")

    @property
    def centroid(self) -> FloatArray:
        """The centre of pressure, shape (2,)."""
        return np.asarray(np.asarray(self.weights) @ np.asarray(self.points))


def default_speed(outline: Any) -> float:
    """The tool speed of a scene that gives none: ``SPEED_FRACTION`` of the outline's
    largest extent L (the larger side of its bounding box) per second, in its unit."""
    p = np.asarray(outline, dtype=float)
    return SPEED_FRACTION * float(np.max(np.ptp(p, axis=0)))


@dataclass(frozen=True)
class PushScene:
    """One push, as every engine sees it.

    Attributes
    ----------
    outline : tuple of (x, y)
        The part's outline in its body frame B, counter-clockwise, length unit of the part.
    com : (x, y)
        The centre of mass in B.
    part_pose : Pose
        The initial pose of B in the world.
    finger_n, finger_m : (x, y)
        The fingers in the tool frame G (any tool rotation γ already applied).
    tool_start : Pose
        The initial pose of G in the world; the tool moves along its own y_G axis, i.e.
        along the world direction ``tool_start.theta + π/2`` (the push direction ψ).
    push_distance : float
        How far the tool travels.
    finger_radius : float
        Radius of the round fingers.
    mu_support, mu_contact : float
        Coulomb friction of the support (μ_s) and of the finger contacts (μ_c).
    pressure : SupportPressure or None
        The support pressure distribution; None for uniform over the outline.
    wiggle : Wiggle or None
        Vertical finger oscillation, or none.
    speed : float, optional
        Tool speed (length per second); quasi-static results do not depend on it but for
        the travel per wiggle period. Default (None) ``SPEED_FRACTION`` (0.1) of the
        outline's largest extent L per second, as :func:`pushplan.path.robot_path`; it is
        filled in at construction, so ``speed`` is always a number.
    mass : float
        The part's mass in kg, whatever the part's length unit (default 0.1 kg);
        quasi-static results do not depend on it.
    corner_index : int or None
        Index in ``outline`` of the pushed corner's vertex C, if known; a push then succeeds
        only with that corner between the fingers (otherwise any corner counts).
    """

    outline: tuple[tuple[float, float], ...]
    com: tuple[float, float]
    part_pose: Pose
    finger_n: tuple[float, float]
    finger_m: tuple[float, float]
    tool_start: Pose
    push_distance: float
    finger_radius: float = 0.0
    mu_support: float = 0.3
    mu_contact: float = 0.0
    pressure: SupportPressure | None = None
    wiggle: Wiggle | None = None
    speed: float | None = None  # None: filled in by __post_init__ (never None after it)
    mass: float = 0.1
    corner_index: int | None = None
    schema_version: int = SCHEMA_VERSION

    def __post_init__(self) -> None:
        if self.speed is None:
            object.__setattr__(self, "speed", default_speed(self.outline))

    def started(self, pressure: SupportPressure | None, part_pose: Pose) -> PushScene:
        """The scene with another support pressure and initial part pose: what
        ``dataclasses.replace`` gives for these two fields (neither enters
        ``__post_init__``), at a quarter of its cost, for the hundreds of pushes of one
        plan's check."""
        new = object.__new__(PushScene)
        new.__dict__.update(self.__dict__, pressure=pressure, part_pose=part_pose)
        return new

    @property
    def push_direction(self) -> float:
        """The world angle ψ of the pushing direction y_G."""
        return self.tool_start.theta + math.pi / 2

    def fingers_world(self, travelled: float = 0.0) -> FloatArray:
        """The fingers N, M in the world after the tool has travelled ``travelled``, (2, 2)."""
        g = self.tool_start
        pts = np.array([self.finger_n, self.finger_m], dtype=float)
        pts[:, 1] += travelled
        return g.apply(pts)

    def to_dict(self) -> dict[str, Any]:
        return to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PushScene:
        return from_dict(cls, data)


@dataclass(frozen=True)
class PushOutcome:
    """What one engine says one push did.

    Attributes
    ----------
    engine : str
        ``"quasistatic"`` or ``"mujoco"``.
    final_pose : Pose
        The pose of B in the world when the tool stops.
    success : bool
        At the end both fingers touch the corner's two facets (the corner between them).
    settle_distance : float
        Tool travel until the part stopped rotating relative to the tool (within
        ``settle_tolerance`` radians for the rest of the push); NaN if it never did.
    settle_tolerance : float
    travel : tuple of float
        Tool travel at each recorded sample.
    poses : tuple of (x, y, theta)
        Pose of B in the world at each sample.
    contact_modes : tuple of str
        Per sample, the contact state of N and M, e.g. ``"N:slide,M:none"``.
    """

    engine: str
    final_pose: Pose
    success: bool
    settle_distance: float
    settle_tolerance: float
    travel: tuple[float, ...] = field(default=())
    poses: tuple[tuple[float, float, float], ...] = field(default=())
    contact_modes: tuple[str, ...] = field(default=())
    schema_version: int = SCHEMA_VERSION

    def to_dict(self) -> dict[str, Any]:
        return to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PushOutcome:
        return from_dict(cls, data)
