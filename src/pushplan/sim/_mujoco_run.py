"""Running a compiled MuJoCo push: the driven tool, the support friction of the planar
model, the outcome, and many pushes over the cores (:mod:`pushplan.sim.mujoco`)."""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ..errors import InputError
from ..geometry import FloatArray, Pose, wrap_angle
from ..polygon import counter_clockwise, edge_distances, signed_area
from ._mujoco_model import (
    GRAVITY,
    MujocoPush,
    MujocoSettings,
    _drive_tool,
    _mujoco,
    build_push,
)
from .scene import PushOutcome, PushScene

__all__ = [
    "run_push",
    "simulate",
    "default_workers",
    "run_pushes",
]

def _finger_vertical_forces(push: MujocoPush, com_b: FloatArray, buf: FloatArray
                            ) -> tuple[float, FloatArray]:
    """The fingers' total vertical force on the part and its first moment about the CoM.

    The moment ``Σ F_z,c (p_c − T)`` is returned in the body frame.
    """
    mj = _mujoco()
    d = push.data
    k = push.part_qpos
    x, y, th = float(d.qpos[k]), float(d.qpos[k + 1]), float(d.qpos[k + 2])
    c, s = math.cos(th), math.sin(th)
    fz = mx = my = 0.0
    fing = push.finger_geoms
    for i in range(d.ncon):
        con = d.contact[i]
        g1, g2 = int(con.geom1), int(con.geom2)
        # The contact frame's normal points from geom1 to geom2; mj_contactForce gives the
        # force that geom1 exerts on geom2 in that frame.
        if g1 in fing and g2 in push.part_geoms:
            sign = 1.0
        elif g2 in fing and g1 in push.part_geoms:
            sign = -1.0
        else:
            continue
        mj.mj_contactForce(push.model, d, i, buf)
        frame = np.asarray(con.frame).reshape(3, 3)
        fzi = sign * float(frame[:, 2] @ buf[:3])
        px, py = con.pos[0] - x, con.pos[1] - y
        bx, by = c * px + s * py - com_b[0], -s * px + c * py - com_b[1]
        fz += fzi
        mx += fzi * bx
        my += fzi * by
    return fz, np.array([mx, my])


class _SupportFriction:
    """Coulomb support friction at the support points of the ``planar`` model (conditions 2–4).

    Each point i, at r_i in the body frame, carries the load N_i and feels the force
    ``-c_i v_i`` with ``c_i = μ_s N_i / sqrt(|v_i|² + ε²)``: Coulomb's law, smoothed below
    the speed ε. The coefficients c_i are taken from the velocity at the start of the step
    and the force at the end of it, so the step is implicit (stable for any time step, and
    ε can be tiny): the force is the damping ``-D q̇`` with the 3×3 matrix
    ``D = Σ c_i J_iᵀ J_i`` (J_i maps (ẋ, ẏ, ω) to the point's velocity), which MuJoCo's
    implicit integrator takes as the damping of three fixed tendons, from the factorisation
    ``D = a l₁l₁ᵀ + a l₂l₂ᵀ + d₃ l₃l₃ᵀ``, ``l₁ = (1, 0, b/a)``, ``l₂ = (0, 1, c/a)``,
    ``l₃ = (0, 0, 1)``, with ``a = Σc_i``, ``b = −Σc_i ρ_iy``, ``c = Σc_i ρ_ix``,
    ``d₃ = Σc_i|ρ_i|² − (b² + c²)/a`` (ρ_i = R r_i, the point relative to the hinge).
    In the body frame, with u = Rᵀv, ``|v_i|² = |u|² + 2ω(u_y r_ix − u_x r_iy) + ω²|r_i|²``
    and all the sums are products with the fixed rows (1, r_ix, r_iy, |r_i|²), so a step
    costs a handful of vector operations however many points there are.

    Vertical finger forces F_z (wiggling, §II-C) change the loads: as for a rigid plate on a
    compliant floor, the change is linear over the points, ΔN_i = w_i (a + b·(r_i − T)),
    with a and b such that forces and moments about the horizontal axes balance.
    """

    def __init__(self, push: MujocoPush) -> None:
        self.mu = push.scene.mu_support
        self.eps2 = (push.settings.friction_smoothing * push.speed) ** 2
        r = push.support_xy
        self.rx = r[:, 0].copy()
        self.ry = r[:, 1].copy()
        self.w = push.support_w
        self.weight = push.mass * GRAVITY
        self.mu_load = self.mu * self.w * self.weight
        self.sums = np.vstack([np.ones(len(r)), self.rx, self.ry, self.rx ** 2 + self.ry ** 2])
        self.com = np.asarray(push.scene.com, dtype=float) * push.scale
        self.rel = r - self.com
        smat = (self.w[:, None] * self.rel).T @ self.rel
        self.smat_inv = np.linalg.pinv(smat)
        m = push.model
        self.tendons = push.friction_tendons
        self.coef_x = int(m.tendon_adr[self.tendons[0]]) + 1
        self.coef_y = int(m.tendon_adr[self.tendons[1]]) + 1

    def loads(self, fz: float, moment_b: FloatArray) -> FloatArray:
        """μ_s N_i with the finger forces' total F_z and first moment about T (body frame)."""
        b = -self.smat_inv @ moment_b
        return np.asarray(self.mu * np.maximum(self.w * (self.weight - fz + self.rel @ b), 0.0))

    def damping(self, th: float, vx: float, vy: float, w: float,
                mu_load: FloatArray) -> tuple[float, float, float, float]:
        """``(a, b/a, c/a, d₃)`` of the damping matrix D at this velocity (see the class)."""
        c, s = math.cos(th), math.sin(th)
        u0 = c * vx + s * vy
        u1 = -s * vx + c * vy
        # |v_i|² = |u|² + 2ω(u1 r_ix − u0 r_iy) + ω²|r_i|²: one product with the sums' rows.
        quad = np.array([u0 * u0 + u1 * u1 + self.eps2, 2 * w * u1, -2 * w * u0, w * w])
        # (≥ ε² up to rounding, which ε² = 10⁻⁶ of the push speed squared dwarfs)
        coef = mu_load / np.sqrt(quad @ self.sums)
        g0, g1, g2, g3 = (self.sums @ coef).tolist()
        if g0 <= 0:
            return 0.0, 0.0, 0.0, 0.0
        sx = c * g1 - s * g2  # Σ c_i ρ_ix
        sy = s * g1 + c * g2  # Σ c_i ρ_iy
        d3 = max(g3 - (sx * sx + sy * sy) / g0, 0.0)
        return g0, -sy / g0, sx / g0, d3

    def apply(self, model: Any, th: float, vx: float, vy: float, w: float,
              mu_load: FloatArray) -> None:
        """Set the three tendons' coefficients and damping for the coming step."""
        a, bx, cy, d3 = self.damping(th, vx, vy, w, mu_load)
        model.wrap_prm[self.coef_x] = bx
        model.wrap_prm[self.coef_y] = cy
        td = model.tendon_damping
        td[self.tendons[0]] = a
        td[self.tendons[1]] = a
        td[self.tendons[2]] = d3


def run_push(scene: PushScene, settings: MujocoSettings | None = None) -> PushOutcome:
    """Simulate one push in MuJoCo.

    Parameters
    ----------
    scene : PushScene
        The part, the fingers, the tool's start and path, the frictions, the support
        pressure and the wiggle.
    settings : MujocoSettings, optional
        The support model and the solver settings; the defaults are those documented in
        ``docs/mujoco.md``.

    Returns
    -------
    PushOutcome
        ``engine="mujoco"``; the final pose of the part's body frame, success (both fingers
        on the two facets of one corner at the end), the settle distance, the trajectory and
        the contact modes.
    """
    return simulate(build_push(scene, settings))


def simulate(push: MujocoPush, observer: Callable[[MujocoPush, float], None] | None = None,
             every: int = 1) -> PushOutcome:
    """Run a compiled push to its end; ``observer(push, t)`` is called every ``every`` steps.

    The tool's joints are set to the prescribed path (position and velocity) before each
    step; in the ``planar`` model the support friction's damping is set from the current
    velocity (:class:`_SupportFriction`) and, with wiggling, the support loads from the
    fingers' vertical forces of the last step.
    """
    mj = _mujoco()
    st = push.settings
    scene = push.scene
    m, d = push.model, push.data
    dt = float(m.opt.timestep)
    nsteps = int(math.ceil(push.duration / dt - 1e-9))
    sample_every = max(1, nsteps // (st.samples - 1))
    planar = st.support == "planar"
    k, v = push.part_qpos, push.part_dof
    qpos, qvel = d.qpos, d.qvel
    fric = _SupportFriction(push) if planar else None
    shift = planar and push.wiggle_amplitude > 0 and scene.mu_contact > 0
    mu_load = fric.mu_load if fric is not None else np.zeros(0)
    buf = np.zeros(6)
    travel: list[float] = []
    poses: list[tuple[float, float, float]] = []
    modes: list[str] = []
    theta = np.empty(nsteps + 1)
    for step in range(nsteps + 1):
        t = step * dt
        theta[step] = qpos[k + 2] if planar else push.part_pose().theta
        if step % sample_every == 0 or step == nsteps:
            p = push.part_pose()
            travel.append(min(push.speed * t / push.scale, scene.push_distance))
            poses.append((p.x, p.y, p.theta))
            modes.append(_contact_modes(push))
        if observer is not None and step % every == 0:
            observer(push, t)
        if step == nsteps:
            break
        _drive_tool(push, t)
        if fric is not None:
            fric.apply(m, qpos[k + 2], qvel[v], qvel[v + 1], qvel[v + 2], mu_load)
        mj.mj_step(m, d)
        if shift and fric is not None:
            fz, moment = _finger_vertical_forces(push, fric.com, buf)
            mu_load = fric.loads(fz, moment)
    return _outcome(push, theta, dt, travel, poses, modes)


def _contact_modes(push: MujocoPush) -> str:
    d = push.data
    state = {push.finger_geoms[0]: "none", push.finger_geoms[1]: "none"}
    planar = push.settings.support == "planar"
    k, v = push.part_qpos, push.part_dof
    x, y = d.qpos[k], d.qpos[k + 1]
    if planar:
        vx, vy, w = d.qvel[v], d.qvel[v + 1], d.qvel[v + 2]
    else:
        vx, vy, w = d.qvel[v], d.qvel[v + 1], d.qvel[v + 5]
    psi = push.scene.push_direction
    fvx, fvy = push.speed * math.cos(psi), push.speed * math.sin(psi)
    for i in range(d.ncon):
        c = d.contact[i]
        g1, g2 = int(c.geom1), int(c.geom2)
        f = g1 if g1 in state else g2 if g2 in state else None
        other = g2 if f == g1 else g1
        if f is None or other not in push.part_geoms:
            continue
        n = np.asarray(c.frame[:3])
        t = np.array([-n[1], n[0]])
        nt = math.hypot(*t)
        if nt < 1e-9:
            continue
        t /= nt
        px, py = c.pos[0] - x, c.pos[1] - y
        rel = np.array([vx - w * py - fvx, vy + w * px - fvy])
        slip = abs(float(rel @ t))
        mode = "slide" if slip > 0.01 * push.speed else "stick"
        if state[f] != "slide":
            state[f] = mode
    return f"N:{state[push.finger_geoms[0]]},M:{state[push.finger_geoms[1]]}"


def _success(push: MujocoPush, final: Pose, travel: float) -> bool:
    """Both fingers touch the two facets of one convex corner: N the one before it, M after.

    A finger touches the facet nearest to its centre when that distance is at most its
    radius plus 1 % of the part's size (the contacts' small penetration and separation).
    Where the scene names its pushed corner (a ``corner_index`` into its outline), only that
    corner counts.
    """
    sc = push.scene
    outline = counter_clockwise(sc.outline)
    flipped = float(signed_area(sc.outline)) < 0
    size = push.settings.size / push.scale
    radius = push.finger_radius / push.scale
    tol = radius + 0.01 * size
    local = final.inverse_apply(sc.fingers_world(travel))
    edges = []
    for p in local:
        dist = edge_distances(p, outline)
        j = int(np.argmin(dist))
        if dist[j] > tol:
            return False
        edges.append(j)
    en, em = edges
    n = len(outline)
    # Edge k runs from vertex k to k+1; at vertex k, M's facet is edge k and N's edge k-1.
    if (en + 1) % n != em:
        return False
    named = getattr(sc, "corner_index", None)
    if named is None:
        return True
    k = n - 1 - int(named) if flipped else int(named)
    return em == k


def _settle_distance(push: MujocoPush, theta: FloatArray, dt: float) -> float:
    """Travel after which the part's orientation stays within the tolerance of its end.

    ``theta`` has one value per step. With wiggling, the orientation is first averaged over
    one wiggle period (the CW–CCW rocking of §II-C is not a rotation towards rest). NaN if
    the part was still turning in the last 5 % of the push.
    """
    th = np.unwrap(theta)
    if push.wiggle_frequency > 0:
        n = max(1, int(round(1.0 / (push.wiggle_frequency * dt))))
        if len(th) > n:
            c = np.cumsum(np.concatenate([[0.0], th]))
            th = (c[n:] - c[:-n]) / n
            offset = n - 1
        else:
            offset = 0
    else:
        offset = 0
    off = np.abs(th - th[-1]) > push.settings.settle_tolerance
    if not off.any():
        return 0.0
    last = int(np.flatnonzero(off)[-1]) + 1 + offset
    travel = min(push.speed * last * dt / push.scale, push.scene.push_distance)
    if travel > 0.95 * push.scene.push_distance:
        return math.nan
    return travel


def _outcome(push: MujocoPush, theta: FloatArray, dt: float, travel: list[float],
             poses: list[tuple[float, float, float]], modes: list[str]) -> PushOutcome:
    st = push.settings
    final = push.part_pose()
    final = Pose(final.x, final.y, float(wrap_angle(final.theta)))
    return PushOutcome(
        engine="mujoco", final_pose=final, success=_success(push, final, travel[-1]),
        settle_distance=_settle_distance(push, theta, dt), settle_tolerance=st.settle_tolerance,
        travel=tuple(travel), poses=tuple(poses), contact_modes=tuple(modes),
    )


def _run_one(args: tuple[PushScene, MujocoSettings | None]) -> PushOutcome:
    return run_push(args[0], args[1])


def default_workers() -> int:
    """The number of cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def run_pushes(scenes: Sequence[PushScene],
               settings: MujocoSettings | Sequence[MujocoSettings] | None = None, *,
               workers: int | None = None, progress: bool | None = None,
               desc: str = "mujoco") -> list[PushOutcome]:
    """Simulate many pushes in MuJoCo, in parallel over the cores.

    Parameters
    ----------
    scenes : sequence of PushScene
    settings : MujocoSettings or sequence of MujocoSettings, optional
        The same settings for every push, or one per scene.
    workers : int, optional
        Worker processes; None uses every core this process may run on, 1 runs in this
        process.
    progress : bool, optional
        Draw a progress bar on stderr; None draws it only when stderr is a terminal.

    Returns
    -------
    list of PushOutcome
        In the order of ``scenes``.
    """
    from ..progress import progress as bar

    _mujoco()
    if settings is None or isinstance(settings, MujocoSettings):
        per: list[MujocoSettings | None] = [settings] * len(scenes)
    else:
        per = list(settings)
        if len(per) != len(scenes):
            raise InputError("settings", f"{len(per)} settings",
                             f"one MujocoSettings or one per scene ({len(scenes)})")
    items = list(zip(scenes, per, strict=True))
    n = default_workers() if workers is None else int(workers)
    if n < 1:
        raise InputError("workers", workers, "an integer >= 1")
    n = min(n, max(1, len(items)))
    if n == 1:
        return [run_push(sc, st) for sc, st in bar(items, len(items), progress, desc=desc)]
    from ._pool import process_pool

    with process_pool(n) as pool:
        return list(bar(pool.imap(_run_one, items, chunksize=1), len(items), progress,
                        desc=desc))
