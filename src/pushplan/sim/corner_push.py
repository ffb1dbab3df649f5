"""A push scene for a bare corner: the paper's description of a part (§II, Fig. 2).

The paper describes a part only by its pushed corner — the vertex angle α and the centre of
mass (η_T, ξ_T) — "there are many different objects … whose shape would fit the above
description". :func:`corner_push` builds one such object, a parallelogram with the corner's
two facets, long enough for the fingers, and starts the tool so that the corner lies inside
the frictionless stage-2 capture region (eqs. 2–7), where the rotation sense of stage 2 is
right whichever finger strikes first. The engines then push it; the tests compare their
final orientation ϑ with the analytic ϑ_f of stage 3.
"""

from __future__ import annotations

import math

import numpy as np

from ..corner import Corner
from ..errors import InputError
from ..geometry import Pose, check_finite, unit
from ..mechanics.stage3 import vertex_position
from ..tool import Tool
from .scene import PushScene, SupportPressure, Wiggle

__all__ = ["round_finger_corner", "corner_outline", "capture_interval", "strike_valid",
           "corner_push"]


def round_finger_corner(corner: Corner, radius: float) -> Corner:
    """The corner that point fingers see where round fingers of ``radius`` push ``corner``.

    A round finger touches a straight facet where a point finger would touch the facet moved
    out by the radius. Moving both facets out by r moves the vertex out along the bisector by
    r / sin(α/2), so in the (parallel) part frame the CoM becomes
    ``T + (r / sin(α/2)) u(α/2)``: its distance from each moved facet is the old one plus r.
    The analytic ϑ_f for round fingers is that of this corner (docs/mujoco.md).
    """
    r = check_finite("radius", radius)
    if r < 0:
        raise InputError("radius", radius, "a radius >= 0")
    a = corner.alpha
    t = np.asarray(corner.com) + r / math.sin(a / 2) * unit(a / 2)
    return Corner(a, (float(t[0]), float(t[1])))


def corner_outline(corner: Corner, facet_length: float) -> tuple[tuple[float, float], ...]:
    """The parallelogram C, C + L x_P, C + L x_P + L u(α), C + L u(α) in the part frame P.

    Counter-clockwise; the edge 0 → 1 is the facet that M touches, the edge 3 → 0 the one
    that N touches. ``facet_length`` must put the CoM inside.
    """
    big = check_finite("facet_length", facet_length)
    a = corner.alpha
    u = unit(a)
    pts = np.array([[0.0, 0.0], [big, 0.0], [big + big * u[0], big * u[1]],
                    [big * u[0], big * u[1]]])
    # Oblique coordinates of T along x_P and u(α): both must lie in (0, L).
    t = np.linalg.solve(np.array([[1.0, u[0]], [0.0, u[1]]]), np.asarray(corner.com))
    if not (0 < t[0] < big and 0 < t[1] < big):
        raise InputError("facet_length", facet_length,
                         f"facets longer than {float(max(t)):.6g} so that the CoM is inside")
    return tuple((float(x), float(y)) for x, y in pts)


def capture_interval(corner: Corner, tool: Tool, theta: float) -> tuple[float, float]:
    """The frictionless stage-2 capture interval (C_Nx, C_Mx) of the vertex, eqs. (2)–(6).

    For μ_c = 0, δ_M = δ_N = 0 (eqs. 2, 4), so λ_M = η_T and λ_N = ᴾT·u(α) (eqs. 3, 5):
    a finger must strike its facet farther from C than the CoM's foot on it.
    ``C_Mx = M_x − λ_M cos ϑ``, ``C_Nx = N_x − λ_N cos(ϑ + α)`` (eq. 6); where a facet cannot
    be reached (ϑ > π/2 for M, ϑ < π/2 − α for N) the limit is the finger itself.
    """
    a = corner.alpha
    n, m = tool.n, tool.m
    lam_m = corner.eta
    lam_n = float(np.asarray(corner.com) @ unit(a))
    right = float(m[0]) if theta > math.pi / 2 else float(m[0] - lam_m * math.cos(theta))
    left = float(n[0]) if theta < math.pi / 2 - a else \
        float(n[0] - lam_n * math.cos(theta + a))
    return left, right


def _first_contact(outline: np.ndarray, fingers: np.ndarray) -> np.ndarray:
    """For each finger, the travel along +y until its line x = f_x meets the outline (inf if
    it misses), for a convex outline in the tool frame."""
    a = outline
    b = np.roll(outline, -1, axis=0)
    out = np.full(len(fingers), np.inf)
    for i, (fx, fy) in enumerate(fingers):
        lo, hi = np.minimum(a[:, 0], b[:, 0]), np.maximum(a[:, 0], b[:, 0])
        hit = (lo <= fx) & (fx <= hi) & (hi > lo)
        if not hit.any():
            continue
        t = (fx - a[hit, 0]) / (b[hit, 0] - a[hit, 0])
        y = a[hit, 1] + t * (b[hit, 1] - a[hit, 1])
        out[i] = float(y.min()) - fy
    return out


def strike_valid(corner: Corner, tool: Tool, theta: float, vertex: np.ndarray,
                 outline: np.ndarray) -> bool:
    """Whether the finger that strikes first turns the part the right way (eqs. 2–6).

    Frictionless: M must strike its facet farther from C than λ_M = η_T (then the part turns
    counter-clockwise, towards N), N farther than λ_N = ᴾT·u(α) (clockwise, towards M).
    """
    pose = Pose(float(vertex[0]), float(vertex[1]), theta)
    world = pose.apply(np.asarray(outline))
    fingers = np.array([tool.n, tool.m])
    travel = _first_contact(world, fingers)
    if not np.isfinite(travel).any():
        return False
    left, right = capture_interval(corner, tool, theta)
    if travel[1] < travel[0]:  # M first
        return bool(vertex[0] < right and theta < math.pi / 2)
    return bool(vertex[0] > left and theta > math.pi / 2 - corner.alpha)


def corner_push(corner: Corner, tool: Tool, theta0: float, *, push_distance: float,
                 position: float = 0.5, facet_length: float | None = None,
                 gap: float = 2.0, mu_support: float = 0.3, mu_contact: float = 0.0,
                 wiggle: Wiggle | None = None, pressure: SupportPressure | None = None,
                 speed: float = 10.0, mass: float = 0.1, start: str = "capture",
                 ) -> PushScene:
    """A scene that pushes ``corner`` with ``tool`` from the initial orientation ``theta0``.

    The tool frame G is the world frame at the start (the push goes along +y); the part frame
    P is the body frame of the outline (:func:`corner_outline`).

    ``start="capture"``: the vertex starts ``gap`` (plus the finger radius) ahead of the
    foremost finger, at the fraction ``position`` ∈ (0, 1) across the widest range of vertex
    positions C_x where the finger that strikes first turns the part the right way
    (:func:`strike_valid`; it contains the capture interval of eq. 6, where both fingers
    would). ``start="stage3"``: the part starts where both fingers would touch its facets at
    ``theta0`` (eqs. 10–11, for round fingers on the facets moved out by the radius), moved
    ``gap`` ahead — for corners whose frictionless capture region is empty.

    Raises
    ------
    InputError
        If ``theta0`` is outside the range of eq. (7) or no vertex position is valid.
    """
    th = check_finite("theta0", theta0)
    a = corner.alpha
    if not 0.0 < th < math.pi - a:
        raise InputError("theta0", theta0, f"an orientation in (0, {math.pi - a:.6g}) "
                         "(eq. 7 for frictionless fingers)")
    if not 0.0 < position < 1.0:
        raise InputError("position", position, "a fraction strictly between 0 and 1")
    if facet_length is None:
        facet_length = 2.5 * max(math.hypot(*corner.com), tool.spread)
    outline = corner_outline(corner, facet_length)
    n, m = tool.n, tool.m
    if start == "stage3":
        r = tool.finger_radius
        shift = r / math.sin(a / 2) * unit(th + a / 2)
        c = vertex_position(th, a, n, m) + shift + np.array([0.0, gap])
        return _scene(corner, tool, outline, Pose(float(c[0]), float(c[1]), th),
                      push_distance, mu_support, mu_contact, wiggle, pressure, speed, mass)
    if start != "capture":
        raise InputError("start", start, "'capture' or 'stage3'")
    cy = max(float(n[1]), float(m[1])) + tool.finger_radius + gap
    span = 2 * facet_length + tool.spread
    xs = np.linspace(float(n[0]) - span, float(m[0]) + span, 801)
    ok = np.array([strike_valid(corner, tool, th, np.array([x, cy]), np.asarray(outline))
                   for x in xs])
    if not ok.any():
        raise InputError("theta0", theta0, "an orientation from which some vertex position "
                         "turns the part the right way in stage 2")
    # The longest run of valid positions.
    edges = np.flatnonzero(np.diff(np.concatenate([[0], ok.astype(int), [0]])))
    runs = edges.reshape(-1, 2)
    i0, i1 = max(runs, key=lambda r: r[1] - r[0])
    cx = float(xs[i0] + position * (xs[i1 - 1] - xs[i0]))
    return _scene(corner, tool, outline, Pose(cx, cy, th), push_distance, mu_support,
                  mu_contact, wiggle, pressure, speed, mass)


def _scene(corner: Corner, tool: Tool, outline: tuple[tuple[float, float], ...], pose: Pose,
           push_distance: float, mu_support: float, mu_contact: float, wiggle: Wiggle | None,
           pressure: SupportPressure | None, speed: float, mass: float) -> PushScene:
    n, m = tool.n, tool.m
    return PushScene(
        outline=outline, com=corner.com, part_pose=pose,
        finger_n=(float(n[0]), float(n[1])), finger_m=(float(m[0]), float(m[1])),
        tool_start=Pose(0.0, 0.0, 0.0), push_distance=push_distance,
        finger_radius=tool.finger_radius, mu_support=mu_support, mu_contact=mu_contact,
        pressure=pressure, wiggle=wiggle, speed=speed, mass=mass,
    )
