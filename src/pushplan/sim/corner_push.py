"""A push scene for a bare corner: the paper's description of a part (§II, Fig. 2).

The paper describes a part only by its pushed corner — the vertex angle α and the centre of
mass (η_T, ξ_T) — "there are many different objects … whose shape would fit the above
description". :func:`corner_push` builds one such object, a parallelogram with the corner's
two facets, long enough for the fingers, and starts the tool so that the corner lies inside
the stage-2 capture region (eqs. 2–7, :func:`pushplan.mechanics.stage2.capture_region`),
where the rotation sense of stage 2 is right whichever finger strikes first. The engines then
push it; the tests compare their final orientation ϑ with the analytic ϑ_f of stage 3.
"""

from __future__ import annotations

import math

import numpy as np

from ..corner import Corner
from ..errors import InputError
from ..geometry import Pose, check_finite, rotate, unit
from ..mechanics.stage2 import capture_region
from ..mechanics.stage3 import orientation_domain, vertex_position
from ..part import Part, effective_offset
from ..tool import Tool
from .scene import PushScene, SupportPressure, Wiggle

__all__ = ["round_finger_corner", "corner_outline", "corner_push", "starts_around"]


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
    dx, dy = effective_offset(corner.alpha, r)  # C' − C in P: (−r cot(α/2), −r)
    return Corner(corner.alpha, (corner.com[0] - dx, corner.com[1] - dy))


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


#: The default gap of :func:`corner_push` in front of the fingers, as a fraction of |CT|.
GAP_FRACTION = 0.04


def corner_push(corner: Corner, tool: Tool, theta0: float, *, push_distance: float,
                position: float = 0.5, facet_length: float | None = None,
                gap: float | None = None, mu_support: float = 0.3, mu_contact: float = 0.0,
                wiggle: Wiggle | None = None, pressure: SupportPressure | None = None,
                speed: float | None = None, mass: float = 0.1, start: str = "capture",
                ) -> PushScene:
    """A scene that pushes ``corner`` with ``tool`` from the initial orientation ``theta0``.

    The tool frame G is the world frame at the start (the push goes along +y); the part frame
    P is the body frame of the outline (:func:`corner_outline`).

    ``start="capture"``: the (effective, for round fingers) vertex starts at the fraction
    ``position`` ∈ (0, 1) across the capture interval (C_Nx, C_Mx) of eq. (6) at ``theta0``
    for the finger friction ``mu_contact`` (with the facets' finite lengths), ``gap`` (plus
    the finger radius) ahead of the foremost finger. ``start="stage3"``: the part starts
    where both fingers would touch its facets at ``theta0`` (eqs. 10–11 for the effective
    corner), moved ``gap`` ahead — for corners whose capture interval is empty there.

    Defaults relative to the corner (``docs/api.md``): ``gap`` is ``GAP_FRACTION`` × |CT|
    (the CoM's distance from the vertex; 2 mm for Table I's row 5), ``speed`` the scene's
    default (:func:`~pushplan.sim.scene.default_speed`); ``mass`` is in kg.

    Raises
    ------
    InputError
        If ``start`` is unknown or the capture interval at ``theta0`` is empty.
    """
    th = check_finite("theta0", theta0)
    if gap is None:
        gap = GAP_FRACTION * math.hypot(*corner.com)
    if not 0.0 < position < 1.0:
        raise InputError("position", position, "a fraction strictly between 0 and 1")
    if start not in ("capture", "stage3"):
        raise InputError("start", start, "'capture' or 'stage3'")
    a = corner.alpha
    if facet_length is None:
        facet_length = 2.5 * max(math.hypot(*corner.com), tool.spread)
    outline = corner_outline(corner, facet_length)
    r = tool.finger_radius
    # The real vertex C from the effective one C' (the offset facets' intersection).
    to_real = -rotate(effective_offset(a, r), th)
    n, m = tool.n, tool.m
    if start == "stage3":
        c = vertex_position(th, a, n, m) + to_real + np.array([0.0, gap])
    else:
        pc = Part(outline, corner.com).corner_at(0, r)
        left, right = capture_region(pc, tool, mu_contact).bounds(th)
        lo, hi = float(left), float(right)
        if not lo < hi:
            raise InputError("theta0", theta0, "an orientation whose capture interval is "
                             f"not empty (C_Nx = {lo:.6g}, C_Mx = {hi:.6g})")
        cx = lo + position * (hi - lo) + float(to_real[0])
        c = np.array([cx, max(float(n[1]), float(m[1])) + r + gap])
    return _scene(corner, tool, outline, Pose(float(c[0]), float(c[1]), th), push_distance,
                  mu_support, mu_contact, wiggle, pressure, speed, mass)


def starts_around(corner: Corner, tool: Tool, theta_f: float, *, offset: float = math.radians(15),
                  reach: float = math.radians(30), mu_contact: float = 0.0,
                  facet_length: float | None = None) -> list[tuple[float, str]]:
    """Two initial orientations, one on either side of ``theta_f``, and how to start there.

    On each side, the orientation in the capture region (eq. 6, for ``mu_contact``) closest
    to ``theta_f ± offset`` and at most ``reach`` away, inside the stage-3 domain (eqs.
    14–15), with ``"capture"``; where that side has none, ``theta_f ± offset`` (at most 60 %
    of the way to the domain's end) with ``"stage3"`` (:func:`corner_push`).
    """
    eff = round_finger_corner(corner, tool.finger_radius)
    dom = orientation_domain(eff.alpha, tool.n, tool.m)
    lo, hi = float(dom[0]), float(dom[1])
    if facet_length is None:
        facet_length = 2.5 * max(math.hypot(*corner.com), tool.spread)
    pc = Part(corner_outline(corner, facet_length), corner.com).corner_at(
        0, tool.finger_radius)
    reg = capture_region(pc, tool, mu_contact)
    out: list[tuple[float, str]] = []
    for sign, end in ((-1.0, lo), (1.0, hi)):
        far = float(min(reach, 0.98 * abs(end - theta_f)))
        th = theta_f + sign * np.linspace(0.02 * far, far, 400)
        left, right = reg.bounds(th)
        ok = np.flatnonzero(left < right)
        if ok.size:
            want = theta_f + sign * min(offset, far)
            i = ok[np.argmin(np.abs(th[ok] - want))]
            out.append((float(th[i]), "capture"))
        else:
            out.append((theta_f + sign * min(offset, 0.6 * abs(end - theta_f)), "stage3"))
    return out


def _scene(corner: Corner, tool: Tool, outline: tuple[tuple[float, float], ...], pose: Pose,
           push_distance: float, mu_support: float, mu_contact: float, wiggle: Wiggle | None,
           pressure: SupportPressure | None, speed: float | None, mass: float) -> PushScene:
    n, m = tool.n, tool.m
    return PushScene(
        outline=outline, com=corner.com, part_pose=pose,
        finger_n=(float(n[0]), float(n[1])), finger_m=(float(m[0]), float(m[1])),
        tool_start=Pose(0.0, 0.0, 0.0), push_distance=push_distance,
        finger_radius=tool.finger_radius, mu_support=mu_support, mu_contact=mu_contact,
        pressure=pressure, wiggle=wiggle, speed=speed, mass=mass,
    )
