"""The part model: outlines, corners, frames, round fingers, mass elements."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushplan.errors import InputError
from pushplan.io import load_part_spec
from pushplan.part import MassElement, Part
from pushplan.reference import TABLE_I
from tests.conftest import EXAMPLES

RECT = [(0, 0), (80, 0), (80, 60), (0, 60)]


def test_either_vertex_order_gives_the_same_corners():
    ccw = Part(RECT, (30, 20))
    cw = Part(RECT[::-1], (30, 20))
    assert sorted(c.vertex for c in ccw.corners()) == sorted(c.vertex for c in cw.corners())
    assert cw.area > 0 and ccw.area > 0
    for c in cw.corners():
        # x_P along the M facet: the CoM is on its left (xi > 0), inside the wedge.
        assert c.corner.xi > 0 and math.degrees(c.alpha) == pytest.approx(90)
    assert cw.outline[0] == (0.0, 60.0) and cw.source_index == (0, 3, 2, 1)


def test_corner_frame_by_hand():
    p = Part(RECT, (30, 20))
    c = p.corner(1)  # vertex (80, 0): M facet up to (80, 60), N facet back to (0, 0)
    assert c.vertex == (80, 0) and c.m_neighbour == 2 and c.n_neighbour == 0
    assert c.length_m == pytest.approx(60) and c.length_n == pytest.approx(80)
    assert c.frame.theta == pytest.approx(math.pi / 2)
    # CoM (30, 20) seen from (80, 0) with x_P = +y and y_P = -x: (20, 50).
    assert c.com_p == pytest.approx((20.0, 50.0))
    assert c.to_body_frame(c.to_part_frame([5.0, 7.0])) == pytest.approx([5.0, 7.0])


def test_collinear_vertices_are_dropped_and_facets_kept_whole():
    p = Part([(0, 0), (40, 0), (80, 0), (80, 60), (0, 60)], (30, 20))
    assert len(p.outline) == 4 and p.corner(0).length_m == pytest.approx(80)


def test_non_convex_outline_lists_only_convex_vertices():
    L = Part([(0, 0), (80, 0), (80, 30), (30, 30), (30, 70), (0, 70)], (25, 25))
    idx = [c.index for c in L.corners()]
    assert 3 not in idx and len(idx) == 5
    with pytest.raises(InputError, match="convex vertex"):
        L.corner(3)


@pytest.mark.parametrize("bad, match", [
    ([(0, 0), (10, 10), (10, 0), (0, 10)], "simple polygon"),
    ([(0, 0), (10, 0)], "at least 3 vertices"),
    ([(0, 0), (10, 0), (20, 0)], "non-zero area"),
    ([(0, 0), (10, 0), (10, 0), (0, 10)], "different from the previous"),
    ([(0, 0), (10, 0), (0, 10), (0, 0)], "different from vertex 0"),
])
def test_bad_outlines(bad, match):
    with pytest.raises(InputError, match=match):
        Part(bad, (1, 1))


@pytest.mark.parametrize("n", [3, 4, 7])
@pytest.mark.parametrize("clockwise", [False, True])
def test_a_closing_vertex_is_a_repeated_vertex_named_by_its_index(n, clockwise):
    # docs/parts.md: "a repeated vertex is an error"; the outline closes by itself, so a
    # last vertex equal to the first is vertex n of an n-gon, whatever the order.
    ring = [(10 * math.cos(2 * math.pi * k / n), 10 * math.sin(2 * math.pi * k / n))
            for k in range(n)]
    ring = ring[::-1] if clockwise else ring
    Part(ring, (0.5, 0.5))  # the same outline, not closed: fine
    with pytest.raises(InputError) as info:
        Part([*ring, ring[0]], (0.5, 0.5))
    assert info.value.field == f"outline[{n}]"
    assert info.value.value == pytest.approx(list(ring[0]))
    # A vertex within rounding of the first (a CAD export's closing point) is the same.
    near = (ring[0][0] + 1e-12, ring[0][1])
    with pytest.raises(InputError, match=rf"^outline\[{n}\]: expected a vertex different"):
        Part([*ring, near], (0.5, 0.5))


def test_com_must_be_strictly_inside():
    with pytest.raises(InputError, match="strictly inside"):
        Part(RECT, (90, 10))
    with pytest.raises(InputError, match="strictly inside"):
        Part(RECT, (80, 10))  # on the boundary


@pytest.mark.parametrize("alpha_deg", [60.0, 90.0, 120.0])
def test_round_finger_effective_corner_is_the_offset_facets_intersection(alpha_deg):
    # Independent: intersect the two facets moved outwards by r, in the body frame.
    a = math.radians(alpha_deg)
    outline = [(0, 0), (100, 0), (100, 90), (90 * math.cos(a) * 1.0, 90 * math.sin(a))]
    if alpha_deg > 90:
        outline = [(0, 0), (100, 0), (100, 90), (-40, 90), (80 * math.cos(a), 80 * math.sin(a))]
    part = Part(outline, (30, 30))
    r = 2.5
    pc = part.corner(0, r)
    # Offset M facet: y = -r. Offset N facet: points p with n_N . p = -r, n_N = (sin a, -cos a).
    A = np.array([[0.0, 1.0], [math.sin(a), -math.cos(a)]])
    cprime = np.linalg.solve(A, [-r, -r])
    assert pc.effective_vertex == pytest.approx(tuple(cprime))
    t = np.array([30.0, 30.0]) - cprime
    assert pc.corner.com == pytest.approx(tuple(t))
    assert pc.reach_m[0] == pytest.approx(r / math.tan(a / 2))
    assert pc.point_corner.com == pytest.approx((30.0, 30.0))


def test_mass_elements_by_decomposition():
    # Body 100 x 80 (density 0.01), a hole r = 5 at (20, 20), a 50 g weight at (70, 60).
    part = Part.from_mass([(0, 0), (100, 0), (100, 80), (0, 80)],
                          areal_density=0.01, holes=(((20.0, 20.0), 5.0),),
                          weights=(MassElement((70.0, 60.0), 50.0, 5.0),))
    m_body, m_hole = 80.0, 0.01 * math.pi * 25
    expected = (m_body * np.array([50, 40]) - m_hole * np.array([20, 20]) + 50 * np.array(
        [70, 60])) / (m_body - m_hole + 50)
    assert part.com == pytest.approx(tuple(expected))
    assert part.mass == pytest.approx(m_body - m_hole + 50)
    with pytest.raises(InputError, match="mass > 0"):
        MassElement((1, 1), -5.0)


@pytest.mark.parametrize("row", TABLE_I, ids=lambda r: f"row{r.row}")
def test_paper_parts_reproduce_table_I_centres_of_mass(row):
    # Balorda & Bajd 1994, Table I: (eta_T, xi_T) of each row from body + 50 g in one hole.
    spec = load_part_spec(EXAMPLES / "parts" / f"paper-alpha{row.alpha_deg:g}-row{row.row}.yaml")
    pc = spec.part.corner(spec.corner or 0)
    assert math.degrees(pc.alpha) == pytest.approx(row.alpha_deg)
    assert pc.com_p == pytest.approx((row.eta_mm, row.xi_mm), abs=1e-3)
    assert len(spec.part.holes) == 3 and spec.part.weights[0].mass == 50.0
    # Every hole lies inside the part.
    from pushplan.polygon import point_in_polygon

    assert np.all(point_in_polygon(np.array([h[0] for h in spec.part.holes]),
                                   spec.part.vertices))
