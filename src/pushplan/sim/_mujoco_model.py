"""The MuJoCo model of a push: its settings, the support pressure and the model building
(:mod:`pushplan.sim.mujoco` describes the model and holds the public names)."""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError, MissingExtraError, PushplanError
from ..geometry import FloatArray, Pose, check_finite
from ..polygon import (
    centroid,
    convex_pieces,
    counter_clockwise,
    grid_points,
    point_in_polygon,
    signed_area,
)
from .scene import PushScene, SupportPressure

__all__ = [
    "GRAVITY",
    "ComMismatchError",
    "MujocoSettings",
    "support_pressure",
    "MujocoPush",
    "build_push",
    "check_com",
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


@dataclass(frozen=True)
class _Sizes:
    """A push's lengths in metres and times in seconds, MuJoCo's units (:func:`_sizes`)."""

    scale: float  # metres per part unit
    speed: float  # m/s
    duration: float  # s
    radius: float  # m, the fingers'
    amplitude: float  # m, the wiggle's
    frequency: float  # Hz, the wiggle's
    thickness: float  # m, the part's


def _sizes(scene: PushScene, st: MujocoSettings, outline: FloatArray) -> _Sizes:
    """The scale (``st.size`` over the part's extent), the push's speed and duration, the
    fingers' radius, the wiggle and the part's thickness."""
    extent = float(np.max(np.ptp(outline, axis=0)))
    scale = st.size / extent
    assert scene.speed is not None  # PushScene fills its default in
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
    return _Sizes(scale=scale, speed=speed, duration=duration, radius=radius, amplitude=amp,
                  frequency=freq, thickness=thickness)


def _timestep(st: MujocoSettings, sz: _Sizes) -> float:
    """MuJoCo's time step: the settings' own, or a fraction of the contact time constant and
    at most 1/100 of a wiggle period."""
    if st.timestep is not None:
        return st.timestep
    dt = st.contact_timeconst / (2.5 if st.support == "planar" else 4.0)
    if sz.amplitude > 0:
        dt = min(dt, 1.0 / (sz.frequency * 100))
    return dt


def _part_xml(scene: PushScene, st: MujocoSettings, sz: _Sizes, outline: FloatArray,
              pieces: list[FloatArray]) -> tuple[str, str]:
    """The part's meshes (assets) and geoms: a light prism on each convex piece of the
    outline, the mass shared by area, and the heavy insert that puts the CoM in place."""
    com = np.asarray(scene.com, dtype=float)
    mass = scene.mass
    scale, thickness = sz.scale, sz.thickness
    f_ins, q_ins = _insert(outline, com)
    areas = [float(signed_area(pc)) for pc in pieces]
    total = sum(areas)
    body_mass = (1 - f_ins) * mass
    ins_mass = f_ins * mass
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
    return "".join(assets), "".join(geoms)


def _support_xml(scene: PushScene, st: MujocoSettings, sup: FloatArray) -> tuple[str, str, str]:
    """The part's joints, its support geoms and the tendons of the support friction.

    ``planar``: slide-slide-hinge joints and three fixed tendons (the support friction is
    applied on them); ``free``: a free joint and a small sphere at each pressure point
    ``sup`` (m, body frame).
    """
    if st.support == "planar":
        joints = ('<joint name="px" type="slide" axis="1 0 0"/>'
                  '<joint name="py" type="slide" axis="0 1 0"/>'
                  '<joint name="pth" type="hinge" axis="0 0 1"/>')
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
        rs = 0.002 * st.size
        support_geoms = "".join(
            f'<geom type="sphere" size="{rs:.6g}" pos="{_fmt(p)} {-rs:.6g}" mass="0" '
            f'contype="4" conaffinity="0" friction="{scene.mu_support:.6g} 0.0 0.0" '
            f'condim="3" group="3"/>' for p in sup)
    return joints, support_geoms, tendons


def _fingers_xml(scene: PushScene, sz: _Sizes) -> str:
    """The geoms of the fingers N and M: heavy cylinders standing from mid-height of the
    part, with the finger friction ``mu_contact``."""
    mu_c = scene.mu_contact
    fingers = np.array([scene.finger_n, scene.finger_m], dtype=float) * sz.scale
    f_bottom = sz.thickness / 2
    f_half = 2.0 * sz.thickness
    tool_mass = 1e4 * scene.mass
    fcondim = "3" if mu_c > 0 else "1"
    return "".join(
        f'<geom name="finger_{nm}" type="cylinder" size="{sz.radius:.6g} {f_half:.6g}" '
        f'pos="{_fmt(p)} {f_bottom + f_half:.6g}" mass="{tool_mass / 2:.6g}" '
        f'friction="{mu_c:.6g} 0 0" condim="{fcondim}" priority="1" contype="2" conaffinity="1" '
        f'rgba="0.2 0.4 0.8 1"/>'
        for nm, p in zip("nm", fingers, strict=True))


def _model_xml(scene: PushScene, st: MujocoSettings, sz: _Sizes, dt: float,
               part: tuple[str, str], support: tuple[str, str, str], fingers: str) -> str:
    """The MJCF document: the options, the floor, the part (``part``: its assets and geoms;
    ``support``: its joints, support geoms and tendons) and the tool with its ``fingers``."""
    assets, geoms = part
    joints, support_geoms, tendons = support
    solref = f"{st.contact_timeconst:.6g} {st.contact_dampratio:.6g}"
    solimp = _fmt(st.solimp)
    g = scene.tool_start
    scale = sz.scale
    tool_quat = f"{math.cos(g.theta / 2):.12g} 0 0 {math.sin(g.theta / 2):.12g}"
    return f"""
<mujoco model="pushplan">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{dt:.8g}" gravity="0 0 {-GRAVITY}" cone="{st.cone}" integrator="implicitfast"
          impratio="{st.impratio:.6g}" noslip_iterations="{int(st.noslip_iterations)}"
          iterations="100" tolerance="1e-10">
    <flag multiccd="enable"/>
  </option>
  <visual><global offwidth="1920" offheight="1440"/></visual>
  <default><geom solref="{solref}" solimp="{solimp}"/></default>
  <asset>{assets}</asset>
  <worldbody>
    <light pos="0 0 1" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.01" rgba="0.92 0.92 0.9 1" contype="0"
          conaffinity="4" friction="{scene.mu_support:.6g} 0 0" condim="3"/>
    <body name="part" pos="0 0 0">
      {joints}
      {geoms}
      {support_geoms}
    </body>
    <body name="tool" pos="{g.x * scale:.10g} {g.y * scale:.10g} 0" quat="{tool_quat}"
          gravcomp="1">
      <joint name="push" type="slide" axis="0 1 0"/>
      <joint name="lift" type="slide" axis="0 0 1"/>
      {fingers}
    </body>
  </worldbody>
  {tendons}
</mujoco>
"""


def _compile(mj: Any, xml: str, scene: PushScene, st: MujocoSettings, sz: _Sizes,
             pressure: SupportPressure, sup: FloatArray, pieces: int) -> MujocoPush:
    """Compile ``xml`` and index its bodies, joints, geoms and tendons by name (``sup``: the
    pressure's points in metres, ``pieces``: how many convex pieces the part has)."""
    model = mj.MjModel.from_xml_string(xml)
    data = mj.MjData(model)
    part_body = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, "part")
    tool_body = mj.mj_name2id(model, mj.mjtObj.mjOBJ_BODY, "tool")
    pj = model.body_jntadr[part_body]
    tj = model.body_jntadr[tool_body]
    sup_w = np.asarray(pressure.weights, dtype=float)
    return MujocoPush(
        scene=scene, settings=st, model=model, data=data, scale=sz.scale, speed=sz.speed,
        duration=sz.duration, thickness=sz.thickness, wiggle_amplitude=sz.amplitude,
        wiggle_frequency=sz.frequency,
        pressure=pressure, part_body=part_body, tool_qpos=int(model.jnt_qposadr[tj]),
        tool_dof=int(model.jnt_dofadr[tj]), part_qpos=int(model.jnt_qposadr[pj]),
        part_dof=int(model.jnt_dofadr[pj]),
        finger_geoms=(mj.mj_name2id(model, mj.mjtObj.mjOBJ_GEOM, "finger_n"),
                      mj.mj_name2id(model, mj.mjtObj.mjOBJ_GEOM, "finger_m")),
        part_geoms=frozenset(mj.mj_name2id(model, mj.mjtObj.mjOBJ_GEOM, f"piece{i}")
                             for i in range(pieces)),
        finger_radius=sz.radius, support_xy=sup, support_w=sup_w, mass=scene.mass,
        friction_tendons=tuple(mj.mj_name2id(model, mj.mjtObj.mjOBJ_TENDON, f"fric_{a}")
                               for a in ("x", "y", "th")) if st.support == "planar" else (),
    )


def _place_part(push: MujocoPush) -> None:
    """Put the part at the scene's start pose (``free``: just above the floor)."""
    p0 = push.scene.part_pose
    st, scale, data = push.settings, push.scale, push.data
    k = push.part_qpos
    if st.support == "planar":
        data.qpos[k:k + 3] = (p0.x * scale, p0.y * scale, p0.theta)
    else:
        data.qpos[k:k + 3] = (p0.x * scale, p0.y * scale, 0.004 * st.size)
        data.qpos[k + 3:k + 7] = (math.cos(p0.theta / 2), 0, 0, math.sin(p0.theta / 2))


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
    sz = _sizes(scene, st, outline)
    pressure = support_pressure(scene, points=st.support_points)
    sup = np.asarray(pressure.points, dtype=float) * sz.scale
    pieces = convex_pieces(outline)
    xml = _model_xml(scene, st, sz, _timestep(st, sz), _part_xml(scene, st, sz, outline, pieces),
                     _support_xml(scene, st, sup), _fingers_xml(scene, sz))
    push = _compile(mj, xml, scene, st, sz, pressure, sup, len(pieces))
    _place_part(push)
    _drive_tool(push, 0.0)
    mj.mj_forward(push.model, push.data)
    check_com(push)
    return push


def check_com(push: MujocoPush, *, tol: float = 1e-6) -> FloatArray:
    """MuJoCo's CoM of the part in the world (part units); raises if it is not the scene's.

    MuJoCo computes the body's centre of mass from its geoms (the light prism pieces and
    the heavy insert); it must equal ``part_pose.apply(com)``.
    """
    got = np.asarray(np.asarray(push.data.xipos[push.part_body][:2], dtype=float)
                     / push.scale, dtype=float)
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
