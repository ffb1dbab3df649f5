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
contact geometry is taken at the end of the step (implicit; its geometric stiffness is in
the Jacobian), the friction laws use the BDF2 velocity where the modes stay. The smooth
system is solved by Newton's method with a line search, the modes by an active-set
iteration (a complementarity problem with at most two contacts), for M pushes at once with
numpy. The step size follows the part's turning and its rate of change (see the docs).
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
from ..polygon import Edges, counter_clockwise, edges, nearest_on_boundary, signed_area
from .pressure import DEFAULT_COUNT, part_size, uniform_pressure
from .scene import PushOutcome, PushScene

__all__ = [
    "SimSettings",
    "BatchOutcome",
    "simulate_push",
    "simulate_pushes",
    "simulate_batch",
    "initial_gaps",
    "CONTACT_MODES",
    "STOP_REASONS",
]

#: Contact modes in the order of their codes.
CONTACT_MODES = ("none", "slide", "stick")
#: Why a push ended, in the order of the codes of :attr:`BatchOutcome.stopped`: the tool
#: travelled the whole push distance, the part had settled between both fingers or had
#: escaped them (both only with ``stop_early``), or the simulator's step limit was reached.
STOP_REASONS = ("distance", "settled", "escaped", "step_limit")
#: With ``stop_early``, a settled push stops once the bound on its remaining turn is below
#: this fraction of the settle tolerance.
TAIL_FRACTION = 0.25
#: Contact normals (sine of their angle) at least this far from parallel fix the part.
NONPARALLEL = math.sin(math.radians(1.0))
#: Clearance (× L) by which both finger paths must miss the part for it to have escaped.
ESCAPE_MARGIN = 1e-6
#: Newton stops when the dimensionless squared residual falls below this.
MERIT_TOLERANCE = 1e-14
#: Newton evaluates all rows while more than this fraction is unconverged, else a subset.
SUBSET_FRACTION = 0.2
#: Below this merit Newton's last step needs no further evaluation.
NEWTON_FINAL = 1e-8
#: Step lengths tried by the line search (2^-1 … 2^-LINE_SEARCH).
LINE_SEARCH = 12
#: The last exponent of each group of step lengths the line search tries in one call.
LINE_GROUPS = (3, LINE_SEARCH)
#: A step whose merit stays above this after Newton's method is repeated shorter.
FAILED_MERIT = 1e-8
#: Radius (× L) to which the simulator rounds the part's convex vertices.
VERTEX_ROUNDING = 2e-4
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
    schema_version: int = SCHEMA_VERSION

    def __post_init__(self) -> None:
        for name in ("max_rotation_step", "rate_change", "max_step", "min_step", "approach_step",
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
    stopped : ndarray of int8, shape (M,)
        Why each push ended, a code into :data:`STOP_REASONS`: ``0`` the whole push
        distance, ``1`` settled and ``2`` escaped (only with ``stop_early``), ``3`` the step
        limit ``SimSettings.max_steps``.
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
    step, the residual of the equilibrium and its Newton solve.

    Per contact k (axis 1 of the (m, 2) arrays) the wrench of a unit normal force is
    A = (n_x, n_y, a2) and that of a unit tangential force T = (t_x, t_y, t2), with the
    outward normal n, the tangent t = (−n_y, n_x) and ω̃ = L Δθ as the third coordinate.
    """

    #: Attributes fixed during the step (the rest is the geometry at the current iterate).
    STATIC = ("ca", "cb", "dprev", "size", "c", "th", "h", "mu_s", "mu_c", "wiggle", "z",
              "eps2", "jx", "jy", "pw", "prb", "s_inv", "ux", "uy", "fw", "com_b", "rgeom",
              "e_start", "e_vec", "e_len2", "e_normal", "e_normal0", "e_normal1")

    def __init__(self, b: _Batch, idx: np.ndarray, c: FloatArray, th: FloatArray,
                 travel: FloatArray, h: FloatArray, z: FloatArray, settings: SimSettings,
                 dprev: FloatArray, omega: FloatArray) -> None:
        size = b.size[idx]
        # BDF2 with the step ratio ω = h/h_prev (ω = 0: implicit Euler).
        self.ca = (1.0 + 2.0 * omega) / (1.0 + omega)
        self.cb = omega * omega / (1.0 + omega)
        self.dprev = dprev
        self.size = size
        self.c = c
        self.th = th
        self.h = h
        self.mu_s = b.mu_s[idx]
        self.mu_c = b.mu_c[idx]
        self.wiggle = b.amp[idx] > 0
        self.z = z
        self.eps2 = (settings.smoothing * h) ** 2
        prb = b.pr[idx]
        self.prb = prb  # pressure points about the CoM, body frame
        cs, sn = np.cos(th)[:, None], np.sin(th)[:, None]
        px = cs * prb[..., 0] - sn * prb[..., 1]
        py = sn * prb[..., 0] + cs * prb[..., 1]
        self.jx = -py / size[:, None]
        self.jy = px / size[:, None]
        self.pw = b.pw[idx]
        self.s_inv = b.s_inv[idx]
        self.ux = b.u[idx, 0]
        self.uy = b.u[idx, 1]
        self.fw = _fingers_world(b, idx, travel + h)  # the fingers at the end of the step
        self.com_b = b.com_b[idx]
        self.rgeom = b.radius_geom[idx]
        ed = b.edges
        self.e_start, self.e_vec, self.e_len2 = ed.start[idx], ed.vec[idx], ed.length2[idx]
        self.e_normal, self.e_normal0 = ed.normal[idx], ed.normal0[idx]
        self.e_normal1 = ed.normal1[idx]
        self.geometry(np.zeros((idx.size, 3)))

    def geometry(self, q: FloatArray) -> None:
        """Contact data at the end of the step for the displacement ``q``.

        The gap, normal and contact point are taken where the part would be after the step
        (an implicit step: the restoring moment of stage 3 comes from this geometry, and an
        explicit one would make large steps oscillate). The gap is linearised about ``q``:
        ``A·q' − b`` is minus the gap at ``q' = q``. ``g`` gives the turn of the normal,
        ∂n/∂q_j = t g_j: with the part on a flat facet (g = (0, 0, 1/L)), towards the finger
        at a rounded vertex (g = −(t_x, t_y, t·(k × r)/L)/ρ); it makes the geometric
        stiffness of the Jacobian.
        """
        size = self.size[:, None]
        th_end = self.th + q[:, 2] / self.size
        cs, sn = np.cos(th_end)[:, None], np.sin(th_end)[:, None]
        dx = self.fw[..., 0] - (self.c[:, 0] + q[:, 0])[:, None]  # finger from the CoM
        dy = self.fw[..., 1] - (self.c[:, 1] + q[:, 1])[:, None]
        pb = np.empty(self.fw.shape)
        pb[..., 0] = cs * dx + sn * dy + self.com_b[:, 0:1]
        pb[..., 1] = -sn * dx + cs * dy + self.com_b[:, 1:2]
        sd, near, nb, edge, vert = nearest_on_boundary(
            pb, Edges(self.e_start, self.e_vec, self.e_len2, self.e_normal, self.e_normal0,
                      self.e_normal1))
        nx = cs * nb[..., 0] - sn * nb[..., 1]
        ny = sn * nb[..., 0] + cs * nb[..., 1]
        rbx = near[..., 0] - self.com_b[:, 0:1]
        rby = near[..., 1] - self.com_b[:, 1:2]
        rx = cs * rbx - sn * rby  # contact point from the CoM, world
        ry = sn * rbx + cs * rby
        fxn = dx * ny - dy * nx
        fxt = dx * nx + dy * ny  # (f − c) × t with t = (−n_y, n_x)
        gap = sd - self.rgeom[:, None]
        self.nx, self.ny = nx, ny
        self.a2 = fxn / size
        self.t2 = (fxt - sd) / size
        self.fxn, self.fxt = fxn, fxt
        self.gap_end = gap
        self.edge = edge
        self.rbx, self.rby = rbx, rby
        self.b = gap + nx * q[:, 0:1] + ny * q[:, 1:2] + self.a2 * q[:, 2:3]
        un = self.ux[:, None] * nx + self.uy[:, None] * ny
        self.un = un
        self.e = self.h[:, None] * (-self.ux[:, None] * ny + self.uy[:, None] * nx)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_rho = np.where(vert, 1.0 / np.maximum(sd, 1e-12 * size), 0.0)
        kxr_t = (ry * ny + rx * nx) / size  # t·(k × r) / L
        self.g0 = ny * inv_rho
        self.g1 = -nx * inv_rho
        self.g2 = np.where(vert, -kxr_t * inv_rho, 1.0 / size)

    def velocity(self, q: FloatArray) -> FloatArray:
        """The part's velocity × h for the displacement ``q``: ``q`` for the implicit Euler
        step, ``ca q − cb d_prev`` for the second-order BDF step (variable step ratio)."""
        return np.asarray(self.ca[:, None] * q - self.cb[:, None] * self.dprev)

    def slip(self, q: FloatArray) -> FloatArray:
        """Tangential slip of the part against each finger over the step, (m, 2)."""
        return np.asarray(-self.ny * q[:, 0:1] + self.nx * q[:, 1:2] + self.t2 * q[:, 2:3]
                          - self.e)

    def weights(self, lam: FloatArray, chi_z: FloatArray) -> FloatArray:
        """Pressure weights with the load shift of the fingers' vertical friction."""
        w: FloatArray = self.pw
        if not self.wiggle.any():
            return w
        fz = self.mu_c[:, None] * lam * chi_z  # upward force on the part (units of m g)
        a = -fz.sum(axis=1)
        mom_x = -np.sum(fz * self.rbx, axis=1)
        mom_y = -np.sum(fz * self.rby, axis=1)
        bx = self.s_inv[:, 0, 0] * mom_x + self.s_inv[:, 0, 1] * mom_y
        by = self.s_inv[:, 1, 0] * mom_x + self.s_inv[:, 1, 1] * mom_y
        shift = 1.0 + a[:, None] + bx[:, None] * self.prb[..., 0] + \
            by[:, None] * self.prb[..., 1]
        return np.asarray(np.where(self.wiggle[:, None], w * np.maximum(shift, 0.0), w))

    def residual(self, x: FloatArray, mode: np.ndarray, sigma: FloatArray,
                 jac: bool) -> tuple[FloatArray, FloatArray | None]:
        m = x.shape[0]
        q = x[:, :3]
        lam = x[:, [3, 5]]
        phi = x[:, [4, 6]]
        qe = self.velocity(q)
        wig = self.wiggle[:, None]
        s = self.slip(q)
        sv = self.slip(qe)
        zf = np.where(wig, self.z[:, None], 1.0)
        rho_s = np.sqrt(sv * sv + zf * zf)
        chi = sv / rho_s
        fric = np.where(wig, chi, sigma)
        chi_z = np.where(wig, zf / rho_s, 0.0)
        w = self.weights(np.maximum(lam, 0.0), chi_z) * self.mu_s[:, None]
        vx = qe[:, 0:1] + qe[:, 2:3] * self.jx
        vy = qe[:, 1:2] + qe[:, 2:3] * self.jy
        rho = np.sqrt(vx * vx + vy * vy + self.eps2[:, None])
        wr = w / rho
        wux, wuy = wr * vx, wr * vy
        nx, ny = self.nx, self.ny
        res = np.empty((m, 7))
        res[:, 0] = wux.sum(axis=1) + np.sum(lam * nx + phi * ny, axis=1)
        res[:, 1] = wuy.sum(axis=1) + np.sum(lam * ny - phi * nx, axis=1)
        res[:, 2] = np.sum(wux * self.jx + wuy * self.jy, axis=1) + \
            np.sum(lam * self.a2 - phi * self.t2, axis=1)
        aq = nx * q[:, 0:1] + ny * q[:, 1:2] + self.a2 * q[:, 2:3] - self.b
        mu = self.mu_c[:, None]
        on = mode == _ON
        st = mode == _STICK
        off = mode == _OFF
        r1 = np.where(off, lam, aq)
        r2 = np.where(off, phi, np.where(st, s, phi + mu * lam * fric))
        res[:, 3] = r1[:, 0]
        res[:, 4] = r2[:, 0]
        res[:, 5] = r1[:, 1]
        res[:, 6] = r2[:, 1]
        if not jac:
            return res, None
        ux, uy = vx / rho, vy / rho
        wa = wr * self.ca[:, None]  # ∂(velocity)/∂q = ca
        p11 = wa * (1.0 - ux * ux)
        p12 = -wa * ux * uy
        p22 = wa * (1.0 - uy * uy)
        h02 = p11 * self.jx + p12 * self.jy
        h12 = p12 * self.jx + p22 * self.jy
        jm = np.zeros((7, 7, m))  # filled row by row with contiguous writes
        jm[0, 0] = p11.sum(axis=1)
        jm[0, 1] = jm[1, 0] = p12.sum(axis=1)
        jm[1, 1] = p22.sum(axis=1)
        jm[0, 2] = jm[2, 0] = h02.sum(axis=1)
        jm[1, 2] = jm[2, 1] = h12.sum(axis=1)
        jm[2, 2] = np.sum(h02 * self.jx + h12 * self.jy, axis=1)
        # Geometric stiffness: Σ_k (λ ∂A + φ ∂(−T)) = Σ_k c_k ⊗ g_k plus two terms of row 2.
        size = self.size[:, None]
        c0 = -lam * ny + phi * nx
        c1 = lam * nx + phi * ny
        c2 = (lam * self.fxt + phi * self.fxn) / size
        g = (self.g0, self.g1, self.g2)
        for i, ci in enumerate((c0, c1, c2)):
            for j in range(3):
                jm[i, j] += np.sum(ci * g[j], axis=1)
        jm[2, 0] += np.sum(c0 / size, axis=1)
        jm[2, 1] += np.sum(c1 / size, axis=1)
        # ∂(slip)/∂q = T + (b·q + h u·n) g + (−n_x q₂/L, −n_y q₂/L, 0).
        beta = -nx * q[:, 0:1] - ny * q[:, 1:2] - self.a2 * q[:, 2:3] + \
            self.h[:, None] * self.un
        q2l = q[:, 2:3] / size
        ds = (-ny + beta * self.g0 - nx * q2l, nx + beta * self.g1 - ny * q2l,
              self.t2 + beta * self.g2)
        # The same for the slip velocity T·qe − e (qe = ca q − cb d_prev).
        ca = self.ca[:, None]
        beta_v = -nx * qe[:, 0:1] - ny * qe[:, 1:2] - self.a2 * qe[:, 2:3] + \
            self.h[:, None] * self.un
        qe2l = qe[:, 2:3] / size
        dsv = (-ca * ny + beta_v * self.g0 - nx * qe2l, ca * nx + beta_v * self.g1 - ny * qe2l,
               ca * self.t2 + beta_v * self.g2)
        dchi = zf * zf / rho_s**3
        tang_v = np.where(on & wig & ~off, mu * lam * dchi, 0.0)
        tang = np.where(st & ~off, 1.0, 0.0)
        normal = np.where(off, 0.0, 1.0)
        fr = np.where(on, mu * fric, 0.0)
        for k in range(2):
            cl, cp = 3 + 2 * k, 4 + 2 * k
            nk, ak = normal[:, k], self.a2[:, k]
            jm[0, cl], jm[1, cl], jm[2, cl] = nx[:, k], ny[:, k], ak
            jm[0, cp], jm[1, cp], jm[2, cp] = ny[:, k], -nx[:, k], -self.t2[:, k]
            jm[cl, 0], jm[cl, 1], jm[cl, 2] = nk * nx[:, k], nk * ny[:, k], nk * ak
            jm[cl, cl] = 1.0 - nk
            tk, tv = tang[:, k], tang_v[:, k]
            for j in range(3):
                jm[cp, j] = tk * ds[j][:, k] + tv * dsv[j][:, k]
            jm[cp, cl] = fr[:, k]
            jm[cp, cp] = np.where(st[:, k], 0.0, 1.0)
        return res, np.ascontiguousarray(jm.transpose(2, 0, 1))

    def merit(self, res: FloatArray, mode: np.ndarray) -> FloatArray:
        """Squared norm of the residual with each row made dimensionless (forces by μ_s,
        lengths by h), shape (m,)."""
        fs = self.mu_s[:, None]
        hs = self.h[:, None]
        normal = np.where(mode == _OFF, fs, hs)
        tangent = np.where(mode == _STICK, hs, fs)
        r0 = res[:, :3] / fs
        r1 = res[:, [3, 5]] / normal
        r2 = res[:, [4, 6]] / tangent
        return np.asarray(np.sum(r0 * r0, axis=1) + np.sum(r1 * r1, axis=1)
                          + np.sum(r2 * r2, axis=1))

    def evaluate(self, x: FloatArray, mode: np.ndarray, sigma: FloatArray,
                 ) -> tuple[FloatArray, ...]:
        """Geometry at ``x``, then the residual, its Jacobian, the merit, and the gaps,
        slip velocities (× h) and contact normals at the end of the step."""
        self.geometry(x[:, :3])
        res, jac = self.residual(x, mode, sigma, True)
        assert jac is not None
        nrm = np.stack([self.nx, self.ny], axis=-1)
        sv = self.slip(self.velocity(x[:, :3]))
        amat = np.stack([self.nx, self.ny, self.a2], axis=-1)
        tmat = np.stack([-self.ny, self.nx, self.t2], axis=-1)
        return res, jac, self.merit(res, mode), self.gap_end, sv, nrm, amat, tmat

    def newton(self, x: FloatArray, mode: np.ndarray, sigma: FloatArray,
               iterations: int) -> tuple[FloatArray, ...]:
        """Newton's method with a backtracking line search on :meth:`merit`.

        While many rows are unconverged an iteration evaluates all of them at once
        (converged rows stay put; one call on many rows costs little more than on a part),
        then only the rest; the rows whose full step does not lower the merit enough are
        backtracked on their own. The evaluation at a trial point also gives the next
        Newton step; a row whose merit is already below ``NEWTON_FINAL`` takes its last,
        quadratically convergent step without another evaluation (its gaps and slips
        updated to first order). Returns the solution, the gaps, slip velocities and
        normals there, and the merit.
        """
        x = x.copy()
        res, jac, f, gap, slip, nrm, amat, tmat = self.evaluate(x, mode, sigma)
        out = [x, res, jac, f, gap, slip, nrm, amat, tmat]

        def take(dst: np.ndarray, src: np.ndarray, vals: tuple[FloatArray, ...]) -> None:
            for arr, v in zip(out, vals, strict=True):
                arr[dst] = v[src]

        todo = np.flatnonzero(f > MERIT_TOLERANCE)
        for _ in range(iterations):
            if todo.size == 0:
                break
            dx = _solve3(jac[todo], -res[todo])
            # Keep a Newton step within a few step lengths.
            big = np.max(np.abs(dx[:, :3]), axis=1) / (4.0 * self.h[todo])
            dx *= (1.0 / np.maximum(big, 1.0))[:, None]
            last = (f[todo] < NEWTON_FINAL) & (big <= 1.0)
            if last.any():
                rows, d = todo[last], dx[last]
                dq = d[:, :3]
                x[rows] += d
                gap[rows] -= np.einsum("rkj,rj->rk", amat[rows], dq)
                slip[rows] += np.einsum("rkj,rj->rk", tmat[rows], dq) * self.ca[rows, None]
                f[rows] = 0.0
                todo, dx = todo[~last], dx[~last]
                if todo.size == 0:
                    break
            t = np.ones(todo.size)
            if todo.size > SUBSET_FRACTION * x.shape[0]:
                xt = x.copy()
                xt[todo] += dx
                vals = (xt, *self.evaluate(xt, mode, sigma))
                sel = todo
            else:
                xt = x[todo] + dx
                vals = (xt, *self._subset(todo).evaluate(xt, mode[todo], sigma[todo]))
                sel = np.arange(todo.size)
            ok = vals[3][sel] <= (1.0 - 1e-4) * f[todo]
            take(todo[ok], sel[ok], vals)
            pend = np.flatnonzero(~ok)
            if pend.size:
                # Backtrack the rest: each row takes the longest of the step lengths
                # 2^-1 … 2^-LINE_SEARCH that lowers its merit enough. They are tried in
                # groups (one call per group, for the rows still without one): most rows
                # find theirs in the first.
                t[pend] = 0.0
                lo = 1
                for hi in LINE_GROUPS:
                    if pend.size == 0:
                        break
                    rows = todo[pend]
                    nt_ = hi - lo + 1
                    ts = 0.5 ** np.arange(lo, hi + 1)
                    rr = np.tile(rows, nt_)
                    tt = np.repeat(ts, rows.size)
                    xs = x[rr] + tt[:, None] * np.tile(dx[pend], (nt_, 1))
                    vals = (xs, *self._subset(rr).evaluate(xs, mode[rr], sigma[rr]))
                    good = (vals[3] <= (1.0 - 1e-4 * tt) * f[rr]).reshape(nt_, rows.size)
                    first = np.argmax(good, axis=0)
                    found = good[first, np.arange(rows.size)]
                    pick = first * rows.size + np.arange(rows.size)
                    take(rows[found], pick[found], vals)
                    t[pend[found]] = ts[first[found]]
                    pend = pend[~found]
                    lo = hi + 1
            small = np.max(np.abs(t[:, None] * dx[:, :3]), axis=1) < 1e-12 * self.h[todo]
            todo = todo[(f[todo] > MERIT_TOLERANCE) & ~small]
        return x, gap, slip, nrm, f

    def _subset(self, rows: np.ndarray) -> _Step:
        sub = object.__new__(_Step)
        for key in self.STATIC:
            setattr(sub, key, getattr(self, key)[rows])
        return sub


def _start_guess(st: _Step, x: FloatArray, mode: np.ndarray, fresh: np.ndarray) -> None:
    """Where the warm start has no motion, or the contact modes have just changed, and a
    contact is active, start from moving with the tool, corrected by the smallest
    displacement that closes the active contacts' gaps (in place).

    The support's dissipation has its kink at zero motion, where Newton's model of it is
    useless; and the last step's motion after a change of contacts can push a finger deep
    into the part near a vertex, where the nearest facet is the wrong one.
    """
    on = mode != _OFF
    still = np.max(np.abs(x[:, :3]), axis=1) < 1e-3 * st.h
    rows = np.flatnonzero((still | fresh) & on.any(axis=1))
    if rows.size == 0:
        return
    a = np.stack([st.nx[rows], st.ny[rows], st.a2[rows]], axis=-1) * on[rows, :, None]
    b = st.b[rows] * on[rows]
    aat = np.einsum("rki,rli->rkl", a, a) + np.where(on[rows], 0.0, 1.0)[:, :, None] * \
        np.eye(2)[None]
    # Move with the tool, plus the smallest correction that closes the gaps.
    base = np.zeros((rows.size, 3))
    base[:, 0] = st.h[rows] * st.ux[rows]
    base[:, 1] = st.h[rows] * st.uy[rows]
    b = b - np.einsum("rki,ri->rk", a, base)
    # Two active contacts with the same constraint row (a facet flat against both fingers)
    # make aat singular: then the least-squares correction.
    y = _solve3(aat, b)
    x[rows, :3] = base + np.einsum("rki,rk->ri", a, y)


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


class _EarlyStop:
    """The stop tests of ``stop_early`` (see ``docs/simulator.md``), per push.

    *Settled.* From the moment both fingers touch, with contact normals at least 1° from
    parallel (so that the orientation fixes the part's place; on one facet it could still
    slide along the fingers), the orientation is sampled at checkpoints every L/4 of tool
    travel (interpolated inside the step that passes one); a finger that leaves starts
    them afresh. With the last five, and the turns a₁, a₂ over the last two quarters:
    stage 3 approaches its rest as e^(−ks), so a₂/a₁ = ρ = e^(−kL/4) and the turn still to
    come is the geometric tail |a₂| ρ/(1 − ρ); and while the turning rate does not grow
    again it is at most |a₂| × (the rest of the travel)/(L/4). The push stops once it
    has turned less than the settle tolerance over the last L and the smaller of these
    bounds (the first only where a₁, a₂ turn the same way and ρ < 1) is below
    ``TAIL_FRACTION`` × the tolerance.

    *Escaped.* No finger in contact, and the straight path of each finger from where it
    is (a ray along the push) stays farther than its radius from the part, which does
    not move without contact: no polygon edge crosses the ray, no vertex lies within the
    radius of it, and the finger lies farther than the radius from every edge.
    """

    def __init__(self, b: _Batch, cfg: SimSettings) -> None:
        self.b = b
        self.tol = cfg.settle_tolerance
        self.quarter = 0.25 * b.size
        self.next = np.full(b.m, np.inf)  # travel of the next checkpoint
        self.theta = np.zeros((b.m, 5))  # the orientation at the last five checkpoints
        self.count = np.zeros(b.m, dtype=int)  # checkpoints since both fingers touch
        self.still = b.amp <= 0  # wiggling parts oscillate: never settled early

    def update(self, acc: np.ndarray, c: FloatArray, th0: FloatArray, th: FloatArray,
               travel: FloatArray, h: FloatArray, mode: np.ndarray, normal: FloatArray,
               ) -> np.ndarray:
        """After an accepted step of the pushes ``acc`` (orientation ``th0`` before it,
        state ``c``, ``th``, ``travel``, ``mode`` and contact normals (r, 2, 2) after it,
        length ``h``): the stop code of each (0 to go on, 1 settled, 2 escaped)."""
        code = np.zeros(acc.size, dtype=np.int8)
        cross = normal[:, 0, 0] * normal[:, 1, 1] - normal[:, 0, 1] * normal[:, 1, 0]
        both = np.all(mode != _OFF, axis=1) & self.still[acc] & \
            (np.abs(cross) >= NONPARALLEL)
        off = acc[~both]
        self.count[off] = 0
        self.next[off] = np.inf
        new = both & (self.count[acc] == 0)
        rows = acc[new]
        self.theta[rows, -1] = th[new]
        self.count[rows] = 1
        self.next[rows] = travel[new] + self.quarter[rows]
        passed = both & ~new & (travel >= self.next[acc])
        if passed.any():
            rows = acc[passed]
            s1 = travel[passed]
            s0 = s1 - h[passed]
            mark = self.next[rows]
            f = np.clip((mark - s0) / np.maximum(s1 - s0, 1e-300), 0.0, 1.0)
            t_mark = th0[passed] + f * (th[passed] - th0[passed])
            cp = self.theta[rows]
            cp[:, :-1] = cp[:, 1:]
            cp[:, -1] = t_mark
            self.theta[rows] = cp
            self.count[rows] += 1
            self.next[rows] = mark + self.quarter[rows]
            a1 = cp[:, 3] - cp[:, 2]
            a2 = cp[:, 4] - cp[:, 3]
            left = np.maximum(self.b.dist[rows] - s1, 0.0) / self.quarter[rows]
            decay = (a1 * a2 > 0) & (np.abs(a2) < np.abs(a1))
            with np.errstate(divide="ignore", invalid="ignore"):
                rho = np.where(decay, a2 / a1, 0.0)
                geo = np.where(decay, rho / (1.0 - rho), np.inf)
            tail = np.abs(a2) * np.minimum(geo, left)
            settled = (self.count[rows] >= 5) & (np.abs(cp[:, 4] - cp[:, 0]) < self.tol) & \
                (tail <= TAIL_FRACTION * self.tol)
            code[np.flatnonzero(passed)[settled]] = 1
        loose = np.all(mode == _OFF, axis=1)
        if loose.any():
            sub = np.flatnonzero(loose)
            code[sub[self._escaped(acc[sub], c[sub], th[sub], travel[sub])]] = 2
        return code

    def _escaped(self, rows: np.ndarray, c: FloatArray, th: FloatArray, travel: FloatArray,
                 ) -> np.ndarray:
        """Whether neither finger's path along the push meets the part any more."""
        b = self.b
        ed = b.edges
        v = c[:, None, :] + _rot(ed.start[rows] - b.com_b[rows, None, :], th[:, None])
        e = _rot(ed.vec[rows], th[:, None])  # (r, E, 2)
        f = _fingers_world(b, rows, travel)  # (r, 2, 2)
        ux, uy = b.u[rows, 0, None, None], b.u[rows, 1, None, None]
        d = v[:, None] - f[:, :, None]  # (r, 2, E, 2): vertices from each finger
        a0 = d[..., 0] * ux + d[..., 1] * uy  # along the push
        p0 = -d[..., 0] * uy + d[..., 1] * ux  # across it
        ea = (e[..., 0] * b.u[rows, 0, None] + e[..., 1] * b.u[rows, 1, None])[:, None]
        ep = (-e[..., 0] * b.u[rows, 1, None] + e[..., 1] * b.u[rows, 0, None])[:, None]
        a1, p1 = a0 + ea, p0 + ep
        rad = (b.radius_geom[rows] + ESCAPE_MARGIN * b.size[rows])[:, None, None]
        vert = np.where(a0 < 0, np.hypot(a0, p0), np.abs(p0)) > rad
        with np.errstate(divide="ignore", invalid="ignore"):
            at = a0 + (a1 - a0) * p0 / (p0 - p1)
            len2 = ea * ea + ep * ep
            t = np.where(len2 > 0, np.clip(-(a0 * ea + p0 * ep) / len2, 0.0, 1.0), 0.0)
        crossing = (p0 * p1 < 0) & (at >= 0)
        near = np.hypot(a0 + t * ea, p0 + t * ep) > rad
        return np.asarray(np.all(vert & ~crossing & near, axis=(1, 2)))


class _Records:
    """The samples of M pushes (travel, orientation and, with ``record``, CoM and contact
    modes), one row per push, grown as needed."""

    def __init__(self, m: int, record: bool, cap: int = 64) -> None:
        self.s = np.full((m, cap), np.nan)
        self.th = np.full((m, cap), np.nan)
        self.c = np.full((m, cap, 2), np.nan) if record else None
        self.mode = np.zeros((m, cap, 2), dtype=np.int8) if record else None
        self.count = np.zeros(m, dtype=int)

    def append(self, rows: np.ndarray, travel: FloatArray, th: FloatArray, c: FloatArray,
               mode: np.ndarray) -> None:
        """One sample more for each of ``rows`` (the state arrays are over all pushes)."""
        cap = self.s.shape[1]
        if np.max(self.count[rows]) >= cap:
            m = self.s.shape[0]
            self.s = np.concatenate([self.s, np.full((m, cap), np.nan)], axis=1)
            self.th = np.concatenate([self.th, np.full((m, cap), np.nan)], axis=1)
            if self.c is not None and self.mode is not None:
                self.c = np.concatenate([self.c, np.full((m, cap, 2), np.nan)], axis=1)
                self.mode = np.concatenate([self.mode, np.zeros((m, cap, 2), np.int8)],
                                           axis=1)
        k = self.count[rows]
        self.s[rows, k] = travel[rows]
        self.th[rows, k] = th[rows]
        if self.c is not None and self.mode is not None:
            self.c[rows, k] = c[rows]
            self.mode[rows, k] = mode[rows]
        self.count[rows] += 1


def simulate_batch(scenes: Sequence[PushScene], settings: SimSettings | None = None, *,
                   record: bool = True, stop_early: bool = False) -> BatchOutcome:
    """Simulate M pushes at once; the array form of :func:`simulate_pushes`.

    Every step of the loop advances all unfinished pushes with numpy operations over the
    pushes (no Python loop per push inside a step). Each push keeps its own step size.

    Parameters
    ----------
    scenes : sequence of PushScene
    settings : SimSettings, optional
    record : bool
        Keep each push's poses and contact modes at every step.
    stop_early : bool
        Stop each push as soon as its outcome can no longer change (see
        ``docs/simulator.md``): *settled* — both fingers in contact, the part turned less
        than ``settings.settle_tolerance`` over the last L of travel, and the bound on its
        remaining turn (the geometric tail of the last two half-L turns) is below a quarter
        of that tolerance (not for wiggling fingers); *escaped* — no finger in contact and
        neither finger's straight path meets the part any more. A stopped push's final pose
        is its pose carried on to the push distance (a settled part translated with the
        tool, an escaped one left where it is), and its records end with that pose at the
        push distance; ``success`` and ``settle_distance`` keep their meaning. Also with
        it, a step that ends with no finger in contact does not move the part (without it,
        the second-order step can carry a part on after a finger leaves it).

    Returns
    -------
    BatchOutcome

    Examples
    --------
    Table I row 5 started with its vertex at two places (x_G 0 and 35 mm): the first is
    captured, the second slips past finger M.

    >>> from pushplan.sim.corner_scene import corner_scene
    >>> from pushplan import Corner, Tool
    >>> corner, tool = Corner(math.radians(90), (39.6, 30.2)), Tool((-28.5, -2.5), (29.4, -2.5))
    >>> scenes = [corner_scene(corner, tool.with_rotation(math.radians(14.8)), math.radians(40.0),
    ...                        push_distance=300.0, vertex_x=x) for x in (0.0, 35.0)]
    >>> full = simulate_batch(scenes, record=False)
    >>> fast = simulate_batch(scenes, record=False, stop_early=True)
    >>> [STOP_REASONS[k] for k in fast.stopped], fast.success.tolist()
    (['settled', 'escaped'], [True, False])
    >>> bool(np.all(fast.steps < full.steps)), full.success.tolist()
    (True, [True, False])
    >>> bool(np.degrees(np.abs(fast.final_pose[:, 2] - full.final_pose[:, 2])).max() < 0.05)
    True
    """
    cfg = settings or SimSettings()
    if len(scenes) == 0:
        e = np.zeros((0,))
        return BatchOutcome(np.zeros((0, 3)), np.zeros((0, 2)), np.zeros(0, bool), e,
                            np.zeros(0, int), [], [], [] if record else None,
                            [] if record else None, np.zeros(0, dtype=np.int8))
    b = _Batch(scenes, cfg)
    m = b.m
    c = b.c0.copy()
    th = b.theta0.copy()
    travel = np.zeros(m)
    h = cfg.approach_step * b.size
    mode = np.zeros((m, 2), dtype=np.int8)
    sigma = np.ones((m, 2))
    x = np.zeros((m, 7))  # the last step's solution per unit of travel (forces as they are)
    x_prev = np.zeros((m, 7))
    h_last = np.zeros(m)
    h_prev = np.zeros(m)
    smooth = np.zeros(m, dtype=bool)  # the last two steps had the same contact modes
    steps = np.zeros(m, dtype=int)
    rec = _Records(m, record)
    rec.append(np.arange(m), travel, th, c, mode)
    tiny = 1e-9 * b.size
    h_max = cfg.max_step * b.size
    h_min = cfg.min_step * b.size
    wig_h = np.where(b.amp > 0, b.speed / (cfg.wiggle_steps_per_cycle *
                                           np.maximum(b.freq, 1e-300)), np.inf)
    retry = np.zeros(m, dtype=bool)
    stopped = np.zeros(m, dtype=np.int8)
    early = _EarlyStop(b, cfg) if stop_early else None
    active = np.flatnonzero(travel < b.dist - tiny)
    guard = 0
    while active.size:
        guard += 1
        if guard > cfg.max_steps:
            stopped[active] = 3
            break
        idx = active
        now = _contacts(b, idx, c[idx], th[idx], travel[idx])
        gap = now.gap
        free = np.all(mode[idx] == _OFF, axis=1)
        reach = np.maximum(np.min(gap, axis=1), 0.0)
        hh = np.where(free & ~retry[idx],
                      np.clip(reach, cfg.approach_step * b.size[idx], h_max[idx]), h[idx])
        hh = np.minimum(np.minimum(hh, wig_h[idx]), b.dist[idx] - travel[idx])
        hh = np.maximum(hh, np.minimum(h_min[idx], b.dist[idx] - travel[idx]))
        t0 = travel[idx] / b.speed[idx]
        z = _wiggle_z(b, idx, t0, hh, cfg.wiggle_steps_per_cycle)
        # The second-order (BDF2) step where the modes stay and the last step exists.
        keep = (h_last[idx] > 0) & smooth[idx] & cfg.second_order
        omega = np.where(keep, hh / np.maximum(h_last[idx], 1e-300), 0.0)
        omega = np.minimum(omega, 2.0)
        dprev = x[idx, :3] * h_last[idx, None]
        st = _Step(b, idx, c[idx], th[idx], travel[idx], hh, z, cfg, dprev, omega)
        md = mode[idx].copy()
        sg = sigma[idx].copy()
        # Contacts that the step would close join in; the warm start is the last step's
        # solution scaled to this step.
        close = (md == _OFF) & (st.b < tiny[idx, None])
        new_mode = np.where(b.mu_c[idx, None] > 0, np.where(b.amp[idx, None] > 0, _ON,
                                                             _STICK), _ON)
        md = np.where(close, new_mode, md).astype(np.int8)
        # Warm start: the last two steps' solutions extrapolated to this step's midpoint.
        sm = smooth[idx] & np.all(md == mode[idx], axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            lever = np.where(sm, (h_last[idx] + hh) / (h_last[idx] + h_prev[idx]), 0.0)
        xx = x[idx] + np.nan_to_num(lever)[:, None] * (x[idx] - x_prev[idx])
        xx[:, :3] *= hh[:, None]
        _start_guess(st, xx, md, ~sm)
        merit = np.zeros(idx.size)
        n_start = now.n
        n_end = n_start.copy()
        todo = np.arange(idx.size)
        for _ in range(cfg.mode_iterations):
            if todo.size == 0:
                break
            # (The first round solves every row: no copy of the step's data for that.)
            sub = st if todo.size == idx.size else st._subset(todo)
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
        if early is not None:
            # No finger in contact: no force, so the part's velocity is zero. Where Newton's
            # method stalled on the kink of D at zero velocity at the shortest step (which
            # would be taken all the same), take that exact solution instead.
            loose = np.all(md == _OFF, axis=1) & (merit > FAILED_MERIT) & \
                (hh <= h_min[idx] * 1.0001)
            if loose.any():
                xx[loose] = 0.0
                xx[loose, :3] = (st.cb / st.ca)[loose, None] * dprev[loose]
                merit[loose] = 0.0
        q = xx[:, :3]
        dth = q[:, 2] / b.size[idx]
        # The turn of a contact normal (large only at a rounded vertex) counts like a turn of
        # the part.
        cross = n_start[..., 0] * n_end[..., 1] - n_start[..., 1] * n_end[..., 0]
        dot = np.sum(n_start * n_end, axis=-1)
        was_on = (mode[idx] != _OFF) & (md != _OFF)
        swing = np.where(was_on, np.abs(np.arctan2(cross, dot)), 0.0).max(axis=1)
        turn = np.maximum(np.abs(dth), swing)
        lim = cfg.max_rotation_step
        # Steps that turn too far, or whose equilibrium was not found, are repeated shorter.
        failed = merit > FAILED_MERIT
        reject = ((turn > 2 * lim) | failed) & (hh > h_min[idx] * 1.0001)
        ok = ~reject
        acc = idx[ok]
        th_before = th[acc]
        c[acc] += q[ok, :2]
        th[acc] += dth[ok]
        travel[acc] += hh[ok]
        smooth[acc] = np.all(mode[acc] == md[ok], axis=1)
        mode[acc] = md[ok]
        sigma[acc] = sg[ok]
        xs = xx[ok].copy()
        xs[:, :3] /= hh[ok, None]
        x_prev[acc] = x[acc]
        x[acc] = xs
        h_prev[acc] = h_last[acc]
        h_last[acc] = hh[ok]
        ratio = turn / lim
        with np.errstate(divide="ignore"):
            factor = np.where(ratio > 0, 0.8 / ratio, cfg.growth)
        # Error control: the turning rate may change by at most ``rate_change`` between
        # steps (relative, per step: k h for an exponential approach e^(−k s)), which bounds
        # the lag of the first-order step in the approach to rest. (x[:, 2] is L dθ/ds.)
        r_new = np.zeros(idx.size)
        r_old = np.zeros(idx.size)
        r_new[ok] = x[acc, 2]
        r_old[ok] = x_prev[acc, 2]
        hp = np.zeros(idx.size)
        hp[ok] = h_prev[acc]
        both = ok & (hp > 0)
        both[ok] &= smooth[acc]
        with np.errstate(divide="ignore", invalid="ignore"):
            # Rates below the settle tolerance per part size no longer matter.
            floor = 0.1 * cfg.settle_tolerance
            rel = np.where(both, np.abs(r_new - r_old) / np.maximum(np.abs(r_new), floor)
                           * 2.0 * hh / (hh + hp), 0.0)
            f_err = np.where(rel > 0, 0.9 * cfg.rate_change / rel, cfg.growth)
        factor = np.minimum(factor, f_err)
        factor = np.where(failed, 0.25, np.clip(factor, 0.1, cfg.growth))
        h[idx] = np.clip(hh * factor, h_min[idx], h_max[idx])
        retry[idx] = reject
        # Record the accepted steps.
        if acc.size:
            steps[acc] += 1
            rec.append(acc, travel, th, c, mode)
        if early is not None and acc.size:
            code = early.update(acc, c[acc], th_before, th[acc], travel[acc], hh[ok],
                                mode[acc], n_end[ok])
            stop = acc[code > 0]
            stopped[stop] = code[code > 0]
        active = np.flatnonzero((travel < b.dist - tiny) & (stopped == 0))
    if early is not None:
        # Carry the stopped pushes on to the push distance: a settled part moves with the
        # tool, an escaped one stays; the records end with that pose.
        done = np.flatnonzero((stopped == 1) | (stopped == 2))
        if done.size:
            rest = b.dist[done] - travel[done]
            moved = np.where(stopped[done] == 1, rest, 0.0)
            c[done] += moved[:, None] * b.u[done]
            travel[done] = b.dist[done]
            rec.append(done, travel, th, c, mode)
    out = _finish(b, cfg, c, th, travel, rec.count, rec.s, rec.th, rec.c, rec.mode, steps)
    out.stopped = stopped
    return out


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
    window = np.where(b.freq > 0, b.speed / np.maximum(b.freq, 1e-300), 0.0)
    settle = _settle(rec_s, rec_th, count, b.size, window, cfg.settle_tolerance)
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


def _window_integral(ss: FloatArray, tv: FloatArray, cum: FloatArray, at: FloatArray,
                     ) -> FloatArray:
    """∫ θ ds from the first sample to ``at`` (m, k), trapezoids on the samples (m, n).

    Each row of ``ss`` is non-decreasing (the travel), so the sample at or before each
    ``at`` is found by bisection, row by row (memory O(m k), not O(m k n)).
    """
    m, n = ss.shape
    r = np.arange(m)[:, None]
    j = np.empty(at.shape, dtype=np.intp)
    for i in range(m):
        j[i] = np.searchsorted(ss[i], at[i], side="right") - 1
    j = np.clip(j, 0, n - 2)
    s0, s1 = ss[r, j], ss[r, j + 1]
    t0, t1 = tv[r, j], tv[r, j + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(s1 > s0, np.clip((at - s0) / (s1 - s0), 0.0, 1.0), 0.0)
    ta = t0 + f * (t1 - t0)
    return np.asarray(cum[r, j] + 0.5 * (t0 + ta) * (at - s0) * (at > s0))


def _settle(rec_s: FloatArray, rec_th: FloatArray, count: np.ndarray, size: FloatArray,
            window: FloatArray, tol: float) -> FloatArray:
    """The settle distance of each push (NaN if it had not settled), from the records.

    θ_end is the last orientation. The part has settled if it turns at less than ``tol``
    per part size L of travel at the end (over the last step), and the settle distance is
    the travel after which |θ − θ_end| stays within ``tol`` (interpolated linearly within
    the step where it last left that band). With wiggling, θ is first averaged over the
    last ``window`` of travel (one period) at every sample, so that the oscillation about
    the mean does not count as turning, and the end rate is taken over the last five
    periods (at most L).
    """
    m, n = rec_s.shape
    idx = np.arange(m)
    valid = np.arange(n)[None, :] < count[:, None]
    last = count - 1
    s_end = rec_s[idx, last]
    th_last = rec_th[idx, last]
    ss = np.where(valid, rec_s, s_end[:, None])
    tv = np.where(valid, rec_th, th_last[:, None])
    seg = 0.5 * (tv[:, 1:] + tv[:, :-1]) * np.diff(ss, axis=1)
    cum = np.concatenate([np.zeros((m, 1)), np.cumsum(seg, axis=1)], axis=1)
    wig = window > 0
    w = window[:, None]
    theta = rec_th.copy()
    if wig.any():
        r = np.flatnonzero(wig)
        lo = np.maximum(ss[r] - w[r], 0.0)
        span = ss[r] - lo
        integ = _window_integral(ss[r], tv[r], cum[r], ss[r]) - \
            _window_integral(ss[r], tv[r], cum[r], lo)
        with np.errstate(divide="ignore", invalid="ignore"):
            avg = np.where(span > 0, integ / span, tv[r])
        theta[r] = np.where(ss[r] >= w[r], avg, rec_th[r])
    th_end = np.where(wig, theta[idx, last], th_last)
    # Still turning: more than ``tol`` per L of travel, over the last step, or with
    # wiggling over the last five periods (at most L) of the period-averaged orientation.
    base = np.where(wig, np.minimum(5.0 * window, size), 0.0)
    s_q = np.where(wig, np.maximum(s_end - base, 0.0), rec_s[idx, np.maximum(last - 1, 0)])
    j = np.clip(np.sum(ss <= s_q[:, None], axis=1) - 1, 0, n - 2)
    s0, s1 = ss[idx, j], ss[idx, j + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(s1 > s0, np.clip((s_q - s0) / (s1 - s0), 0.0, 1.0), 0.0)
        th_q = theta[idx, j] + f * (theta[idx, j + 1] - theta[idx, j])
        rate = np.where(s_end > s_q, np.abs(th_end - th_q) / (s_end - s_q), 0.0)
    rotating = rate * size > tol
    dev = np.where(valid, np.abs(theta - th_end[:, None]), 0.0)
    out = dev > tol
    lastout = np.where(out.any(axis=1), n - 1 - np.argmax(out[:, ::-1], axis=1), -1)
    j = np.clip(lastout, 0, n - 2)
    s0, s1 = rec_s[idx, j], rec_s[idx, np.minimum(j + 1, n - 1)]
    d0, d1 = dev[idx, j], dev[idx, np.minimum(j + 1, n - 1)]
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.clip((d0 - tol) / (d0 - d1), 0.0, 1.0)
    settle = np.where(lastout >= 0, s0 + np.nan_to_num(frac) * (s1 - s0), 0.0)
    return np.asarray(np.where(rotating | (lastout >= last), np.nan, settle))


def _mode_label(code: np.ndarray) -> str:
    return f"N:{CONTACT_MODES[int(code[0])]},M:{CONTACT_MODES[int(code[1])]}"


def simulate_pushes(scenes: Sequence[PushScene], settings: SimSettings | None = None, *,
                    record: bool = True, stop_early: bool = False) -> list[PushOutcome]:
    """Simulate several pushes at once (vectorised over the pushes) and return outcomes.

    Parameters
    ----------
    scenes : sequence of PushScene
    settings : SimSettings, optional
    record : bool
        Keep the trajectory (travel, poses, contact modes) in each outcome.
    stop_early : bool
        Stop each push once its outcome is decided (see :func:`simulate_batch`).

    Returns
    -------
    list of PushOutcome
        ``engine`` is ``"quasistatic"``.
    """
    cfg = settings or SimSettings()
    out = simulate_batch(scenes, cfg, record=record, stop_early=stop_early)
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


def initial_gaps(scenes: Sequence[PushScene], settings: SimSettings | None = None,
                 ) -> FloatArray:
    """The gap between each finger (N, M) and the part at the start, shape (M, 2).

    A negative gap means that the finger starts inside the part: such a start cannot occur
    and the push is not simulated meaningfully.
    """
    cfg = settings or SimSettings()
    b = _Batch(scenes, cfg)
    idx = np.arange(b.m)
    return _contacts(b, idx, b.c0, b.theta0, np.zeros(b.m)).gap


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
