"""The own quasi-static simulator of the whole push (stages 1–3 and the final translation).

The part lies on a support with Coulomb friction μ_s and a pressure distribution sampled as
weighted points (conditions 2–4 of Balorda & Bajd 1994, §II); two round fingers of radius r
with Coulomb friction μ_c move along a straight line, optionally wiggling vertically
(§II-C, Fig. 12). Inertia is neglected (condition 5): at every instant the support friction
balances the contact forces.

Method (derived in ``docs/simulator.md``). Each step advances the tool by h and finds the
part's displacement Δq = (Δc_x, Δc_y, Δθ) of its CoM and orientation from the incremental,
rate-independent form of quasi-static equilibrium,

    ∇D(Δq) + Σ_k (λ_k A_k − φ_k T_k) = 0,
    D(Δq) = Σ_i μ_s w_i sqrt(|Δp_i(Δq)|² + ε²),

with the support's dissipation D (its gradient is the support friction wrench; ε = 10⁻² h
smooths the kink at a pressure point that does not move), the contact wrenches A_k (normal)
and T_k (tangent), the normal forces λ_k and the tangential forces φ_k. Each contact is in
one mode: ``none`` (λ = φ = 0), ``slide`` (A_k·Δq = b_k, the finger closes the gap exactly;
φ_k = −μ_c λ_k sign(slip), or the smooth law −μ_c λ_k s/sqrt(s² + z²) of a wiggling
finger with vertical travel z over the step) or ``stick`` (A_k·Δq = b_k and no slip). The
smooth system is solved by Newton's method, the modes by an active-set iteration (a
complementarity problem with at most two contacts), for M pushes at once with numpy.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from .._serialize import SCHEMA_VERSION, from_dict, to_dict
from ..errors import InputError
from ..geometry import FloatArray, Pose
from ._polygon import ccw, edges, nearest_on_boundary, signed_area
from .pressure import DEFAULT_COUNT, part_size, uniform_pressure
from .scene import PushOutcome, PushScene

__all__ = [
    "SimSettings",
    "BatchOutcome",
    "simulate_push",
    "simulate_pushes",
    "simulate_batch",
    "CONTACT_MODES",
]

#: Contact modes in the order of their codes.
CONTACT_MODES = ("none", "slide", "stick")
#: Newton stops when the dimensionless squared residual falls below this.
MERIT_TOLERANCE = 1e-14
#: A step whose merit stays above this after Newton's method is repeated shorter.
FAILED_MERIT = 1e-8
#: Radius (× L) to which the simulator rounds the part's convex vertices.
VERTEX_ROUNDING = 2e-3
_OFF, _ON, _STICK = 0, 1, 2


@dataclass(frozen=True)
class SimSettings:
    """Numerical settings of the quasi-static simulator (see ``docs/simulator.md``).

    Lengths are fractions of the part's size L (the largest CoM–vertex distance).

    Attributes
    ----------
    max_rotation_step : float
        The rotation per step (radians) the step size is steered to; a step that turns the
        part more than twice this is repeated with a shorter step.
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
    """

    max_rotation_step: float = math.radians(1.0)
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
    schema_version: int = SCHEMA_VERSION

    def __post_init__(self) -> None:
        for name in ("max_rotation_step", "max_step", "min_step", "approach_step",
                     "settle_tolerance", "smoothing"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InputError(f"settings.{name}", v, "a number > 0")
        if not self.growth > 1:
            raise InputError("settings.growth", self.growth, "a growth factor > 1")
        for name in ("wiggle_steps_per_cycle", "newton_iterations", "mode_iterations",
                     "pressure_count", "max_steps"):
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


class _Batch:
    """The static data of M pushes as arrays."""

    def __init__(self, scenes: Sequence[PushScene], settings: SimSettings) -> None:
        m = len(scenes)
        polys: list[FloatArray] = []
        corner = np.full(m, -1, dtype=int)
        pts: list[FloatArray] = []
        wts: list[FloatArray] = []
        for j, sc in enumerate(scenes):
            poly = np.asarray(sc.outline, dtype=float)
            flipped = signed_area(poly) < 0
            poly = ccw(poly)
            polys.append(poly)
            ci = getattr(sc, "corner_index", None)
            if ci is not None:
                corner[j] = ((len(poly) - 1 - ci) if flipped else ci) % len(poly)
            pr = sc.pressure
            if pr is None:
                pr = uniform_pressure(poly, sc.com, count=settings.pressure_count)
            pts.append(np.asarray(pr.points, dtype=float))
            wts.append(np.asarray(pr.weights, dtype=float))
        self.m = m
        self.corner = corner
        self.nvert = np.array([len(p) for p in polys])
        self.com_b = np.array([sc.com for sc in scenes], dtype=float)
        self.size = np.array([part_size(p, c) for p, c in zip(polys, self.com_b, strict=True)])
        # The contact geometry: the outline with its convex vertices rounded by a radius ρ
        # (the outline offset inwards by ρ, and a finger of radius r + ρ), so that a contact
        # at a vertex has a normal that turns smoothly; the facets keep their place.
        rho = VERTEX_ROUNDING * self.size
        self.edges = edges([_offset_inwards(p, r) for p, r in zip(polys, rho, strict=True)])
        k = max(len(p) for p in pts)
        self.pr = np.zeros((m, k, 2))
        self.pw = np.zeros((m, k))
        for j in range(m):
            self.pr[j, : len(pts[j])] = pts[j] - self.com_b[j]
            self.pw[j, : len(wts[j])] = wts[j]
        self.mu_s = np.array([sc.mu_support for sc in scenes], dtype=float)
        self.mu_c = np.array([sc.mu_contact for sc in scenes], dtype=float)
        self.radius = np.array([sc.finger_radius for sc in scenes], dtype=float)
        self.radius_geom = self.radius + rho
        self.speed = np.array([sc.speed for sc in scenes], dtype=float)
        self.amp = np.array([sc.wiggle.amplitude if sc.wiggle else 0.0 for sc in scenes])
        self.freq = np.array([sc.wiggle.frequency if sc.wiggle else 0.0 for sc in scenes])
        self.dist = np.array([sc.push_distance for sc in scenes], dtype=float)
        self.tool = np.array([[sc.tool_start.x, sc.tool_start.y, sc.tool_start.theta]
                              for sc in scenes], dtype=float)
        self.fingers = np.array([[sc.finger_n, sc.finger_m] for sc in scenes], dtype=float)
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
        for j, sc in enumerate(scenes):
            if not sc.push_distance >= 0 or not math.isfinite(sc.push_distance):
                raise InputError(f"scenes[{j}].push_distance", sc.push_distance,
                                 "a push distance >= 0")
            if not sc.speed > 0:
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


class _Contacts(NamedTuple):
    """Contact data of fingers N and M (axis 1) for m pushes, in the world frame."""

    gap: FloatArray  #: (m, 2) distance between finger and part, minus the radius
    r: FloatArray  #: (m, 2, 2) contact point on the part, from the CoM
    n: FloatArray  #: (m, 2, 2) outward normal of the part at the contact
    edge: np.ndarray  #: (m, 2) the edge touched
    fc: FloatArray  #: (m, 2, 2) finger centre, from the CoM
    vertex: np.ndarray  #: (m, 2) the nearest point is a vertex
    rho: FloatArray  #: (m, 2) signed distance of the finger centre from the part


def _contacts(b: _Batch, idx: np.ndarray, c: FloatArray, th: FloatArray, travel: FloatArray,
              ) -> _Contacts:
    """The contact data of fingers N and M for the part at (c, θ) and the given travel."""
    fw = _fingers_world(b, idx, travel)
    d = fw - c[:, None, :]
    db = _rot(d, -th[:, None]) + b.com_b[idx, None, :]
    ed = b.edges
    sub = type(ed)(*(arr[idx] for arr in ed))
    sd, near, nrm, edge, vert = nearest_on_boundary(db, sub)
    radius = b.radius_geom[idx, None]
    r_w = _rot(near - b.com_b[idx, None, :], th[:, None])
    n_w = _rot(nrm, th[:, None])
    return _Contacts(sd - radius, r_w, n_w, edge, d, vert, sd)


def _solve3(a: FloatArray, r: FloatArray) -> FloatArray:
    """Solve the batched linear systems a x = r, a (m, n, n), r (m, n)."""
    try:
        return np.asarray(np.linalg.solve(a, r[..., None])[..., 0])
    except np.linalg.LinAlgError:
        out = np.zeros_like(r)
        for j in range(a.shape[0]):
            out[j] = np.linalg.lstsq(a[j], r[j], rcond=None)[0]
        return out


class _Step:
    """One step for a subset of pushes: the data, the contact geometry at the end of the
    step, the residual of the equilibrium and its Newton solve."""

    def __init__(self, b: _Batch, idx: np.ndarray, c: FloatArray, th: FloatArray,
                 travel: FloatArray, h: FloatArray, z: FloatArray,
                 settings: SimSettings) -> None:
        self.batch = b
        self.idx = idx
        size = b.size[idx]
        self.size = size
        self.c = c
        self.th = th
        self.travel_end = travel + h
        self.h = h
        self.mu_s = b.mu_s[idx]
        self.mu_c = b.mu_c[idx]
        self.wiggle = b.amp[idx] > 0
        self.z = z
        self.eps = settings.smoothing * h
        pr = _rot(b.pr[idx], th[:, None])  # pressure points about the CoM, world
        self.pr = pr
        self.pw = b.pw[idx]
        self.jx = -pr[..., 1] / size[:, None]
        self.jy = pr[..., 0] / size[:, None]
        self.s_inv = b.s_inv[idx]
        self.u = b.u[idx]
        self.geometry(np.zeros((idx.size, 3)))

    def geometry(self, q: FloatArray) -> None:
        """Contact data at the end of the step for the displacement ``q``.

        The gap, normal and contact point are taken where the part would be after the step
        (an implicit step: the restoring moment of stage 3 comes from this geometry, and an
        explicit one would make large steps oscillate). The gap is linearised about ``q``:
        ``A·q' − b`` is minus the gap at ``q' = q``.
        """
        th_end = self.th + q[:, 2] / self.size
        k = _contacts(self.batch, self.idx, self.c + q[:, :2], th_end, self.travel_end)
        n_w, fc = k.n, k.fc
        t_w = np.stack([-n_w[..., 1], n_w[..., 0]], axis=-1)
        size = self.size[:, None]
        fxn = fc[..., 0] * n_w[..., 1] - fc[..., 1] * n_w[..., 0]
        fxt = fc[..., 0] * t_w[..., 1] - fc[..., 1] * t_w[..., 0]
        # r × n = (f − c) × n, and r × t = (f − c) × t − ρ, for the contact point r.
        self.A = np.concatenate([n_w, (fxn / size)[..., None]], axis=-1)  # (m, 2, 3)
        self.T = np.concatenate([t_w, ((fxt - k.rho) / size)[..., None]], axis=-1)
        self.gap_end = k.gap
        self.edge = k.edge
        self.b = k.gap + np.einsum("mkj,mj->mk", self.A, q)
        self.e = self.h[:, None] * np.einsum("mi,mki->mk", self.u, t_w)
        self.r_b = _rot(k.r, -th_end[:, None])  # contact points about the CoM, body frame
        # Derivatives ∂A_i/∂q_j, ∂T_i/∂q_j and ∂e/∂q_j (the geometric stiffness). The
        # normal turns as ∂n/∂q_j = t g_j: with the part (g = (0, 0, 1/L)) on a flat facet,
        # or towards the finger at a vertex (g = −(t, t·(k × r))/ρ, with ω̃ = L θ).
        m = q.shape[0]
        rv = k.r
        kxr_t = (-rv[..., 1] * t_w[..., 0] + rv[..., 0] * t_w[..., 1]) / size
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_rho = np.where(k.vertex, 1.0 / np.maximum(k.rho, 1e-12 * size), 0.0)
        g = np.stack([-t_w[..., 0] * inv_rho, -t_w[..., 1] * inv_rho,
                      np.where(k.vertex, -kxr_t * inv_rho, 1.0 / size)], axis=-1)
        da = np.zeros((m, 2, 3, 3))
        dt = np.zeros((m, 2, 3, 3))
        da[..., 0, :] = t_w[..., 0, None] * g
        da[..., 1, :] = t_w[..., 1, None] * g
        da[..., 2, :] = (fxt / size)[..., None] * g
        da[..., 2, 0] -= n_w[..., 1] / size
        da[..., 2, 1] += n_w[..., 0] / size
        dt[..., 0, :] = -n_w[..., 0, None] * g
        dt[..., 1, :] = -n_w[..., 1, None] * g
        dt[..., 2, :] = -(fxn / size)[..., None] * g
        dt[..., 2, 0] -= t_w[..., 1] / size
        dt[..., 2, 1] += t_w[..., 0] / size
        self.dA = da
        self.dT = dt
        de = -(self.h[:, None] * np.einsum("mi,mki->mk", self.u, n_w))[..., None] * g
        # ∂(T·q − e)/∂q: the slip's gradient.
        self.ds = self.T + np.einsum("mkij,mi->mkj", dt, q) - de

    def weights(self, lam: FloatArray, chi_z: FloatArray) -> FloatArray:
        """Pressure weights with the load shift of the fingers' vertical friction."""
        w: FloatArray = self.pw
        if not self.wiggle.any():
            return w
        fz = self.mu_c[:, None] * lam * chi_z  # upward force on the part (units of m g)
        a = -fz.sum(axis=1)
        mom = -np.einsum("mk,mki->mi", fz, self.r_b)
        beta = np.einsum("mij,mj->mi", self.s_inv, mom)
        prb = _rot(self.pr, -self.th[:, None])
        shift = 1.0 + a[:, None] + np.einsum("mi,mki->mk", beta, prb)
        return np.asarray(np.where(self.wiggle[:, None], w * np.maximum(shift, 0.0), w))

    def friction_law(self, q: FloatArray, sel: np.ndarray | None = None,
                     ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Slip s (m, 2), and for wiggling fingers χ = s/ρ, dχ/ds and the vertical part z/ρ."""
        s = np.einsum("mkj,mj->mk", self.T, q) - self.e
        z = self.z[:, None]
        zf = np.where(self.wiggle[:, None], z, 1.0)
        rho = np.sqrt(s * s + zf * zf)
        chi = s / rho
        dchi = zf * zf / rho**3
        chi_z = np.where(self.wiggle[:, None], zf / rho, 0.0)
        return s, chi, dchi, chi_z

    def residual(self, x: FloatArray, mode: np.ndarray, sigma: FloatArray,
                 jac: bool) -> tuple[FloatArray, FloatArray | None]:
        m = x.shape[0]
        q = x[:, :3]
        lam = x[:, [3, 5]]
        phi = x[:, [4, 6]]
        s, chi, dchi, chi_z = self.friction_law(q)
        w = self.weights(np.maximum(lam, 0.0), chi_z) * self.mu_s[:, None]
        vx = q[:, 0:1] + q[:, 2:3] * self.jx
        vy = q[:, 1:2] + q[:, 2:3] * self.jy
        rho = np.sqrt(vx * vx + vy * vy + (self.eps * self.eps)[:, None])
        ux, uy = vx / rho, vy / rho
        wr = w / rho
        res = np.empty((m, 7))
        res[:, 0] = np.sum(w * ux, axis=1)
        res[:, 1] = np.sum(w * uy, axis=1)
        res[:, 2] = np.sum(w * (ux * self.jx + uy * self.jy), axis=1)
        res[:, :3] += np.einsum("mk,mkj->mj", lam, self.A) - np.einsum("mk,mkj->mj", phi,
                                                                        self.T)
        aq = np.einsum("mkj,mj->mk", self.A, q) - self.b
        tq = s
        wig = self.wiggle[:, None]
        fric = np.where(wig, chi, sigma)
        mu = self.mu_c[:, None]
        on = mode == _ON
        st = mode == _STICK
        off = mode == _OFF
        r1 = np.where(off, lam, aq)
        r2 = np.where(off, phi, np.where(st, tq, phi + mu * lam * fric))
        res[:, 3] = r1[:, 0]
        res[:, 4] = r2[:, 0]
        res[:, 5] = r1[:, 1]
        res[:, 6] = r2[:, 1]
        if not jac:
            return res, None
        p11 = wr * (1.0 - ux * ux)
        p12 = -wr * ux * uy
        p22 = wr * (1.0 - uy * uy)
        jac_m = np.zeros((m, 7, 7))
        h02 = p11 * self.jx + p12 * self.jy
        h12 = p12 * self.jx + p22 * self.jy
        jac_m[:, 0, 0] = p11.sum(axis=1)
        jac_m[:, 0, 1] = jac_m[:, 1, 0] = p12.sum(axis=1)
        jac_m[:, 1, 1] = p22.sum(axis=1)
        jac_m[:, 0, 2] = jac_m[:, 2, 0] = h02.sum(axis=1)
        jac_m[:, 1, 2] = jac_m[:, 2, 1] = h12.sum(axis=1)
        jac_m[:, 2, 2] = np.sum(h02 * self.jx + h12 * self.jy, axis=1)
        jac_m[:, :3, :3] += np.einsum("mk,mkij->mij", lam, self.dA) - \
            np.einsum("mk,mkij->mij", phi, self.dT)
        for k in range(2):
            cl, cp = 3 + 2 * k, 4 + 2 * k
            jac_m[:, :3, cl] = self.A[:, k]
            jac_m[:, :3, cp] = -self.T[:, k]
            o, n, t = off[:, k], on[:, k], st[:, k]
            # Row of the normal condition.
            jac_m[:, cl, :3] = np.where(o[:, None], 0.0, self.A[:, k])
            jac_m[:, cl, cl] = np.where(o, 1.0, 0.0)
            # Row of the tangential condition.
            dq = np.where(t[:, None], self.ds[:, k],
                          np.where((n & self.wiggle)[:, None],
                                   (self.mu_c * lam[:, k] * dchi[:, k])[:, None]
                                   * self.ds[:, k], 0.0))
            jac_m[:, cp, :3] = np.where(o[:, None], 0.0, dq)
            jac_m[:, cp, cl] = np.where(n, self.mu_c * fric[:, k], 0.0)
            jac_m[:, cp, cp] = np.where(t, 0.0, 1.0)
        return res, jac_m

    def merit(self, res: FloatArray, mode: np.ndarray) -> FloatArray:
        """Squared norm of the residual with each row made dimensionless (forces by μ_s,
        lengths by h), shape (m,)."""
        fs = self.mu_s[:, None]
        hs = self.h[:, None]
        normal = np.where(mode == _OFF, fs, hs)
        tangent = np.where(mode == _STICK, hs, fs)
        scaled = np.concatenate([res[:, :3] / fs, (res[:, [3, 5]] / normal),
                                 (res[:, [4, 6]] / tangent)], axis=1)
        return np.asarray(np.sum(scaled * scaled, axis=1))

    def evaluate(self, x: FloatArray, mode: np.ndarray, sigma: FloatArray,
                 ) -> tuple[FloatArray, ...]:
        """Geometry at ``x``, then the residual, its Jacobian, the merit, and the gaps,
        slips and contact normals at the end of the step."""
        self.geometry(x[:, :3])
        res, jac = self.residual(x, mode, sigma, True)
        assert jac is not None
        slip = np.einsum("mkj,mj->mk", self.T, x[:, :3]) - self.e
        return res, jac, self.merit(res, mode), self.gap_end, slip, self.A[..., :2]

    def newton(self, x: FloatArray, mode: np.ndarray, sigma: FloatArray,
               iterations: int) -> tuple[FloatArray, ...]:
        """Newton's method with a backtracking line search on :meth:`merit`.

        The evaluation at a trial point also gives the next Newton step, so a full step
        costs one evaluation. Returns the solution, the gaps, slips and normals there, and
        the merit.
        """
        x = x.copy()
        m = x.shape[0]
        res, jac, f, gap, slip, nrm = self.evaluate(x, mode, sigma)
        todo = np.flatnonzero(f > MERIT_TOLERANCE)
        for _ in range(iterations):
            if todo.size == 0:
                break
            dx = _solve3(jac[todo], -res[todo])
            # Keep a Newton step within a few step lengths.
            big = np.max(np.abs(dx[:, :3]), axis=1) / (4.0 * self.h[todo])
            dx *= (1.0 / np.maximum(big, 1.0))[:, None]
            t = np.ones(todo.size)
            pend = np.arange(todo.size)
            for _ls in range(10):
                rows = todo[pend]
                xt = x[rows] + t[pend, None] * dx[pend]
                sub = self._subset(rows) if rows.size < m else self
                rt, jt, ft, gt, st, nt = sub.evaluate(xt, mode[rows], sigma[rows])
                ok = ft <= (1.0 - 1e-4 * t[pend]) * f[rows]
                acc = rows[ok]
                x[acc], res[acc], jac[acc], f[acc] = xt[ok], rt[ok], jt[ok], ft[ok]
                gap[acc], slip[acc], nrm[acc] = gt[ok], st[ok], nt[ok]
                pend = pend[~ok]
                if pend.size == 0:
                    break
                t[pend] *= 0.5
            small = np.max(np.abs(t[:, None] * dx[:, :3]), axis=1) < 1e-12 * self.h[todo]
            todo = todo[(f[todo] > MERIT_TOLERANCE) & ~small]
        return x, gap, slip, nrm, f

    def _subset(self, rows: np.ndarray) -> _Step:
        sub = object.__new__(_Step)
        for key, val in self.__dict__.items():
            setattr(sub, key, val[rows] if isinstance(val, np.ndarray) else val)
        return sub


def _start_guess(st: _Step, x: FloatArray, mode: np.ndarray) -> None:
    """Where the warm start has no motion but a contact is active, start from the smallest
    displacement that closes the active contacts' gaps (in place).

    The support's dissipation has its kink at zero motion, where Newton's model of it is
    useless; any motion that meets the contacts is a much better start.
    """
    on = mode != _OFF
    still = np.max(np.abs(x[:, :3]), axis=1) < 1e-3 * st.h
    rows = np.flatnonzero(still & on.any(axis=1))
    if rows.size == 0:
        return
    a = st.A[rows] * on[rows, :, None]  # (r, 2, 3); inactive rows zero
    b = st.b[rows] * on[rows]
    aat = np.einsum("rki,rli->rkl", a, a) + np.where(on[rows], 0.0, 1.0)[:, :, None] * \
        np.eye(2)[None]
    y = np.linalg.solve(aat, b[..., None])[..., 0]
    x[rows, :3] = np.einsum("rki,rk->ri", a, y)


def _wiggle_z(b: _Batch, idx: np.ndarray, t0: FloatArray, h: FloatArray, n: int,
              ) -> FloatArray:
    """Vertical finger travel over the step, from the mid-step vertical speed.

    The speed is floored at sin(π/n) of its amplitude (the smallest value at the mid-step
    phases of n steps per period), so that the friction law stays smooth.
    """
    f = b.freq[idx]
    a = b.amp[idx]
    dt = h / b.speed[idx]
    w = 2 * np.pi * f
    vz = a * w * np.cos(w * (t0 + dt / 2))
    floor = a * w * math.sin(math.pi / n)
    vz = np.where(np.abs(vz) < floor, np.where(vz < 0, -floor, floor), vz)
    return np.asarray(np.where(a > 0, vz * dt, 0.0))


def simulate_batch(scenes: Sequence[PushScene], settings: SimSettings | None = None, *,
                   record: bool = True) -> BatchOutcome:
    """Simulate M pushes at once; the array form of :func:`simulate_pushes`.

    Every step of the loop advances all unfinished pushes with numpy operations over the
    pushes (no Python loop per push inside a step). Each push keeps its own step size.

    Parameters
    ----------
    scenes : sequence of PushScene
    settings : SimSettings, optional
    record : bool
        Keep each push's poses and contact modes at every step.

    Returns
    -------
    BatchOutcome
    """
    cfg = settings or SimSettings()
    if len(scenes) == 0:
        e = np.zeros((0,))
        return BatchOutcome(np.zeros((0, 3)), np.zeros((0, 2)), np.zeros(0, bool), e,
                            np.zeros(0, int), [], [], [] if record else None,
                            [] if record else None)
    b = _Batch(scenes, cfg)
    m = b.m
    c = b.c0.copy()
    th = b.theta0.copy()
    travel = np.zeros(m)
    h = cfg.approach_step * b.size
    mode = np.zeros((m, 2), dtype=np.int8)
    sigma = np.ones((m, 2))
    x = np.zeros((m, 7))
    steps = np.zeros(m, dtype=int)
    cap = 64
    rec_s = np.full((m, cap), np.nan)
    rec_th = np.full((m, cap), np.nan)
    rec_s[:, 0] = 0.0
    rec_th[:, 0] = th
    rec_c = np.full((m, cap, 2), np.nan) if record else None
    rec_mode = np.zeros((m, cap, 2), dtype=np.int8) if record else None
    count = np.ones(m, dtype=int)
    if record:
        assert rec_c is not None
        rec_c[:, 0] = c
    tiny = 1e-9 * b.size
    h_max = cfg.max_step * b.size
    h_min = cfg.min_step * b.size
    wig_h = np.where(b.amp > 0, b.speed / (cfg.wiggle_steps_per_cycle *
                                           np.maximum(b.freq, 1e-300)), np.inf)
    retry = np.zeros(m, dtype=bool)
    active = np.flatnonzero(travel < b.dist - tiny)
    guard = 0
    while active.size:
        guard += 1
        if guard > cfg.max_steps:
            break
        idx = active
        gap = _contacts(b, idx, c[idx], th[idx], travel[idx]).gap
        free = np.all(mode[idx] == _OFF, axis=1)
        reach = np.maximum(np.min(gap, axis=1), 0.0)
        hh = np.where(free & ~retry[idx],
                      np.clip(reach, cfg.approach_step * b.size[idx], h_max[idx]), h[idx])
        hh = np.minimum(np.minimum(hh, wig_h[idx]), b.dist[idx] - travel[idx])
        hh = np.maximum(hh, np.minimum(h_min[idx], b.dist[idx] - travel[idx]))
        t0 = travel[idx] / b.speed[idx]
        z = _wiggle_z(b, idx, t0, hh, cfg.wiggle_steps_per_cycle)
        st = _Step(b, idx, c[idx], th[idx], travel[idx], hh, z, cfg)
        md = mode[idx].copy()
        sg = sigma[idx].copy()
        # Contacts that the step would close join in; the warm start is the last step's
        # solution scaled to this step.
        close = (md == _OFF) & (st.b < tiny[idx, None])
        new_mode = np.where(b.mu_c[idx, None] > 0, np.where(b.amp[idx, None] > 0, _ON,
                                                             _STICK), _ON)
        md = np.where(close, new_mode, md).astype(np.int8)
        xx = x[idx].copy()
        xx[:, :3] *= hh[:, None]
        _start_guess(st, xx, md)
        merit = np.zeros(idx.size)
        n_start = st.A[..., :2].copy()
        n_end = n_start.copy()
        todo = np.arange(idx.size)
        for _ in range(cfg.mode_iterations):
            if todo.size == 0:
                break
            sub = st._subset(todo)
            xs, after, slip, nrm, fm = sub.newton(xx[todo], md[todo], sg[todo],
                                                  cfg.newton_iterations)
            xx[todo] = xs
            merit[todo] = fm
            n_end[todo] = nrm
            lam = xs[:, [3, 5]]
            phi = xs[:, [4, 6]]
            mt = md[todo]
            mu = sub.mu_c[:, None]
            stuck_wig = sub.wiggle[:, None]
            join = (mt == _OFF) & (after < -tiny[idx[todo], None])
            leave = (mt != _OFF) & (lam < -1e-12)
            slips = (mt == _STICK) & (np.abs(phi) > mu * np.maximum(lam, 0) * (1 + 1e-9)
                                      + 1e-14)
            sticks = ((mt == _ON) & (mu > 0) & ~stuck_wig & (sg[todo] * slip < -1e-12 *
                                                             sub.h[:, None]))
            new = mt.copy()
            new[join] = np.broadcast_to(np.where(mu > 0, np.where(stuck_wig, _ON, _STICK), _ON),
                                        mt.shape)[join]
            new[leave] = _OFF
            new[slips] = _ON
            new[sticks] = _STICK
            sgt = sg[todo]
            sgt[slips] = -np.sign(phi[slips])
            sg[todo] = sgt
            changed = np.any(new != mt, axis=1)
            md[todo] = new
            todo = todo[changed]
        q = xx[:, :3]
        dth = q[:, 2] / b.size[idx]
        # The turn of a contact normal (large only at a rounded vertex) counts like a turn of
        # the part.
        cross = n_start[..., 0] * n_end[..., 1] - n_start[..., 1] * n_end[..., 0]
        dot = np.sum(n_start * n_end, axis=-1)
        swing = np.where(md != _OFF, np.abs(np.arctan2(cross, dot)), 0.0).max(axis=1)
        turn = np.maximum(np.abs(dth), swing)
        lim = cfg.max_rotation_step
        # Steps that turn too far, or whose equilibrium was not found, are repeated shorter.
        failed = merit > FAILED_MERIT
        reject = ((turn > 2 * lim) | failed) & (hh > h_min[idx] * 1.0001)
        ok = ~reject
        acc = idx[ok]
        c[acc] += q[ok, :2]
        th[acc] += dth[ok]
        travel[acc] += hh[ok]
        mode[acc] = md[ok]
        sigma[acc] = sg[ok]
        xs = xx[ok].copy()
        xs[:, :3] /= hh[ok, None]
        x[acc] = xs
        ratio = turn / lim
        with np.errstate(divide="ignore"):
            factor = np.where(ratio > 0, 0.8 / ratio, cfg.growth)
        factor = np.where(failed, 0.25, np.clip(factor, 0.1, cfg.growth))
        h[idx] = np.clip(hh * factor, h_min[idx], h_max[idx])
        retry[idx] = reject
        # Record the accepted steps.
        if acc.size:
            steps[acc] += 1
            if np.max(count[acc]) >= cap:
                grow = cap
                rec_s = np.concatenate([rec_s, np.full((m, grow), np.nan)], axis=1)
                rec_th = np.concatenate([rec_th, np.full((m, grow), np.nan)], axis=1)
                if record:
                    assert rec_c is not None and rec_mode is not None
                    rec_c = np.concatenate([rec_c, np.full((m, grow, 2), np.nan)], axis=1)
                    rec_mode = np.concatenate([rec_mode, np.zeros((m, grow, 2), np.int8)],
                                              axis=1)
                cap += grow
            k = count[acc]
            rec_s[acc, k] = travel[acc]
            rec_th[acc, k] = th[acc]
            if record:
                assert rec_c is not None and rec_mode is not None
                rec_c[acc, k] = c[acc]
                rec_mode[acc, k] = mode[acc]
            count[acc] += 1
        active = np.flatnonzero(travel < b.dist - tiny)
    return _finish(b, cfg, c, th, travel, count, rec_s, rec_th, rec_c, rec_mode, steps)


def _finish(b: _Batch, cfg: SimSettings, c: FloatArray, th: FloatArray, travel: FloatArray,
            count: np.ndarray, rec_s: FloatArray, rec_th: FloatArray,
            rec_c: FloatArray | None, rec_mode: np.ndarray | None,
            steps: np.ndarray) -> BatchOutcome:
    m = b.m
    idx = np.arange(m)
    kk = _contacts(b, idx, c, th, travel)
    gap, edge = kk.gap, kk.edge
    touch = gap <= 1e-6 * b.size[:, None] + 1e-9
    # N's edge ends at the vertex where M's edge starts (counter-clockwise), the pushed
    # corner if it is known.
    same = edge[:, 1] == (edge[:, 0] + 1) % b.nvert
    at_corner = (b.corner < 0) | (edge[:, 1] == b.corner)
    success = touch[:, 0] & touch[:, 1] & same & at_corner
    # Settle: the travel after which |θ − θ_end| stays within the tolerance, where the
    # part also turns less than the tolerance per L of travel at the end.
    tol = cfg.settle_tolerance
    n = rec_s.shape[1]
    valid = np.arange(n)[None, :] < count[:, None]
    dev = np.where(valid, np.abs(rec_th - th[:, None]), 0.0)
    out = dev > tol
    last = np.where(out.any(axis=1), n - 1 - np.argmax(out[:, ::-1], axis=1), -1)
    settle = np.zeros(m)
    has = last >= 0
    j = np.clip(last, 0, n - 2)
    s0 = rec_s[idx, j]
    s1 = rec_s[idx, np.minimum(j + 1, n - 1)]
    d0 = dev[idx, j]
    d1 = dev[idx, np.minimum(j + 1, n - 1)]
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.clip((d0 - tol) / (d0 - d1), 0.0, 1.0)
    settle = np.where(has, s0 + frac * (s1 - s0), 0.0)
    k1 = np.maximum(count - 2, 0)
    ds = rec_s[idx, count - 1] - rec_s[idx, k1]
    dt_end = np.abs(rec_th[idx, count - 1] - rec_th[idx, k1])
    with np.errstate(divide="ignore", invalid="ignore"):
        rate = np.where(ds > 0, dt_end / ds, 0.0)
    rotating = rate * b.size > tol
    settle = np.where(rotating | ~np.isfinite(settle), np.nan, settle)
    pose = np.concatenate([c - _rot(b.com_b, th), th[:, None]], axis=1)
    trav = [rec_s[i, : count[i]].copy() for i in range(m)]
    thl = [rec_th[i, : count[i]].copy() for i in range(m)]
    poses = modes = None
    if rec_c is not None and rec_mode is not None:
        poses = []
        for i in range(m):
            ci = rec_c[i, : count[i]]
            ti = rec_th[i, : count[i]]
            poses.append(np.concatenate([ci - _rot(np.broadcast_to(b.com_b[i], ci.shape), ti),
                                         ti[:, None]], axis=1))
        modes = [rec_mode[i, : count[i]].copy() for i in range(m)]
    return BatchOutcome(pose, c.copy(), success, settle, steps, trav, thl, poses, modes)


def _mode_label(code: np.ndarray) -> str:
    return f"N:{CONTACT_MODES[int(code[0])]},M:{CONTACT_MODES[int(code[1])]}"


def simulate_pushes(scenes: Sequence[PushScene], settings: SimSettings | None = None, *,
                    record: bool = True) -> list[PushOutcome]:
    """Simulate several pushes at once (vectorised over the pushes) and return outcomes.

    Parameters
    ----------
    scenes : sequence of PushScene
    settings : SimSettings, optional
    record : bool
        Keep the trajectory (travel, poses, contact modes) in each outcome.

    Returns
    -------
    list of PushOutcome
        ``engine`` is ``"quasistatic"``.
    """
    cfg = settings or SimSettings()
    out = simulate_batch(scenes, cfg, record=record)
    results = []
    for i in range(len(scenes)):
        fp = out.final_pose[i]
        trav: tuple[float, ...] = ()
        poses: tuple[tuple[float, float, float], ...] = ()
        modes: tuple[str, ...] = ()
        if record and out.poses is not None and out.modes is not None:
            trav = tuple(float(v) for v in out.travel[i])
            poses = tuple((float(p[0]), float(p[1]), float(p[2])) for p in out.poses[i])
            modes = tuple(_mode_label(mc) for mc in out.modes[i])
        results.append(PushOutcome(
            engine="quasistatic", final_pose=Pose(float(fp[0]), float(fp[1]), float(fp[2])),
            success=bool(out.success[i]), settle_distance=float(out.settle_distance[i]),
            settle_tolerance=cfg.settle_tolerance, travel=trav, poses=poses,
            contact_modes=modes))
    return results


def simulate_push(scene: PushScene, settings: SimSettings | None = None, *,
                  record: bool = True) -> PushOutcome:
    """Simulate one push (the per-push entry point, M = 1).

    Examples
    --------
    >>> from pushplan.sim.corner_scene import corner_scene
    >>> from pushplan import Corner, Tool
    >>> sc = corner_scene(Corner(math.radians(90), (39.6, 30.2)),
    ...                   Tool((-28.5, -2.5), (29.4, -2.5), math.radians(14.8)),
    ...                   theta0=math.radians(40.0), push_distance=300.0)
    >>> out = simulate_push(sc)
    >>> out.success, round(math.degrees(out.final_pose.theta), 1)
    (True, 52.2)
    """
    return simulate_pushes([scene], settings, record=record)[0]
