"""Fine outlines (flattened arcs, thousands of vertices) plan fast and as before.

Two shortcuts make them fast, each checked against brute force here:
- a part's width along a direction from its convex hull by a binary search on the edge
  normals (:func:`pushplan.polygon.hull_width`) equals max − min of all vertices'
  projections;
- a corner whose facets are too short for the fingers at every tool rotation is refused
  before the tool-rotation search (triangle inequality: |M − N| ≤ λ_M + λ_N at rest): no
  orientation of any tool rotation puts both fingers on its facets;
- a corner's wedge test (the CoM strictly inside, §II) runs without building the corner,
  and agrees with the CoM's polar angle in the corner frame.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushplan.mechanics.guarantee import two_contact_positions
from pushplan.mechanics.stage3 import orientation_domain
from pushplan.part import Part
from pushplan.planning import plan_push
from pushplan.polygon import convex_hull, hull_width
from pushplan.tool import Tool

PAPER_TOOL = Tool((-28.5, -2.5), (29.4, -2.5))


def tombstone(n: int) -> Part:
    """A 100 mm wide plate with two square corners below and a half-disc of n − 2 vertices
    above (the shape of a flattened CAD arc)."""
    t = np.linspace(0.0, math.pi, n - 2)
    outline = np.vstack([[[-50.0, 0.0], [50.0, 0.0]],
                         np.c_[50 * np.cos(t), 40 + 50 * np.sin(t)]])
    x, y = outline[:, 0], outline[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cr = x * y1 - x1 * y
    a = cr.sum() / 2
    com = (float(((x + x1) * cr).sum() / (6 * a)), float(((y + y1) * cr).sum() / (6 * a)))
    return Part(outline, com=com, name=f"tombstone-{n}")


def random_outline(rng: np.random.Generator, n: int) -> np.ndarray:
    ang = np.sort(rng.uniform(0, 2 * math.pi, n))
    rad = rng.uniform(20, 60, n)
    return np.c_[rad * np.cos(ang), rad * np.sin(ang)]


@pytest.mark.parametrize("seed", range(6))
def test_hull_width_equals_brute_force(seed):
    rng = np.random.default_rng(seed)
    pts = random_outline(rng, int(rng.integers(3, 400)))
    if seed == 5:  # a fine arc: thousands of nearly collinear hull vertices
        t = np.linspace(0, math.pi, 3000)
        pts = np.c_[50 * np.cos(t), 40 + 50 * np.sin(t)]
    directions = np.concatenate([rng.uniform(-10, 10, 500),
                                 np.arange(-8, 9) * math.pi / 4])  # exact edge normals too
    proj = pts[:, 0] * np.cos(directions)[:, None] + pts[:, 1] * np.sin(directions)[:, None]
    brute = proj.max(axis=1) - proj.min(axis=1)
    got = hull_width(convex_hull(pts), directions)
    np.testing.assert_allclose(got, brute, rtol=1e-13, atol=1e-12)


def test_part_width_is_the_hull_width():
    part = tombstone(500)
    d = np.linspace(-math.pi, math.pi, 721)
    p = np.asarray(part.outline)
    proj = p[:, 0] * np.cos(d)[:, None] + p[:, 1] * np.sin(d)[:, None]
    np.testing.assert_allclose(part.width(d), proj.max(axis=1) - proj.min(axis=1),
                               rtol=1e-13, atol=1e-12)


@pytest.mark.parametrize("seed", range(8))
def test_wedge_test_agrees_with_the_polar_angle(seed):
    rng = np.random.default_rng(100 + seed)
    outline = random_outline(rng, int(rng.integers(5, 40)))
    part = Part(outline, com=tuple(rng.uniform(-15, 15, 2)))
    radius = float(rng.choice([0.0, 1.0, 3.0]))
    n_in = 0
    for pc in part.corners(finger_radius=radius):
        com_b = np.asarray(part.com) - pc.effective_vertex  # the CoM from C' in B
        along_m = part.vertices[pc.m_neighbour] - np.asarray(pc.vertex)
        polar = (math.atan2(com_b[1], com_b[0]) - math.atan2(along_m[1], along_m[0])) \
            % (2 * math.pi)
        expected = 0.0 < polar < pc.alpha and math.hypot(*com_b) > 0
        assert pc.com_inside_wedge == expected, (pc.source_index, polar, pc.alpha)
        n_in += expected
    assert 0 < n_in


@pytest.mark.parametrize("n,radius", [(300, 0.0), (300, 1.5), (60, 0.0)])
def test_short_facet_corners_cannot_hold_both_fingers(n, radius):
    """Every corner the planner calls facet-too-short: brute force over 91 tool rotations
    and every orientation of the stage-3 domain never puts both fingers on the facets."""
    part = tombstone(n)
    tool = Tool(PAPER_TOOL.finger_n, PAPER_TOOL.finger_m, finger_radius=radius)
    plan = plan_push(part, tool, (0.0, 0.0, 0.0), (1.0, 1.0, math.radians(3)), mu_contact=0.3)
    short = {r.corner_index for r in plan.ranking if r.status == "facet-too-short"}
    assert len(short) >= n - 6  # the arc's corners; the plate's corners are pushable
    assert plan.corner_index not in short  # a plate corner (ok with point fingers)
    assert plan.ok or radius > 0
    by_index = {pc.source_index: pc for pc in part.corners(radius)}
    gammas = np.linspace(-math.pi / 2, math.pi / 2, 91)
    for k in sorted(short)[:: max(1, len(short) // 40)]:
        pc = by_index[k]
        for g in gammas:
            t = tool.with_rotation(float(g))
            lo, hi = orientation_domain(pc.alpha, np.asarray(t.n), np.asarray(t.m))
            if not hi > lo:
                continue
            th = np.linspace(float(lo), float(hi), 200)
            lam_m, lam_n = two_contact_positions(th, pc.alpha, t.n, t.m)
            on_m = (lam_m >= pc.reach_m[0]) & (lam_m <= pc.reach_m[1])
            on_n = (lam_n >= pc.reach_n[0]) & (lam_n <= pc.reach_n[1])
            assert not np.any(on_m & on_n), (k, g)


def test_fine_and_coarse_arcs_push_the_same_corner():
    """The plate's square corners do not depend on how finely the arc is flattened: the
    plan's corner, γ and ϑ_f agree between 40 and 4,000 arc vertices (the CoM moves by
    the flattening error only, < 0.1 mm)."""
    coarse, fine = (plan_push(tombstone(n), PAPER_TOOL, (0.0, 0.0, 0.0),
                              (1.0, 1.0, math.radians(3)), mu_contact=0.3) for n in (42, 4002))
    assert coarse.ok and fine.ok
    # Vertex 0 or 1 (the plate's bottom corners) in both, the same one.
    assert coarse.corner_index == fine.corner_index in (0, 1)
    assert fine.gamma == pytest.approx(coarse.gamma, abs=math.radians(0.5))
    assert fine.theta_f == pytest.approx(coarse.theta_f, abs=math.radians(0.5))
