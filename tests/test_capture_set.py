"""The geometry of capture sets (pushplan.capture_set), against brute force.

Every reference here is computed independently: outlines sampled densely along their
edges, fingers as the paper's points, contact positions from the finger coordinates in the
part frame.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushplan.capture_set import (
    REST_MARGIN,
    GridRegion,
    first_contact,
    rest_contacts_clear,
    start_grid,
    start_poses,
)
from pushplan.geometry import Pose, rotate
from pushplan.mechanics.stage3 import vertex_position
from pushplan.part import Part
from pushplan.polygon import point_in_polygon
from pushplan.tool import Tool

PLATE = Part([(0, 0), (90, 0), (110, 40), (20, 70), (-10, 30)], (40, 30), name="plate")
TOOL = Tool((-25.0, -2.0), (31.0, 1.5), rotation=0.2)


def _dense(outline: np.ndarray, per_edge: int = 4000) -> np.ndarray:
    """Points along every edge (edge k from vertex k), shape (n * per_edge, 2), and the edge
    of each point."""
    a = outline
    b = np.roll(a, -1, axis=0)
    t = np.linspace(0.0, 1.0, per_edge, endpoint=False)[None, :, None]
    pts = a[:, None, :] + t * (b - a)[:, None, :]
    return pts.reshape(-1, 2), np.repeat(np.arange(len(a)), per_edge)


def _outline_g(part: Part, pose: np.ndarray) -> np.ndarray:
    return rotate(part.vertices, pose[2]) + pose[:2]


def _lowest_inside(poly: np.ndarray, x: float) -> float:
    """The lowest y at which (x, y) enters the polygon: a scan in 0.01 steps, then
    bisection (polygon.point_in_polygon, an independent even-odd test); inf if never."""
    ys = np.arange(poly[:, 1].min() - 1.0, poly[:, 1].max() + 1.0, 0.01)
    inside = point_in_polygon(np.stack([np.full_like(ys, x), ys], axis=-1), poly)
    if not inside.any():
        return math.inf
    k = int(np.argmax(inside))
    lo, hi = ys[k - 1], ys[k]
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if point_in_polygon(np.array([x, mid]), poly):
            hi = mid
        else:
            lo = mid
    return float(hi)


@pytest.mark.parametrize("k", [0, 1, 3])
def test_start_poses_place_vertex_orientation_and_clearance(k, rng):
    pc = PLATE.corner(k)
    vx = rng.uniform(-40, 40, 30)
    th = rng.uniform(-1.2, 1.5, 30)
    poses = start_poses(PLATE, pc, TOOL, vx, th, 5.0)
    for p, cx, t in zip(poses, vx, th, strict=True):
        # The vertex C lands at x_G = C_x and x_P at ϑ0.
        c = Pose(*p).apply(np.asarray(pc.vertex))
        assert c[0] == pytest.approx(cx, abs=1e-9)
        assert math.remainder(p[2] + pc.frame.theta - t, 2 * math.pi) == pytest.approx(0.0,
                                                                                         abs=1e-12)
        # The nearer point finger meets the outline exactly 5 ahead.
        poly = _outline_g(PLATE, p)
        gaps = [_lowest_inside(poly, float(f[0])) - float(f[1]) for f in (TOOL.n, TOOL.m)]
        if min(gaps) < math.inf:
            assert min(gaps) == pytest.approx(5.0, abs=1e-6)


def test_first_contact_against_dense_sampling(rng):
    pc = PLATE.corner(0)
    vx = rng.uniform(-90, 90, 200)
    th = rng.uniform(-1.5, 3.0, 200)
    got = first_contact(PLATE, pc, TOOL, vx, th)
    nn = len(PLATE.outline)
    own = {pc.index, (pc.index - 1) % nn}
    agree = 0
    for code, cx, t in zip(got, vx, th, strict=True):
        # The part with C at (cx, 0) and x_P at t, in G.
        local = pc.to_part_frame(PLATE.vertices)
        poly = rotate(local, t) + np.array([cx, 0.0])
        pts, edge = _dense(poly)
        best = (math.inf, -1)
        for f in (TOOL.n, TOOL.m):
            near = np.abs(pts[:, 0] - f[0]) < 0.01
            if near.any():
                j = np.argmin(pts[near, 1])
                y = float(pts[near, 1][j] - f[1])
                if y < best[0]:
                    best = (y, int(edge[near][j]))
        want = -1 if best[1] < 0 else (1 if best[1] in own else 0)
        agree += int(want == code)
    # Rays that graze a vertex may fall either way in the sampled reference.
    assert agree >= 196


def test_start_grid_reaches_every_facet_strike():
    pc = PLATE.corner(0)
    vx, th = start_grid(pc, TOOL, (5.0, math.radians(5.0)))
    assert np.max(np.diff(vx)) <= 5.0 + 1e-9 and np.max(np.diff(th)) <= math.radians(5) + 1e-9
    # Outside the grid's C_x range neither finger can strike either facet at any ϑ0 of it.
    cx, tt = np.meshgrid(np.array([vx[0] - 5.0, vx[-1] + 5.0]), th)
    assert not np.any(first_contact(PLATE, pc, TOOL, cx, tt) == 1)
    # Both ends of ϑ0: a facet faces the tool only strictly inside.
    assert th[0] > -math.pi / 2 and th[-1] < 1.5 * math.pi - pc.alpha


def test_rest_contacts_clear_against_finger_coordinates(rng):
    pc = PLATE.corner(0)
    hits = 0
    for t in rng.uniform(0.0, 1.2, 200):
        c = vertex_position(t, pc.alpha, TOOL.n, TOOL.m)
        # The fingers in P: x along the M facet; the N finger's distance along the N facet.
        m_p = rotate(TOOL.m - c, -t)
        n_p = rotate(TOOL.n - c, -t)
        lam_m = float(m_p[0])
        lam_n = float(n_p @ np.array([math.cos(pc.alpha), math.sin(pc.alpha)]))
        dm, dn = REST_MARGIN * pc.length_m, REST_MARGIN * pc.length_n
        want = (dm <= lam_m <= pc.length_m - dm) and (dn <= lam_n <= pc.length_n - dn)
        got = bool(rest_contacts_clear(pc, TOOL, t))
        assert got == want
        hits += want
    assert 0 < hits < 200  # both outcomes drawn


def test_grid_region_is_conservative(rng):
    pc = PLATE.corner(0)
    vx = np.linspace(-30, 30, 13)
    th = np.linspace(0.0, 1.0, 11)
    mask = np.zeros((11, 13), dtype=bool)
    for i in range(11):
        mask[i, 2 + i % 3: 9 + i % 2] = True
    mask[5, 0] = True  # a stray start outside the row's longest run
    reg = GridRegion(vx, th, mask, pc, TOOL, 0.0)
    # Point fingers: the effective vertex is the real one.
    for _ in range(500):
        t = rng.uniform(-0.1, 1.1)
        cx = rng.uniform(-35, 35)
        if not reg.contains(cx, t):
            continue
        i = np.searchsorted(th, t, side="right") - 1
        for row in {i, min(i + 1, 10)}:
            j = np.searchsorted(vx, cx)
            # Every grid start of the neighbouring rows between cx's neighbours is captured.
            lo, hi = max(j - 1, 0), min(j, 12)
            assert mask[row, lo] and mask[row, hi]
    assert reg.theta_range == (0.0, 1.0)
    assert not reg.contains(vx[0], th[5])
