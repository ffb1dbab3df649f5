"""pushplan.polygon against independent references: shapely (GEOS) for areas, centroids,
containment and unions, brute-force sampling for distances, and the counting bounds of the
Hertel–Mehlhorn decomposition (at most 2r + 1 pieces for r reflex vertices, and at least one
piece per tooth of a comb)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushplan.errors import InputError
from pushplan.polygon import (
    area,
    centroid,
    convex_pieces,
    counter_clockwise,
    edge_distances,
    grid_points,
    is_convex,
    is_simple,
    orientation,
    outline_distance,
    point_in_polygon,
    point_segment_distance,
    segment_segment_distance,
    signed_area,
    signed_outline_distance,
)

shapely = pytest.importorskip("shapely")


def comb(teeth: int, *, width: float = 1.0, gap: float = 1.0, height: float = 10.0,
         base: float = 2.0) -> np.ndarray:
    """A comb: a base bar with ``teeth`` upright teeth, counter-clockwise (4 teeth + 2)."""
    pitch = width + gap
    right = teeth * pitch - gap
    pts = [(0.0, 0.0), (right, 0.0)]
    for i in range(teeth - 1, -1, -1):
        x0 = i * pitch
        x1 = x0 + width
        pts += [(x1, base + height), (x0, base + height)]
        if i > 0:
            pts += [(x0, base), (x0 - gap, base)]
    return np.array(pts)


def star(n: int, r_out: float = 10.0, r_in: float = 4.0) -> np.ndarray:
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    r = np.where(np.arange(n) % 2 == 0, r_out, r_in)
    return np.stack([r * np.cos(th), r * np.sin(th)], axis=-1)


def random_star_shaped(rng: np.random.Generator, n: int) -> np.ndarray:
    th = np.sort(rng.uniform(0.0, 2 * np.pi, n))
    r = rng.uniform(1.0, 10.0, n)
    return np.stack([r * np.cos(th), r * np.sin(th)], axis=-1)


def reflex_count(p: np.ndarray) -> int:
    e_in = p - np.roll(p, 1, axis=0)
    e_out = np.roll(p, -1, axis=0) - p
    return int(np.sum(e_in[:, 0] * e_out[:, 1] - e_in[:, 1] * e_out[:, 0] < 0))


SHAPES = {
    "L": np.array([(0, 0), (60, 0), (60, 15), (15, 15), (15, 50), (0, 50)], float),
    "comb-3": comb(3),
    "comb-50": comb(50),
    "star-40": star(40),
    "star-1000": star(1000),
}


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_area_centroid_and_orientation_match_shapely(name: str) -> None:
    p = SHAPES[name]
    ref = shapely.Polygon(p)
    assert float(signed_area(p)) == pytest.approx(ref.area, rel=1e-12)
    assert float(signed_area(p[::-1])) == pytest.approx(-ref.area, rel=1e-12)
    assert float(area(p[::-1])) == pytest.approx(ref.area, rel=1e-12)
    assert centroid(p) == pytest.approx([ref.centroid.x, ref.centroid.y], rel=1e-9, abs=1e-9)
    assert float(orientation(p)) == 1.0 and float(orientation(p[::-1])) == -1.0
    assert np.array_equal(counter_clockwise(p[::-1]), p[::-1][::-1])
    assert counter_clockwise(p) is p or np.array_equal(counter_clockwise(p), p)


def test_batched_area_is_each_polygons_area() -> None:
    polys = np.stack([star(40), star(40, 5.0, 1.0)[::-1]])
    got = signed_area(polys)
    assert got.shape == (2,)
    assert got[0] == pytest.approx(shapely.Polygon(polys[0]).area, rel=1e-12)
    assert got[1] == pytest.approx(-shapely.Polygon(polys[1]).area, rel=1e-12)


def test_counter_clockwise_refuses_degenerate_outlines() -> None:
    with pytest.raises(InputError):
        counter_clockwise([(0, 0), (1, 1)])
    with pytest.raises(InputError):
        counter_clockwise([(0, 0), (1, 1), (2, 2)])


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_point_in_polygon_matches_shapely_on_random_points(name: str) -> None:
    p = SHAPES[name]
    rng = np.random.default_rng(7)
    lo, hi = p.min(axis=0) - 1, p.max(axis=0) + 1
    pts = rng.uniform(lo, hi, size=(5000, 2))
    ref = shapely.contains_xy(shapely.Polygon(p), pts[:, 0], pts[:, 1])
    got = point_in_polygon(pts, p)
    assert got.shape == (5000,)
    assert np.array_equal(got, ref)
    # Batches: points (M, P, 2) against polygons (M, 1, n, 2).
    both = point_in_polygon(np.stack([pts, pts]), np.stack([p, p + 100.0])[:, None])
    assert np.array_equal(both[0], ref) and not both[1].any()


def _dense_outline(p: np.ndarray, per_edge: int = 4000) -> np.ndarray:
    t = np.linspace(0.0, 1.0, per_edge)[:, None, None]
    a, b = p, np.roll(p, -1, axis=0)
    return (a + t * (b - a)).reshape(-1, 2)


def test_distances_match_a_dense_sampling_of_the_edges() -> None:
    p = SHAPES["comb-3"]
    rng = np.random.default_rng(11)
    pts = rng.uniform(p.min(axis=0) - 3, p.max(axis=0) + 3, size=(300, 2))
    dense = _dense_outline(p)
    brute = np.min(np.hypot(*(pts[:, None, :] - dense[None]).transpose(2, 0, 1)), axis=1)
    spacing = np.max(np.hypot(*(np.roll(p, -1, axis=0) - p).T)) / 3999
    d = outline_distance(pts, p)
    assert np.all(d <= brute + 1e-12) and np.all(brute - d <= spacing)
    per_edge = edge_distances(pts, p)
    assert per_edge.shape == (300, len(p))
    assert np.array_equal(np.min(per_edge, axis=1), d)
    inside = shapely.contains_xy(shapely.Polygon(p), pts[:, 0], pts[:, 1])
    assert np.array_equal(signed_outline_distance(pts, p), np.where(inside, -d, d))
    # A degenerate segment is its point.
    assert float(point_segment_distance((3.0, 4.0), (0.0, 0.0), (0.0, 0.0))) == 5.0


def test_segment_distance_matches_sampling_and_crossings() -> None:
    rng = np.random.default_rng(2)
    p0, p1 = rng.uniform(-5, 5, (40, 2)), rng.uniform(-5, 5, (40, 2))
    a, b = rng.uniform(-5, 5, (30, 2)), rng.uniform(-5, 5, (30, 2))
    got = segment_segment_distance(p0, p1, a, b)
    t = np.linspace(0.0, 1.0, 801)[:, None]
    for i in range(0, 40, 7):
        s = p0[i] + t * (p1[i] - p0[i])
        for j in range(0, 30, 5):
            q = a[j] + t * (b[j] - a[j])
            brute = float(np.min(np.hypot(*(s[:, None] - q[None]).transpose(2, 0, 1))))
            crosses = shapely.LineString([p0[i], p1[i]]).crosses(shapely.LineString([a[j], b[j]]))
            assert got[i, j] == pytest.approx(0.0 if crosses else brute, abs=0.02)
            assert got[i, j] <= brute + 1e-12


def test_simplicity() -> None:
    assert is_simple(SHAPES["comb-50"])
    assert not is_simple([(0, 0), (1, 1), (1, 0), (0, 1)])


def _check_pieces(p: np.ndarray, pieces: list[np.ndarray], holes: tuple = ()) -> None:
    ref = shapely.Polygon(p, holes)
    for pc in pieces:
        assert float(signed_area(pc)) > 0  # counter-clockwise
        assert is_convex(pc)
        # Independently: a convex piece fills its own convex hull.
        sp = shapely.Polygon(pc)
        assert sp.convex_hull.area == pytest.approx(sp.area, rel=1e-9)
    assert sum(float(signed_area(pc)) for pc in pieces) == pytest.approx(ref.area, rel=1e-12)
    union = shapely.union_all([shapely.Polygon(pc) for pc in pieces])
    assert union.symmetric_difference(ref).area <= 1e-9 * ref.area
    rng = np.random.default_rng(5)
    pts = rng.uniform(p.min(axis=0) - 1, p.max(axis=0) + 1, size=(4000, 2))
    inside = shapely.contains_xy(ref, pts[:, 0], pts[:, 1])
    in_piece = np.any([point_in_polygon(pts, pc) for pc in pieces], axis=0)
    assert np.array_equal(inside, in_piece)


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_convex_pieces_tile_the_outline(name: str) -> None:
    p = SHAPES[name]
    for outline in (p, p[::-1]):  # either orientation
        pieces = convex_pieces(outline)
        _check_pieces(p, pieces)
        r = reflex_count(p)
        # Hertel–Mehlhorn: every diagonal left is essential at a reflex end, at most two per
        # reflex vertex; and a reflex vertex needs a diagonal (at least r/2 + 1 pieces).
        assert math.ceil(r / 2) + 1 <= len(pieces) <= 2 * r + 1


@pytest.mark.parametrize("teeth", [2, 5, 50])
def test_a_comb_needs_a_piece_per_tooth(teeth: int) -> None:
    pieces = convex_pieces(comb(teeth))
    _check_pieces(comb(teeth), pieces)
    assert teeth <= len(pieces) <= 4 * (teeth + 1)


def test_l_shape_and_convex_outlines() -> None:
    assert len(convex_pieces(SHAPES["L"])) == 2
    th = np.linspace(0.0, 2 * np.pi, 1000, endpoint=False)
    ellipse = np.stack([30 * np.cos(th), 10 * np.sin(th)], axis=-1)
    pieces = convex_pieces(ellipse[::-1])
    assert len(pieces) == 1 and np.array_equal(pieces[0], ellipse)


def test_random_star_shaped_polygons() -> None:
    rng = np.random.default_rng(13)
    for n in (5, 12, 60, 300):
        p = random_star_shaped(rng, n)
        if not is_simple(p):  # pragma: no cover - star-shaped about the origin
            continue
        pieces = convex_pieces(p)
        _check_pieces(p, pieces)
        assert len(pieces) <= 2 * reflex_count(p) + 1


def test_convex_pieces_with_holes() -> None:
    square = np.array([(0, 0), (10, 0), (10, 10), (0, 10)], float)
    holes = (np.array([(2, 2), (4, 2), (4, 4), (2, 4)], float),
             star(10, 2.0, 1.0) + (7.0, 7.0))
    pieces = convex_pieces(square, holes)
    _check_pieces(square, pieces, holes)


def test_grid_points_are_the_inside_cell_centres() -> None:
    p = SHAPES["comb-3"]
    h = 0.25
    pts = grid_points(p, h)
    ref = shapely.Polygon(p)
    assert np.all(shapely.contains_xy(ref, pts[:, 0], pts[:, 1]))
    # Brute force: every cell centre of the bounding box, kept if shapely says inside.
    lo, hi = p.min(axis=0), p.max(axis=0)
    cx = [lo[0] + h * (i + 0.5) for i in range(int((hi[0] - lo[0]) / h) + 1)]
    cy = [lo[1] + h * (j + 0.5) for j in range(int((hi[1] - lo[1]) / h) + 1)]
    every = np.array([(x, y) for y in cy for x in cx if x < hi[0] and y < hi[1]])
    inside = every[shapely.contains_xy(ref, every[:, 0], every[:, 1])]
    assert len(pts) == len(inside)
    assert len(pts) * h * h == pytest.approx(ref.area, rel=0.05)
