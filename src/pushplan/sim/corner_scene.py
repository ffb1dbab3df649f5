"""A push scene for one corner: the paper's situation without a part file.

The paper describes a part only by its pushed corner (α and the CoM (η_T, ξ_T) in the part
frame P, Fig. 2) and notes that many shapes fit that description. :func:`corner_polygon`
builds one convex shape around a corner, and :func:`corner_scene` places it in front of a
tool at a given orientation ϑ₀ relative to the tool and a given lateral vertex position
(the coordinates (C_x, ϑ) of the capture region, Fig. 4).
"""

from __future__ import annotations

import math

import numpy as np

from ..corner import Corner
from ..errors import InputError
from ..geometry import FloatArray, Pose, check_finite, cross2, rotate
from ..mechanics.stage3 import orientation_domain, vertex_position
from ..part import Part
from ..planning import default_clearance
from ..tool import Tool
from .pressure import make_pressure
from .scene import PushScene, SupportPressure, Wiggle

__all__ = ["corner_polygon", "corner_scene", "random_corner_setups"]


def corner_polygon(corner: Corner, facet_length: float) -> FloatArray:
    """A convex quadrilateral in P: C = (0, 0), A on x_P, a far point P, B on the N facet.

    Both facets have the length ``facet_length``; the far point lies on the ray from C
    through the CoM, beyond the line AB, so that the CoM is inside. Vertex 0 is the corner,
    and the outline is counter-clockwise, shape (4, 2).
    """
    ln = check_finite("facet_length", facet_length)
    t = np.asarray(corner.com, dtype=float)
    tn = float(np.hypot(*t))
    if ln <= 0:
        raise InputError("facet_length", facet_length, "a facet length > 0")
    a = np.array([ln, 0.0])
    b = ln * np.array([math.cos(corner.alpha), math.sin(corner.alpha)])
    d = t / tn
    # Where the ray C + s d crosses the line AB.
    e = b - a
    s_cross = float(cross2(a, e) / cross2(d, e))
    far = max(1.25 * s_cross, 1.5 * tn) * d
    return np.array([[0.0, 0.0], a, far, b])


def _lowest_hit(poly: FloatArray, x: float) -> float:
    """The smallest y where the vertical line at ``x`` meets the polygon (inf if none)."""
    best = math.inf
    q = np.roll(poly, -1, axis=0)
    for p0, p1 in zip(poly, q, strict=True):
        lo, hi = sorted((p0[0], p1[0]))
        if lo <= x <= hi and hi > lo:
            y = p0[1] + (x - p0[0]) * (p1[1] - p0[1]) / (p1[0] - p0[0])
            best = min(best, float(y))
    return best


def corner_scene(corner: Corner, tool: Tool, theta0: float, *, push_distance: float,
                 vertex_x: float | None = None, clearance: float | None = None,
                 facet_length: float | None = None, tool_pose: Pose | None = None,
                 pressure: str | SupportPressure | None = "uniform",
                 mu_support: float = 0.3, mu_contact: float = 0.0,
                 finger_radius: float | None = None, wiggle: Wiggle | None = None,
                 speed: float | None = None, seed: int = 0) -> PushScene:
    """The push of :func:`corner_polygon` by ``tool`` from orientation ϑ₀.

    Parameters
    ----------
    corner : Corner
    tool : Tool
        Its rotation γ is applied; its finger radius is used unless ``finger_radius``.
    theta0 : float
        The part's initial orientation relative to the tool (x_G to x_P), radians.
    push_distance : float
        Tool travel.
    vertex_x : float, optional
        x_G of the vertex C at the start. Default: where eq. (10) puts it for ϑ₀ (both
        fingers then meet the facets together) if ϑ₀ lies in the stage-3 domain, else
        midway between the fingers.
    clearance : float, optional
        The gap along y_G between the nearer finger and the part at the start. Default
        :func:`~pushplan.planning.default_clearance` of the polygon: ``CLEARANCE_FRACTION``
        (0.1) of its radius ρ, as :func:`~pushplan.planning.plan_push`.
    facet_length : float, optional
        Default: twice the larger of |T| and the finger distance.
    tool_pose : Pose, optional
        The pose of G in the world (default: the world frame itself).
    pressure : {"uniform", "com", "points", "random"}, SupportPressure or None
    mu_support, mu_contact, wiggle, speed : as in PushScene (``speed`` by default 0.1 of
        the polygon's largest extent per second).
    seed : int
        For the ``random`` pressure.

    Returns
    -------
    PushScene
        With ``corner_index = 0``; the body frame B is the part frame P.
    """
    th0 = check_finite("theta0", theta0)
    n, m = tool.n, tool.m
    spread = float(np.hypot(*(m - n)))
    tn = float(np.hypot(*corner.com))
    ln = 2.0 * max(tn, spread) if facet_length is None else facet_length
    poly = corner_polygon(corner, ln)
    radius = tool.finger_radius if finger_radius is None else finger_radius
    lo, hi = (float(v) for v in orientation_domain(corner.alpha, n, m))
    if vertex_x is None:
        if math.isfinite(lo) and lo <= th0 <= hi:
            vx = float(vertex_position(th0, corner.alpha, n, m)[0])
        else:
            vx = float(n[0] + m[0]) / 2
    else:
        vx = check_finite("vertex_x", vertex_x)
    shape_g = rotate(poly, th0) + np.array([vx, 0.0])
    lifts = []
    for f in (n, m):
        for dx in (-radius, 0.0, radius):
            y = _lowest_hit(shape_g, float(f[0]) + dx)
            if math.isfinite(y):
                lifts.append(float(f[1]) + radius - y)
    outline = tuple((float(x), float(y)) for x, y in poly)
    gap = default_clearance(Part(outline, corner.com)) if clearance is None else \
        check_finite("clearance", clearance)
    shift = (max(lifts) if lifts else float(max(n[1], m[1])) - float(shape_g[:, 1].min())) \
        + gap
    part_g = Pose(vx, shift, th0)
    g = tool_pose or Pose(0.0, 0.0, 0.0)
    part_w = g.compose(part_g)
    if isinstance(pressure, str):
        sp: SupportPressure | None = make_pressure(pressure, poly, corner.com,
                                                   rng=np.random.default_rng(seed))
    else:
        sp = pressure
    return PushScene(
        outline=outline, com=corner.com, part_pose=part_w,
        finger_n=(float(n[0]), float(n[1])), finger_m=(float(m[0]), float(m[1])),
        tool_start=g, push_distance=push_distance, finger_radius=radius,
        mu_support=mu_support, mu_contact=mu_contact, pressure=sp, wiggle=wiggle,
        speed=speed, corner_index=0)


def random_corner_setups(rng: np.random.Generator, count: int, *,
                         alpha_deg: tuple[float, float] = (50.0, 130.0),
                         com_distance: tuple[float, float] = (25.0, 80.0),
                         spread: tuple[float, float] = (40.0, 80.0),
                         min_depth: float = 0.5, min_domain_deg: float = 10.0,
                         ) -> list[tuple[Corner, Tool]]:
    """``count`` random valid corners, each with a tool turned by its best γ (eq. 16).

    A corner is drawn with α, the CoM's distance from C and its polar angle (a fraction
    0.2–0.8 of α) uniform in the given ranges, and a tool of a uniform finger distance; it
    is kept if stage 3 has a stable minimum at least ``min_depth`` deep in a domain at
    least ``min_domain_deg`` wide.
    """
    from ..mechanics.symmetry import best_tool_rotation

    out: list[tuple[Corner, Tool]] = []
    while len(out) < count:
        a = math.radians(rng.uniform(*alpha_deg))
        dist = rng.uniform(*com_distance)
        ang = rng.uniform(0.2, 0.8) * a
        corner = Corner(a, (dist * math.cos(ang), dist * math.sin(ang)))
        base = Tool.from_spread(rng.uniform(*spread))
        best = best_tool_rotation(corner, base)
        s3 = best.stage3
        if not s3.stable or s3.depth < min_depth or \
                s3.domain[1] - s3.domain[0] < math.radians(min_domain_deg):
            continue
        out.append((corner, base.with_rotation(best.gamma)))
    return out
