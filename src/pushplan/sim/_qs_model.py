"""The data of a batch of pushes for the quasi-static simulator (:mod:`pushplan.sim.quasistatic`).

Its numerical settings (:class:`SimSettings`), its array outcome (:class:`BatchOutcome`),
the static data of M pushes as arrays (the parts' contact outlines with their convex
vertices rounded, the support pressures, the fingers and the tool paths), and the rotation
of the frames.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._serialize import SCHEMA_VERSION, from_dict, to_dict
from ..errors import InputError
from ..geometry import FloatArray
from ..polygon import counter_clockwise, edges, signed_area
from .pressure import DEFAULT_COUNT, part_size, uniform_pressure
from .scene import PushScene

__all__ = ["SimSettings", "BatchOutcome", "STOP_REASONS"]

#: Why a push ended, in the order of the codes of :attr:`BatchOutcome.stopped`: the tool
#: travelled the whole push distance, the part had settled between both fingers or had
#: escaped them (both only with ``stop_early``), the simulator's step limit was reached, or
#: the push stalled at the shortest step (``SimSettings.max_stalled_steps``).
STOP_REASONS = ("distance", "settled", "escaped", "step_limit", "stalled")
#: Radius (× L) to which the simulator rounds the part's convex vertices.
VERTEX_ROUNDING = 2e-4
#: A step whose merit stays above this after Newton's method is repeated shorter (the
#: batch loop, :mod:`pushplan.sim._qs_batch`, and the compiled loop alike).
FAILED_MERIT = 1e-8


@dataclass(frozen=True)
class SimSettings:
    """Numerical settings of the quasi-static simulator (see ``docs/simulator.md``).

    Lengths are fractions of the part's size L (the largest CoM–vertex distance).

    Attributes
    ----------
    max_rotation_step : float
        The rotation per step (radians) the step size is steered to; a step that turns the
        part more than twice this is repeated with a shorter step.
    rate_change : float
        The largest relative change of the turning rate from one step to the next.
    second_order : bool
        Use the second-order backward differentiation formula (BDF2) for the part's
        velocity where the contact modes stay (else the implicit Euler step throughout).
    max_step, min_step : float
        Bounds of the tool travel per step, × L.
    approach_step : float
        Smallest step (× L) while no finger is in contact (stage 1).
    growth : float
        Largest growth of the step from one step to the next.
    wiggle_steps_per_cycle : int
        Steps per wiggle period at least.
    settle_tolerance : float
        The part has settled once its orientation stays within this (radians) of the final
        one for the rest of the push, and turns less than this per L of travel at the end.
    smoothing : float
        ε / h of the support's dissipation.
    newton_iterations, mode_iterations : int
        Per step: Newton iterations per mode set, and mode updates.
    pressure_count : int
        Points of the uniform pressure used when a scene gives none.
    max_steps : int
        Safety limit on the number of steps per push.
    max_stalled_steps : int
        A push that has taken this many steps in a row at the shortest length ``min_step``
        ends there as ``stalled`` (undecided: it has neither settled nor escaped). A normal
        push takes at most a few such steps in a row after a step that failed.
    compiled : bool
        Solve each step with the compiled kernel (:mod:`pushplan.sim._qs_kernel`, numba),
        else with the numpy step of :mod:`pushplan.sim._qs_step`, the reference. They agree
        to rounding; the kernel is faster, after a compilation on its first use (cached on
        disk for later processes). With it, a batch without a wiggled push runs in the
        compiled loop (:mod:`pushplan.sim._qs_loop`, each push from start to end), which
        takes the same steps as the batch's own loop.
    """

    max_rotation_step: float = math.radians(2.0)
    rate_change: float = 0.5
    second_order: bool = True
    max_step: float = 0.25
    min_step: float = 1e-5
    approach_step: float = 0.01
    growth: float = 1.5
    wiggle_steps_per_cycle: int = 12
    settle_tolerance: float = math.radians(0.05)
    smoothing: float = 1e-2
    newton_iterations: int = 8
    mode_iterations: int = 6
    pressure_count: int = DEFAULT_COUNT
    max_steps: int = 20000
    max_stalled_steps: int = 1000
    compiled: bool = True
    schema_version: int = SCHEMA_VERSION

    def __post_init__(self) -> None:
        for name in ("max_rotation_step", "rate_change", "max_step", "min_step", "approach_step",
                     "settle_tolerance", "smoothing"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InputError(f"settings.{name}", v, "a number > 0")
        for name in ("second_order", "compiled"):
            if not isinstance(getattr(self, name), bool):
                raise InputError(f"settings.{name}", getattr(self, name), "true or false")
        if not self.growth > 1:
            raise InputError("settings.growth", self.growth, "a growth factor > 1")
        for name in ("wiggle_steps_per_cycle", "newton_iterations", "mode_iterations",
                     "pressure_count", "max_steps", "max_stalled_steps"):
            v = getattr(self, name)
            if not (isinstance(v, int) and v >= 1):
                raise InputError(f"settings.{name}", v, "an integer >= 1")

    def to_dict(self) -> dict[str, Any]:
        return to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> SimSettings:
        return from_dict(cls, data)


@dataclass
class BatchOutcome:
    """Array results of :func:`simulate_batch` for M pushes (not stored; see PushOutcome).

    Attributes
    ----------
    final_pose : ndarray, shape (M, 3)
        Pose (x, y, θ) of the body frame B in the world at the end.
    final_com : ndarray, shape (M, 2)
        The CoM in the world at the end.
    success : ndarray of bool, shape (M,)
    settle_distance : ndarray, shape (M,)
        NaN where the part had not settled.
    steps : ndarray of int, shape (M,)
    travel, theta : list of ndarray
        Per push: tool travel and orientation at each sample (the start included).
    poses, modes : list of ndarray or None
        Per push, with ``record``: poses (n, 3) and contact-mode codes (n, 2).
    stopped : ndarray of int8, shape (M,)
        Why each push ended, a code into :data:`STOP_REASONS`: ``0`` the whole push
        distance, ``1`` settled and ``2`` escaped (only with ``stop_early``), ``3`` the step
        limit ``SimSettings.max_steps``, ``4`` stalled at the shortest step
        (``SimSettings.max_stalled_steps``).
    """

    final_pose: FloatArray
    final_com: FloatArray
    success: np.ndarray
    settle_distance: FloatArray
    steps: np.ndarray
    travel: list[FloatArray] = field(default_factory=list)
    theta: list[FloatArray] = field(default_factory=list)
    poses: list[FloatArray] | None = None
    modes: list[np.ndarray] | None = None
    stopped: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int8))


class _Batch:
    """The static data of M pushes as arrays."""

    def __init__(self, scenes: Sequence[PushScene], settings: SimSettings) -> None:
        m = len(scenes)
        corner = np.full(m, -1, dtype=int)
        # Parts and pressures shared by several scenes are prepared once.
        geo: dict[Any, int] = {}
        polys: list[FloatArray] = []
        inner: list[FloatArray] = []
        sizes: list[float] = []
        flips: list[bool] = []
        gi = np.empty(m, dtype=int)
        press: dict[int, int] = {}
        p_list: list[tuple[FloatArray, FloatArray]] = []
        pi = np.empty(m, dtype=int)
        keep = []
        for j, sc in enumerate(scenes):
            key = (sc.outline, sc.com)
            g = geo.get(key)
            if g is None:
                poly = np.asarray(sc.outline, dtype=float)
                flips.append(bool(signed_area(poly) < 0))
                poly = counter_clockwise(poly)
                size = part_size(poly, sc.com)
                # The contact geometry: the outline with its convex vertices rounded by a
                # radius ρ (the outline offset inwards by ρ, and a finger of radius r + ρ), so
                # that a contact at a vertex has a normal that turns smoothly; the facets
                # keep their place.
                inner.append(_offset_inwards(poly, VERTEX_ROUNDING * size))
                polys.append(poly)
                sizes.append(size)
                g = geo[key] = len(polys) - 1
            gi[j] = g
            ci = sc.corner_index
            if ci is not None:
                nv = len(polys[g])
                corner[j] = ((nv - 1 - ci) if flips[g] else ci) % nv
            pr = sc.pressure
            if pr is None:
                pr = uniform_pressure(polys[g], sc.com, count=settings.pressure_count)
                keep.append(pr)
            k = press.get(id(pr))
            if k is None:
                k = press[id(pr)] = len(p_list)
                p_list.append((np.asarray(pr.points, dtype=float),
                               np.asarray(pr.weights, dtype=float)))
                keep.append(pr)
            pi[j] = k
        self.m = m
        self.corner = corner
        self.nvert = np.array([len(polys[g]) for g in gi])
        self.com_b = np.array([sc.com for sc in scenes], dtype=float)
        self.size = np.asarray(sizes)[gi]
        ed = edges(inner)
        self.edges = type(ed)(*(arr[gi] for arr in ed))
        kmax = max(len(p[0]) for p in p_list)
        pr_u = np.zeros((len(p_list), kmax, 2))
        pw_u = np.zeros((len(p_list), kmax))
        for k, (pts, wts) in enumerate(p_list):
            pr_u[k, : len(pts)] = pts
            pw_u[k, : len(wts)] = wts
        self.pr = pr_u[pi] - self.com_b[:, None, :]
        self.pw = pw_u[pi]
        rho = VERTEX_ROUNDING * self.size
        # Every scene's scalars in one pass, in the order they are taken apart below.
        rows = np.array([(sc.mu_support, sc.mu_contact, sc.finger_radius, sc.speed,
                          sc.wiggle.amplitude if sc.wiggle else 0.0,
                          sc.wiggle.frequency if sc.wiggle else 0.0, sc.push_distance,
                          sc.tool_start.x, sc.tool_start.y, sc.tool_start.theta,
                          *sc.finger_n, *sc.finger_m) for sc in scenes],
                        dtype=float).reshape(m, 14)
        self.mu_s, self.mu_c, self.radius, self.speed, self.amp, self.freq, self.dist = (
            rows[:, i].copy() for i in range(7))
        self.radius_geom = self.radius + rho
        self.tool, self.fingers = rows[:, 7:10].copy(), rows[:, 10:14].reshape(m, 2, 2).copy()
        psi = self.tool[:, 2] + np.pi / 2
        self.u = np.stack([np.cos(psi), np.sin(psi)], axis=-1)
        # Second moment of the pressure about the CoM (body frame), for the load shift of
        # the wiggling fingers' vertical friction.
        s = np.einsum("mk,mki,mkj->mij", self.pw, self.pr, self.pr)
        s += 1e-12 * (self.size**2)[:, None, None] * np.eye(2)
        self.s_inv = np.linalg.inv(s)
        pose0 = np.array([[sc.part_pose.x, sc.part_pose.y, sc.part_pose.theta]
                          for sc in scenes], dtype=float)
        self.theta0 = pose0[:, 2]
        self.c0 = pose0[:, :2] + _rot(self.com_b, self.theta0)
        ok = (self.dist >= 0) & np.isfinite(self.dist) & (self.speed > 0) & \
            (self.mu_c >= 0) & (self.radius >= 0) & (self.mu_s > 0)
        if not ok.all():
            j = int(np.argmin(ok))  # the first bad scene
            sc = scenes[j]
            if not sc.push_distance >= 0 or not math.isfinite(sc.push_distance):
                raise InputError(f"scenes[{j}].push_distance", sc.push_distance,
                                 "a push distance >= 0")
            if sc.speed is None or not sc.speed > 0:
                raise InputError(f"scenes[{j}].speed", sc.speed, "a speed > 0")
            for name in ("mu_support", "mu_contact", "finger_radius"):
                if not getattr(sc, name) >= 0:
                    raise InputError(f"scenes[{j}].{name}", getattr(sc, name), "a value >= 0")
            if not sc.mu_support > 0:
                raise InputError(f"scenes[{j}].mu_support", sc.mu_support,
                                 "a support friction > 0 (quasi-static pushing needs it)")


def _offset_inwards(poly: FloatArray, rho: float) -> FloatArray:
    """The counter-clockwise polygon with every edge moved inwards by ``rho`` (mitred)."""
    e = np.roll(poly, -1, axis=0) - poly
    n = np.stack([e[:, 1], -e[:, 0]], axis=-1) / np.hypot(e[:, 0], e[:, 1])[:, None]
    n_prev = np.roll(n, 1, axis=0)
    return np.asarray(poly - rho * (n_prev + n) / (1.0 + np.sum(n_prev * n, axis=1))[:, None])


def _rot(p: FloatArray, th: FloatArray) -> FloatArray:
    c, s = np.cos(th)[..., None], np.sin(th)[..., None]
    x, y = p[..., 0:1], p[..., 1:2]
    return np.concatenate([c * x - s * y, s * x + c * y], axis=-1)


def _fingers_world(b: _Batch, idx: np.ndarray, travel: FloatArray) -> FloatArray:
    """Finger centres (m, 2, 2) in the world after the tool has travelled ``travel``."""
    th = b.tool[idx, 2]
    f = _rot(b.fingers[idx], th[:, None])
    return np.asarray(f + b.tool[idx, None, :2] + travel[:, None, None] * b.u[idx, None, :])
