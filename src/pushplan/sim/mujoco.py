"""MuJoCo as the independent physics engine for a push (the ``sim`` extra).

:func:`run_push` builds a MuJoCo model from a :class:`~pushplan.sim.scene.PushScene`, drives
the two fingers along the tool's straight path, and returns a
:class:`~pushplan.sim.scene.PushOutcome` with ``engine="mujoco"``.

The model (``docs/mujoco.md`` gives the derivations and the measurements behind every
choice):

* The part is a thin prism over its outline, cut into convex pieces for a non-convex outline
  (:func:`pushplan.polygon.convex_pieces`). Its mass is a light uniform body plus a heavy
  insert (like the paper's 50 g weight, §III) placed so that the body's centre of mass is
  the scene's; :func:`check_com` compares MuJoCo's own CoM with the scene's.
* The support, two models (``MujocoSettings.support``):

  - ``"planar"`` (default): the part is held in the plane by slide x, slide y and hinge z
    joints, and the support's Coulomb friction μ_s (conditions 2–4 of §II) is applied at the
    support points of the scene's :class:`~pushplan.sim.scene.SupportPressure`, each loaded
    with its share of the weight. Vertical finger forces (wiggling, §II-C) shift that load
    as a rigid plate on a compliant floor would.
  - ``"free"``: a free body standing on small spheres at the support points, on a floor with
    MuJoCo contacts; the load on each point is whatever the soft contacts make of it.

* The fingers are vertical cylinders that never reach the floor, on a heavy tool body with a
  slide joint along the push direction y_G and a vertical slide joint. Both joints are driven
  kinematically: before each step their position *and velocity* are set to the prescribed
  path, so the contact solver sees the fingers' real velocity (friction opposes the relative
  velocity, vertical wiggling included, Fig. 12), which a mocap body would hide.

The module imports ``mujoco`` only when it is used; ``import pushplan`` never does.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError, MissingExtraError, PushplanError
from ..geometry import FloatArray, Pose, check_finite, wrap_angle
from ..polygon import (
    centroid,
    convex_pieces,
    counter_clockwise,
    edge_distances,
    grid_points,
    point_in_polygon,
    signed_area,
)
from .scene import PushOutcome, PushScene, SupportPressure

__all__ = [
    "MujocoSettings",
    "MujocoPush",
    "build_push",
    "check_com",
    "run_push",
    "simulate",
    "run_pushes",
    "default_workers",
    "support_pressure",
    "ComMismatchError",
    "RenderUnavailableError",
    "render_push",
]

#: Standard gravity, m/s².
GRAVITY = 9.81


def _mujoco() -> Any:
    """The ``mujoco`` module, or :class:`MissingExtraError` naming the ``sim`` extra."""
    if "mujoco" not in sys.modules and sys.platform.startswith("linux") and \
            "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
        # MuJoCo picks its OpenGL platform at import: headless EGL where there is no screen.
        os.environ["MUJOCO_GL"] = "egl"
    try:
        import mujoco
    except ImportError:
        raise MissingExtraError("sim", "mujoco") from None
    return mujoco


class ComMismatchError(PushplanError, AssertionError):
    """MuJoCo's centre of mass of the part differs from the scene's."""


class RenderUnavailableError(PushplanError, RuntimeError):
    """No OpenGL context for offscreen rendering could be made on this machine."""


@dataclass(frozen=True)
class MujocoSettings:
    """How MuJoCo simulates a push (``docs/mujoco.md`` gives the reason for each default).

    Attributes
    ----------
    support : {"planar", "free"}
        The support model (see the module docstring).
    size : float
        The part's largest extent in MuJoCo, metres; sets the length scale (quasi-static
        pushing is scale-free in length, MuJoCo's contact parameters are not).
    speed : float or None
        Push speed in the part's length unit per second; None takes the scene's. A wiggle's
        frequency is scaled by the same factor, so the finger path stays the same.
    timestep : float or None
        MuJoCo time step (s); None takes the contact time constant / 2.5 (``planar``) or / 4
        (``free``), and at most 1/100 of a wiggle period.
    contact_timeconst, contact_dampratio : float
        ``solref`` of every contact (s, —): stiff, critically damped.
    solimp : tuple of float
        ``solimp`` of every contact.
    impratio : float
        Ratio of frictional to normal constraint impedance (harder friction).
    cone : {"elliptic", "pyramidal"}
        MuJoCo's friction cone; elliptic is the true Coulomb cone (the vertical and the
        horizontal friction at a finger share one bound, which wiggling relies on).
    noslip_iterations : int
        Iterations of MuJoCo's no-slip post-solver, which removes the creep that soft
        friction constraints allow where static friction must hold.
    friction_smoothing : float
        ``planar`` only: the support friction is Coulomb's ``μ N v/|v|`` smoothed below
        ``friction_smoothing × push speed``.
    support_points : int
        Roughly how many support points sample the outline when the scene has no pressure.
    samples : int
        How many samples of the trajectory are recorded.
    settle_tolerance : float
        Radians; see :attr:`PushOutcome.settle_distance`.
    """

    support: str = "planar"
    size: float = 0.1
    speed: float | None = None
    timestep: float | None = None
    contact_timeconst: float = 0.004
    contact_dampratio: float = 1.0
    solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)
    impratio: float = 10.0
    cone: str = "elliptic"
    noslip_iterations: int = 10
    friction_smoothing: float = 1e-3
    support_points: int = 60
    samples: int = 300
    settle_tolerance: float = math.radians(0.1)

    def __post_init__(self) -> None:
        if self.support not in ("planar", "free"):
            raise InputError("support", self.support, "'planar' or 'free'")
        if self.cone not in ("elliptic", "pyramidal"):
            raise InputError("cone", self.cone, "'elliptic' or 'pyramidal'")
        for name in ("size", "contact_timeconst", "contact_dampratio", "impratio",
                     "friction_smoothing", "settle_tolerance"):
            if not check_finite(name, getattr(self, name)) > 0:
                raise InputError(name, getattr(self, name), "a number > 0")
        for name in ("speed", "timestep"):
            v = getattr(self, name)
            if v is not None and not check_finite(name, v) > 0:
                raise InputError(name, v, "a number > 0 or None")
        if int(self.noslip_iterations) < 0:
            raise InputError("noslip_iterations", self.noslip_iterations, "an integer >= 0")
        if int(self.support_points) < 3:
            raise InputError("support_points", self.support_points, "an integer >= 3")
        if int(self.samples) < 2:
            raise InputError("samples", self.samples, "an integer >= 2")


# --------------------------------------------------------------------------- support


def _grid_points(outline: FloatArray, count: int) -> FloatArray:
    """About ``count`` points on a square grid inside the outline."""
    area = float(signed_area(outline))
    h = math.sqrt(area / count)
    for _ in range(20):
        pts = grid_points(outline, h)
        if len(pts) >= count:
            return pts
        h *= 0.85
    return pts


def _centred_weights(points: FloatArray, target: FloatArray) -> FloatArray:
    """Weights ≥ 0 closest to uniform whose centroid is ``target`` (active-set least squares).

    Without the sign constraint the answer is a linear pressure, that of a rigid plate on a
    uniformly compliant floor; points whose weight would go negative are lifted off.
    """
    n = len(points)
    active = np.ones(n, dtype=bool)
    w = np.zeros(n)
    for _ in range(n):
        p = points[active]
        u = np.full(len(p), 1.0 / n)
        # minimise |w - u|^2 subject to A w = b (A: ones and coordinates).
        a = np.vstack([np.ones(len(p)), p.T])
        b = np.array([1.0, target[0], target[1]])
        lam = np.linalg.lstsq(a @ a.T, b - a @ u, rcond=None)[0]
        wa = u + a.T @ lam
        if np.all(wa >= -1e-15):
            w[:] = 0.0
            w[active] = np.maximum(wa, 0.0)
            return np.asarray(w / w.sum(), dtype=float)
        idx = np.flatnonzero(active)
        active[idx[np.argmin(wa)]] = False
        if active.sum() < 3:
            break
    raise InputError("com", tuple(target), "a centre of mass inside the support")


def support_pressure(scene: PushScene, *, points: int = 60) -> SupportPressure:
    """The support pressure that MuJoCo uses for ``scene``.

    The scene's own :class:`SupportPressure` if it has one; otherwise about ``points`` grid
    points over the outline, loaded uniformly but tilted linearly so that the centre of
    pressure is the centre of mass (conditions 3–4 of §II: a rigid part on a uniformly
    compliant floor; a uniform load whose centroid is not the CoM cannot balance the weight).
    """
    if scene.pressure is not None:
        return scene.pressure
    outline = counter_clockwise(scene.outline)
    pts = _grid_points(outline, points)
    w = _centred_weights(pts, np.asarray(scene.com, dtype=float))
    keep = w > 0
    wk = w[keep] / w[keep].sum()
    return SupportPressure(tuple(map(tuple, pts[keep].tolist())), tuple(wk.tolist()),
                           kind="uniform-tilted")


# --------------------------------------------------------------------------- model


@dataclass
class MujocoPush:
    """A compiled MuJoCo model of one push and what is needed to drive it.

    ``model`` and ``data`` are MuJoCo's ``MjModel`` and ``MjData``; lengths here are metres
    (``scale`` metres per part unit), times seconds. ``pressure`` is the support pressure in
    use (:func:`support_pressure`), ``support_xy`` its points in the body frame (m) and
    ``support_w`` their weights; the ``*_qpos``/``*_dof`` fields index the part's and the
    tool's joints in ``data.qpos``/``data.qvel``.
    """

    scene: PushScene
    settings: MujocoSettings
    model: Any
    data: Any
    scale: float  # metres per part unit
    speed: float  # m/s
    duration: float  # s
    thickness: float  # m
    wiggle_amplitude: float  # m
    wiggle_frequency: float  # Hz
    pressure: SupportPressure
    part_body: int
    tool_qpos: int
    tool_dof: int
    part_qpos: int
    part_dof: int
    finger_geoms: tuple[int, int]
    part_geoms: frozenset[int]
    finger_radius: float = 0.0  # m
    support_xy: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))  # m, body frame
    support_w: FloatArray = field(default_factory=lambda: np.zeros(0))
    mass: float = 0.0
    friction_tendons: tuple[int, ...] = ()

    def tool_state(self, t: float) -> tuple[float, float, float, float]:
        """Prescribed (travel, lift, travel rate, lift rate) of the tool at time t (m, m/s)."""
        s = self.speed * t
        if self.wiggle_amplitude > 0:
            w = 2 * math.pi * self.wiggle_frequency
            z = self.wiggle_amplitude * math.sin(w * t)
            dz = self.wiggle_amplitude * w * math.cos(w * t)
        else:
            z = dz = 0.0
        return s, z, self.speed, dz

    def part_pose(self) -> Pose:
        """The pose of the part's body frame B in the world, in part units."""
        d, k = self.data, self.part_qpos
        if self.settings.support == "planar":
            x, y, th = d.qpos[k], d.qpos[k + 1], d.qpos[k + 2]
        else:
            x, y = d.qpos[k], d.qpos[k + 1]
            q = d.qpos[k + 3:k + 7]
            th = math.atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] ** 2 + q[3] ** 2))
        return Pose(float(x) / self.scale, float(y) / self.scale, float(th))


def _fmt(v: Any) -> str:
    return " ".join(f"{float(x):.10g}" for x in np.ravel(v))


def _prism_vertices(piece: FloatArray, z0: float, z1: float) -> FloatArray:
    n = len(piece)
    bottom = np.column_stack([piece, np.full(n, z0)])
    top = np.column_stack([piece, np.full(n, z1)])
    return np.vstack([bottom, top])


def _insert(outline: FloatArray, com: FloatArray) -> tuple[float, FloatArray]:
    """The insert's share of the mass and its position: the lightest insert inside the part."""
    mid = centroid(outline)
    for f in (0.25, 0.4, 0.5, 0.6, 0.75, 0.9, 0.95, 0.99):
        q = (com - (1 - f) * mid) / f
        if bool(point_in_polygon(q, outline)):
            return f, q
    return 0.99, (com - 0.01 * mid) / 0.99


def _check_scene(scene: PushScene) -> None:
    for name in ("push_distance", "speed", "mass"):
        v = check_finite(name, getattr(scene, name))
        if v <= 0:
            raise InputError(name, getattr(scene, name), "a number > 0")
    for name in ("mu_support", "mu_contact", "finger_radius"):
        v = check_finite(name, getattr(scene, name))
        if v < 0:
            raise InputError(name, getattr(scene, name), "a number >= 0")


def build_push(scene: PushScene, settings: MujocoSettings | None = None) -> MujocoPush:
    """Compile the MuJoCo model of ``scene``, with the part and the tool at their start.

    Raises
    ------
    InputError
        For a scene MuJoCo cannot push (a distance, speed or mass that is not positive, a
        negative friction or radius, an outline that is not a simple polygon).
    ComMismatchError
        If MuJoCo's centre of mass of the body is not the scene's (:func:`check_com`).
    """
    mj = _mujoco()
    _check_scene(scene)
    st = settings or MujocoSettings()
    outline = counter_clockwise(scene.outline)
    com = np.asarray(scene.com, dtype=float)
    extent = float(np.max(np.ptp(outline, axis=0)))
    scale = st.size / extent
    speed_units = st.speed if st.speed is not None else scene.speed
    speed = speed_units * scale
    time_factor = speed_units / scene.speed
    duration = scene.push_distance / speed_units
    radius = scene.finger_radius * scale
    if radius <= 0:
        # The paper's point fingers (condition 6): a thin cylinder.
        radius = 0.002 * st.size
    amp = scene.wiggle.amplitude * scale if scene.wiggle is not None else 0.0
    freq = scene.wiggle.frequency * time_factor if scene.wiggle is not None else 0.0
    thickness = max(0.1 * st.size, 2.5 * amp)
    mass = scene.mass
    pressure = support_pressure(scene, points=st.support_points)
    sup = np.asarray(pressure.points, dtype=float) * scale
    sup_w = np.asarray(pressure.weights, dtype=float)

    if st.timestep is not None:
        dt = st.timestep
    else:
        dt = st.contact_timeconst / (2.5 if st.support == "planar" else 4.0)
        if amp > 0:
            dt = min(dt, 1.0 / (freq * 100))
    pieces = convex_pieces(outline)
    f_ins, q_ins = _insert(outline, com)
    areas = [float(signed_area(pc)) for pc in pieces]
    total = sum(areas)
    body_mass = (1 - f_ins) * mass
    ins_mass = f_ins * mass

    solref = f"{st.contact_timeconst:.6g} {st.contact_dampratio:.6g}"
    solimp = _fmt(st.solimp)
    assets = []
    geoms = []
    for i, pc in enumerate(pieces):
        verts = _prism_vertices(pc * scale, 0.0, thickness)
        assets.append(f'<mesh name="piece{i}" vertex="{_fmt(verts)}"/>')
        geoms.append(
            f'<geom name="piece{i}" type="mesh" mesh="piece{i}" '
            f'mass="{body_mass * areas[i] / total:.10g}" rgba="0.85 0.6 0.3 0.8" contype="1" '
            f'conaffinity="2"/>')
    ins_r = 0.03 * st.size
    geoms.append(
        f'<geom name="insert" type="cylinder" size="{ins_r:.6g} {thickness / 2:.6g}" '
        f'pos="{_fmt(q_ins * scale)} {thickness / 2:.6g}" mass="{ins_mass:.10g}" '
        f'contype="0" conaffinity="0" group="1" rgba="0.3 0.3 0.35 1"/>')
    mu_c = scene.mu_contact
    p0 = scene.part_pose
    if st.support == "planar":
        joints = ('<joint name="px" type="slide" axis="1 0 0"/>'
                  '<joint name="py" type="slide" axis="0 1 0"/>'
                  '<joint name="pth" type="hinge" axis="0 0 1"/>')
        body_pos = "0 0 0"
        support_geoms = ""
        tendons = ('<tendon>'
                   '<fixed name="fric_x"><joint joint="px" coef="1"/><joint joint="pth" coef="0"/>'
                   '</fixed>'
                   '<fixed name="fric_y"><joint joint="py" coef="1"/><joint joint="pth" coef="0"/>'
                   '</fixed>'
                   '<fixed name="fric_th"><joint joint="pth" coef="1"/></fixed>'
                   '</tendon>')
    else:
        tendons = ""
        joints = '<freejoint name="pfree"/>'
        body_pos = "0 0 0"
        rs = 0.002 * st.size
        support_geoms = "".join(
            f'<geom type="sphere" size="{rs:.6g}" pos="{_fmt(p)} {-rs:.6g}" mass="0" '
            f'contype="4" conaffinity="0" friction="{scene.mu_support:.6g} 0.0 0.0" '
            f'condim="3" group="3"/>' for p in sup)
    g = scene.tool_start
    fingers = np.array([scene.finger_n, scene.finger_m], dtype=float) * scale
    f_bottom = thickness / 2
    f_half = 2.0 * thickness
    tool_mass = 1e4 * mass
    fcondim = "3" if mu_c > 0 else "1"
    finger_geoms = "".join(
        f'<geom name="finger_{nm}" type="cylinder" size="{radius:.6g} {f_half:.6g}" '
        f'pos="{_fmt(p)} {f_bottom + f_half:.6g}" mass="{tool_mass / 2:.6g}" '
        f'friction="{mu_c:.6g} 0 0" condim="{fcondim}" priority="1" contype="2" conaffinity="1" '
        f'rgba="0.2 0.4 0.8 1"/>'
        for nm, p in zip("nm", fingers, strict=True))
    tool_quat = f"{math.cos(g.theta / 2):.12g} 0 0 {math.sin(g.theta / 2):.12g}"
    xml = f"""
<mujoco model="pushplan">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{dt:.8g}" gravity="0 0 {-GRAVITY}" cone="{st.cone}" integrator="implicitfast"
          impratio="{st.impratio:.6g}" noslip_iterations="{int(st.noslip_iterations)}"
          iterations="100" tolerance="1e-10">
    <flag multiccd="enable"/>
  </option>
  <visual><global offwidth="1920" offheight="1440"/></visual>
  <default><geom solref="{solref}" solimp="{solimp}"/></default>
  <asset>{''.join(assets)}</asset>
  <worldbody>
    <light pos="0 0 1" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.01" rgba="0.92 0.92 0.9 1" contype="0"
          conaffinity="4" friction="{scene.mu_support:.6g} 0 0" condim="3"/>
    <body name="part" pos="{body_pos}">
      {joints}
      {''.join(geoms)}
      {support_geoms}
    </body>
    <body name="tool" pos="{g.x * scale:.10g} {g.y * scale:.10g} 0" quat="{tool_quat}"
          gravcomp="1">
      <joint name="push" type="slide" axis="0 1 0"/>
      <joint name="lift" type="slide" axis="0 0 1"/>
      {finger_geoms}
    </body>
  </worldbody>
  {tendons}
</mujoco>
"""
    model = mj.MjModel.from_xml_string(xml)
    data = mj.MjData(model)
    part_body = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, "part")
    tool_body = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, "tool")
    pj = model.body_jntadr[part_body]
    tj = model.body_jntadr[tool_body]
    push = MujocoPush(
        scene=scene, settings=st, model=model, data=data, scale=scale, speed=speed,
        duration=duration, thickness=thickness, wiggle_amplitude=amp, wiggle_frequency=freq,
        pressure=pressure, part_body=part_body, tool_qpos=int(model.jnt_qposadr[tj]),
        tool_dof=int(model.jnt_dofadr[tj]), part_qpos=int(model.jnt_qposadr[pj]),
        part_dof=int(model.jnt_dofadr[pj]),
        finger_geoms=(mj.mj_name2id(model, mj.mjtObj.mjOBJ_GEOM, "finger_n"),
                      mj.mj_name2id(model, mj.mjtObj.mjOBJ_GEOM, "finger_m")),
        part_geoms=frozenset(mj.mj_name2id(model, mj.mjtObj.mjOBJ_GEOM, f"piece{i}")
                             for i in range(len(pieces))),
        finger_radius=radius, support_xy=sup, support_w=sup_w, mass=mass,
        friction_tendons=tuple(mj.mj_name2id(model, mj.mjtObj.mjOBJ_TENDON, f"fric_{a}")
                               for a in ("x", "y", "th")) if st.support == "planar" else (),
    )
    k = push.part_qpos
    if st.support == "planar":
        data.qpos[k:k + 3] = (p0.x * scale, p0.y * scale, p0.theta)
    else:
        data.qpos[k:k + 3] = (p0.x * scale, p0.y * scale, 0.004 * st.size)
        data.qpos[k + 3:k + 7] = (math.cos(p0.theta / 2), 0, 0, math.sin(p0.theta / 2))
    _drive_tool(push, 0.0)
    mj.mj_forward(model, data)
    check_com(push)
    return push


def check_com(push: MujocoPush, *, tol: float = 1e-6) -> FloatArray:
    """MuJoCo's CoM of the part in the world (part units); raises if it is not the scene's.

    MuJoCo computes the body's centre of mass from its geoms (the light prism pieces and
    the heavy insert); it must equal ``part_pose.apply(com)``.
    """
    got = np.asarray(push.data.xipos[push.part_body][:2], dtype=float) / push.scale
    want = push.part_pose().apply(push.scene.com)
    size = push.settings.size / push.scale
    if not np.allclose(got, want, atol=tol * size, rtol=0):
        raise ComMismatchError(f"MuJoCo's centre of mass {got.tolist()} differs from the "
                               f"scene's {want.tolist()}")
    return got


def _drive_tool(push: MujocoPush, t: float) -> None:
    s, z, ds, dz = push.tool_state(t)
    d = push.data
    k, v = push.tool_qpos, push.tool_dof
    d.qpos[k] = s
    d.qpos[k + 1] = z
    d.qvel[v] = ds
    d.qvel[v + 1] = dz


# --------------------------------------------------------------------------- run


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
    import multiprocessing

    with multiprocessing.get_context().Pool(n) as pool:
        return list(bar(pool.imap(_run_one, items, chunksize=1), len(items), progress,
                        desc=desc))


# --------------------------------------------------------------------------- rendering


def _render_child(args: tuple[Any, ...]) -> list[Path]:
    scene, out, settings, rate, w, h, duration, force = args
    return render_push(scene, out, settings=settings, fps=rate, width=w, height=h,
                       duration=duration, force=force)


def _render_elsewhere(first: Exception, scene: PushScene, out: Path,
                      settings: MujocoSettings | None, rate: float, w: int, h: int,
                      duration: float | None, force: bool) -> list[Path]:
    """Render in a fresh process with each headless OpenGL platform in turn."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    errors = [f"in this process (MUJOCO_GL={os.environ.get('MUJOCO_GL', '')!r}): {first}"]
    saved = {k: os.environ.get(k) for k in ("MUJOCO_GL", "PYOPENGL_PLATFORM",
                                            "_PUSHPLAN_RENDER_CHILD")}
    for backend in ("egl", "osmesa"):
        os.environ["MUJOCO_GL"] = backend
        os.environ["PYOPENGL_PLATFORM"] = backend
        os.environ["_PUSHPLAN_RENDER_CHILD"] = "1"
        try:
            ctx = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(1, mp_context=ctx) as pool:
                return pool.submit(_render_child, (scene, out, settings, rate, w, h,
                                                   duration, force)).result()
        except PushplanError:
            raise
        except Exception as exc:
            errors.append(f"MUJOCO_GL={backend}: {exc}")
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
    raise RenderUnavailableError(
        "offscreen rendering needs an OpenGL context and none could be made ("
        + "; ".join(errors) + "). Install libEGL (Debian: libegl1 libgl1-mesa-dri) for "
        "MUJOCO_GL=egl, or libOSMesa (libosmesa6) for MUJOCO_GL=osmesa")


def _camera(push: MujocoPush, mj: Any) -> Any:
    """A fixed camera looking down on the whole path of the part and the fingers."""
    sc = push.scene
    pts = [push.part_pose().apply(np.asarray(sc.outline, dtype=float))]
    pts.append(sc.fingers_world(0.0))
    end = sc.fingers_world(sc.push_distance)
    pts.append(end)
    # The part ends ahead of the fingers: add the outline carried along the path.
    psi = sc.push_direction
    carried = pts[0] + sc.push_distance * np.array([math.cos(psi), math.sin(psi)])
    pts.append(carried)
    allp = np.vstack(pts) * push.scale
    lo, hi = allp.min(axis=0), allp.max(axis=0)
    cam = mj.MjvCamera()
    cam.type = mj.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0.0]
    cam.distance = 1.1 * float(np.max(hi - lo)) + 0.2 * push.settings.size
    cam.elevation = -80.0
    cam.azimuth = math.degrees(psi) + 180.0
    return cam


def render_push(scene: PushScene, path: str | os.PathLike[str], *,
                settings: MujocoSettings | None = None, fps: float = 20.0,
                width: int = 640, height: int = 480, duration: float | None = None,
                force: bool = False) -> list[Path]:
    """Render a MuJoCo push offscreen to PNG frames or an animated GIF.

    Parameters
    ----------
    scene : PushScene
    path : path
        ``….gif``: one animated GIF (needs Pillow, the ``plot`` extra); any other path: a
        folder (created if missing) that receives ``frame_0000.png``, ….
    settings : MujocoSettings, optional
    fps : float
        Frames per second of the output.
    width, height : int
        Frame size in pixels.
    duration : float, optional
        Length of the output in seconds; None shows one frame per ``fps``-th of the push's
        own time, but at most 10 s of frames (the push is sped up to fit).
    force : bool
        Overwrite existing output files.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    RenderUnavailableError
        Where no OpenGL context can be made (set ``MUJOCO_GL=egl`` with libEGL, or
        ``MUJOCO_GL=osmesa`` with libOSMesa, before MuJoCo is imported).
    """
    from ..output import check_output_path, check_parent_folder, write_with

    mj = _mujoco()
    w = int(width)
    h = int(height)
    if not (16 <= w <= 1920 and 16 <= h <= 1440):
        raise InputError("size", (width, height), "a width in [16, 1920] and a height in "
                         "[16, 1440] pixels")
    rate = check_finite("fps", fps)
    if rate <= 0:
        raise InputError("fps", fps, "frames per second > 0")
    out = Path(path)
    gif = out.suffix.lower() == ".gif"
    if gif:
        try:
            from PIL import Image
        except ImportError:
            raise MissingExtraError("plot", "pillow") from None
        check_output_path(out, force=force)
    else:
        from PIL import Image  # noqa: F811 - Pillow also writes the PNG frames

        check_parent_folder(out, field="path")  # the frames' folder may be new, its parent not
    push = build_push(scene, settings)
    child = bool(os.environ.get("_PUSHPLAN_RENDER_CHILD"))
    if not child and sys.platform.startswith("linux") and not os.environ.get("MUJOCO_GL") \
            and not os.environ.get("DISPLAY"):
        # MuJoCo chose its OpenGL platform when it was first imported, before pushplan could
        # pick a headless one, and there is no screen: GLFW cannot work here (and may abort
        # the process off the main thread), so render in a fresh process.
        return _render_elsewhere(RuntimeError("MuJoCo was imported without MUJOCO_GL and "
                                              "there is no screen"), scene, out, settings,
                                 rate, w, h, duration, force)
    try:
        renderer = mj.Renderer(push.model, height=h, width=w)
    except Exception as exc:  # mujoco raises FatalError or RuntimeError subclasses
        if child:
            raise
        return _render_elsewhere(exc, scene, out, settings, rate, w, h, duration, force)
    show = duration if duration is not None else min(push.duration, 10.0)
    nframes = max(2, int(round(show * rate)))
    dt = float(push.model.opt.timestep)
    every = max(1, int(push.duration / dt / (nframes - 1)))
    cam = _camera(push, mj)
    frames: list[Any] = []

    def grab(p: MujocoPush, t: float) -> None:
        renderer.update_scene(p.data, camera=cam)
        frames.append(renderer.render().copy())

    try:
        simulate(push, grab, every=every)
    finally:
        renderer.close()
    images = [Image.fromarray(f) for f in frames]
    if gif:
        def write_gif(tmp: Path) -> None:
            images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                           duration=int(round(1000 / rate)), loop=0)

        return [write_with(out, write_gif, force=force)]
    out.mkdir(exist_ok=True)
    written = []
    for i, im in enumerate(images):
        def write_png(tmp: Path, im: Any = im) -> None:
            im.save(tmp, format="PNG")

        written.append(write_with(out / f"frame_{i:04d}.png", write_png, force=force))
    return written
