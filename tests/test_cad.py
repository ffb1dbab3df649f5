"""Parts from CAD (pushplan.cad, ``pushplan import``): drawings made here with ezdxf, SVG text
and trimesh, each checked against an independent formula: the circular segment's area and
centroid, shapely's area and centroid, the prism's volume, hand-written transforms."""

from __future__ import annotations

import importlib.util
import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

ezdxf = pytest.importorskip("ezdxf")
trimesh = pytest.importorskip("trimesh")
shapely = pytest.importorskip("shapely")

from pushplan.cad import Drawing, drawing_part, read_drawing  # noqa: E402
from pushplan.cli import main  # noqa: E402
from pushplan.io import load_part_spec, load_tool  # noqa: E402
from pushplan.planning import plan_push, plan_to_json  # noqa: E402
from tests.conftest import EXAMPLES  # noqa: E402

DRAWINGS = EXAMPLES / "drawings"
TOOL = EXAMPLES / "tools" / "paper-tool.yaml"


def _make_drawings() -> Any:
    spec = importlib.util.spec_from_file_location("make_drawings",
                                                  DRAWINGS / "make_drawings.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _numbers(x: Any, path: str = "") -> dict[str, float]:
    """Every number of a JSON document by its path."""
    if isinstance(x, dict):
        return {k: v for key, val in x.items() for k, v in _numbers(val, f"{path}.{key}").items()}
    if isinstance(x, list):
        return {k: v for i, val in enumerate(x) for k, v in _numbers(val, f"{path}[{i}]").items()}
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return {}
    return {path: float(x)}


def _largest_difference(a: Any, b: Any) -> float:
    na, nb = _numbers(a), _numbers(b)
    assert na.keys() == nb.keys()
    return max((abs(na[k] - nb[k]) for k in na if math.isfinite(na[k])), default=0.0)


# --------------------------------------------------------------------------- the example


def test_example_dxf_is_its_typed_part_to_1e9_mm_and_plans_the_same(tmp_path: Path,
                                                                      capsys: Any) -> None:
    # Must show: DXF -> part -> plan on the example drawing matches the same part typed in
    # YAML to 1e-9 mm, both read directly and through `pushplan import`.
    typed = load_part_spec(DRAWINGS / "sheet-bracket.yaml").part
    direct = load_part_spec(DRAWINGS / "sheet-bracket.dxf").part
    out = tmp_path / "bracket.yaml"
    assert main(["import", str(DRAWINGS / "sheet-bracket.dxf"), "--density", "0.011775",
                 "-o", str(out)]) == 0
    imported = load_part_spec(out).part
    text = out.read_text()
    assert text.startswith("# Imported by pushplan import from sheet-bracket.dxf (DXF, units "
                           "mm")
    for part in (direct, imported):
        assert np.max(np.abs(np.subtract(part.outline, typed.outline))) <= 1e-9
        assert np.max(np.abs(np.subtract(part.com, typed.com))) <= 1e-9
        assert len(part.holes) == 3
        assert np.max(np.abs(np.subtract([[*c, r] for c, r in part.holes],
                                          [[*c, r] for c, r in typed.holes]))) <= 1e-9
    assert imported.mass == pytest.approx(typed.mass, rel=1e-12)
    tool = load_tool(TOOL).tool
    plans = [plan_to_json(plan_push(p, tool, (200.0, 100.0, math.radians(10.0)),
                                    (1.0, 1.0, math.radians(3.0)), mu_contact=0.3))
             for p in (typed, direct, imported)]
    assert plans[0]["status"] == "ok"
    assert _largest_difference(plans[0], plans[1]) <= 1e-9
    assert _largest_difference(plans[0], plans[2]) <= 1e-9
    # The command line: the same plan from the typed file, the drawing and the imported file.
    capsys.readouterr()
    shown = []
    for part_file in (DRAWINGS / "sheet-bracket.yaml", DRAWINGS / "sheet-bracket.dxf", out):
        assert main(["plan", str(part_file), "--tool", str(TOOL), "--pose", "200,100,10",
                     "--uncertainty", "1,1,3", "--analytic", "--no-verify", "--json"]) == 0
        shown.append(json.loads(capsys.readouterr().out))
    assert _largest_difference(shown[0], shown[1]) <= 1e-9
    assert _largest_difference(shown[0], shown[2]) <= 1e-9


def test_example_svg_and_stl_are_their_drawn_parts() -> None:
    # cover-plate.svg: 150 x 100 mm (y flipped up), right corners rounded r = 10, a 20 x 10
    # notch, a hole r = 8 at (100, -50); the CoM by the circular segment's formula.
    svg = read_drawing(DRAWINGS / "cover-plate.svg")
    # A fillet removes the corner square (r x r) less a quarter disc; that piece's centroid
    # lies e from the corner along both edges (the square's at r/2, the quarter disc's at
    # r - 4r/(3π)).
    r = 10.0
    quarter = r * r * (1.0 - math.pi / 4.0)
    e = (r * r * r / 2.0 - math.pi * r * r / 4.0 * (r - 4.0 * r / (3.0 * math.pi))) / quarter
    pieces = [(150.0 * 100.0, (75.0, -50.0)), (-quarter, (150.0 - e, -e)),
              (-quarter, (150.0 - e, -100.0 + e)), (-200.0, (70.0, -95.0)),
              (-math.pi * 64.0, (100.0, -50.0))]
    area = sum(a for a, _ in pieces)
    exact = np.sum([a * np.asarray(c) for a, c in pieces], axis=0) / area
    part = drawing_part(svg)
    assert 0 < svg.com_bound <= 0.05
    assert np.hypot(*(np.asarray(part.com) - exact)) <= svg.com_bound
    assert part.holes == (((100.0, -50.0), 8.0),) or \
        np.allclose([*part.holes[0][0], part.holes[0][1]], [100, -50, 8], atol=1e-9)
    # wedge-block.stl: a trapezoid less a 48-gon hole, extruded 10 mm: the volume is the
    # prism's, the CoM the section's centroid (shapely), the outline the trapezoid.
    # An STL stores single-precision floats: agreement to their precision (1e-7 relative).
    stl = read_drawing(DRAWINGS / "wedge-block.stl")
    shape = shapely.Polygon([(0, 0), (80, 0), (70, 50), (10, 50)]).difference(
        shapely.Point(40, 20).buffer(6, quad_segs=12))
    assert stl.volume == pytest.approx(shape.area * 10.0, rel=1e-6)
    assert np.allclose(stl.com, (shape.centroid.x, shape.centroid.y), atol=1e-5)
    outline = shapely.Polygon(stl.outline)
    assert outline.symmetric_difference(shapely.Polygon(shape.exterior)).area <= 1e-4
    assert stl.height == pytest.approx(10.0) and stl.finger_height == pytest.approx(5.0)


# --------------------------------------------------------------------------- DXF


def _segment(centre: Any, radius: float, a0: float, sweep: float) -> tuple[float, FloatPair]:
    """The circular segment between an arc and its chord: area r²/2 (θ − sin θ), centroid
    4 r sin³(θ/2) / (3 (θ − sin θ)) from the centre on the bisector."""
    theta = abs(sweep)
    area = radius * radius / 2.0 * (theta - math.sin(theta))
    dist = 4.0 * radius * math.sin(theta / 2.0) ** 3 / (3.0 * (theta - math.sin(theta)))
    mid = a0 + sweep / 2.0
    return area, (centre[0] + dist * math.cos(mid), centre[1] + dist * math.sin(mid))


FloatPair = tuple[float, float]


def _sheet_metal(path: Path, *, unit_code: int = 4, scale: float = 1.0, order: Any = None,
                 layer: str = "CUT") -> None:
    """A 160 x 100 plate: fillets r = 12 at (160, 0) and (160, 100), a semicircular notch
    r = 15 in the top edge at x = 80, round holes r = 6 at (30, 30), (30, 70) and a slot
    (an obround LWPOLYLINE with bulges) from x = 100 to 130 at y = 40, width 10. The
    outline is a chain of LINEs and ARCs, shuffled and some reversed by ``order``."""
    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = unit_code
    msp = doc.modelspace()
    s = scale
    at = {"layer": layer}
    entities = [
        ("line", (0, 0), (148, 0)),
        ("arc", (148, 12), 12, 270, 360),
        ("line", (160, 88), (160, 12)),  # reversed
        ("arc", (148, 88), 12, 0, 90),
        ("line", (148, 100), (95, 100)),
        ("arc", (80, 100), 15, 180, 360),  # the notch, below the top edge
        ("line", (0, 100), (65, 100)),  # reversed
        ("line", (0, 100), (0, 0)),
    ]
    for k in order if order is not None else range(len(entities)):
        e = entities[k]
        if e[0] == "line":
            msp.add_line((e[1][0] * s, e[1][1] * s), (e[2][0] * s, e[2][1] * s), dxfattribs=at)
        else:
            msp.add_arc((e[1][0] * s, e[1][1] * s), e[2] * s, e[3], e[4], dxfattribs=at)
    msp.add_circle((30 * s, 30 * s), 6 * s, dxfattribs=at)
    msp.add_circle((30 * s, 70 * s), 6 * s, dxfattribs=at)
    msp.add_lwpolyline([(100 * s, 35 * s, 0), (130 * s, 35 * s, 1), (130 * s, 45 * s, 0),
                        (100 * s, 45 * s, 1)], format="xyb", close=True, dxfattribs=at)
    doc.saveas(path)


def _sheet_metal_exact() -> tuple[float, np.ndarray, float]:
    """The drawn (curved) sheet-metal part's area, CoM and curved boundary length."""
    chord = shapely.Polygon([(0, 0), (148, 0), (160, 12), (160, 88), (148, 100), (95, 100),
                             (65, 100), (0, 100)])
    pieces: list[tuple[float, FloatPair]] = [(chord.area, (chord.centroid.x,
                                                            chord.centroid.y))]
    pieces.append(_segment((148, 12), 12, math.radians(270), math.pi / 2))  # convex: +
    pieces.append(_segment((148, 88), 12, 0.0, math.pi / 2))
    a, c = _segment((80, 100), 15, math.pi, math.pi)  # concave: the semicircle out
    pieces.append((-a, c))
    pieces += [(-math.pi * 36, (30, 30)), (-math.pi * 36, (30, 70))]
    slot = [(300.0, (115.0, 40.0)), *_slot_ends()]
    pieces += [(-ar, ce) for ar, ce in slot]
    area = sum(ar for ar, _ in pieces)
    com = np.sum([ar * np.asarray(ce) for ar, ce in pieces], axis=0) / area
    curved = 2 * (12 * math.pi / 2) + 15 * math.pi + 2 * 5 * math.pi
    return area, com, curved


def _slot_ends() -> list[tuple[float, FloatPair]]:
    # Half discs r = 5 at x = 130 (bulging +x) and x = 100 (bulging −x).
    right = _segment((130, 40), 5, -math.pi / 2, math.pi)
    left = _segment((100, 40), 5, math.pi / 2, math.pi)
    return [right, left]


@pytest.mark.parametrize("tol", [0.01, 0.001])
def test_sheet_metal_part_with_arcs_and_holes(tmp_path: Path, tol: float) -> None:
    path = tmp_path / "plate.dxf"
    _sheet_metal(path, order=[5, 2, 7, 0, 3, 6, 1, 4])
    dr = read_drawing(path, chord_tol=tol)
    part = drawing_part(dr)
    area, exact, curved = _sheet_metal_exact()
    # Holes: the two CIRCLEs are the part's round holes; the slot a cut-out.
    assert sorted(part.holes) == [((30.0, 30.0), 6.0), ((30.0, 70.0), 6.0)]
    assert len(dr.cutouts) == 1
    # The flattened area is within tol times the curved length of the drawn one, and the
    # CoM within the bound of docs/cad.md, which is itself small.
    flat = shapely.Polygon(dr.outline, [dr.cutouts[0]]).area - 2 * math.pi * 36
    assert abs(flat - area) <= tol * curved
    err = float(np.hypot(*(np.asarray(part.com) - exact)))
    assert err <= dr.com_bound
    assert dr.com_bound <= 40 * tol
    # Every vertex lies on the drawn boundary, every chord within tol of its arc and not
    # needlessly short (its sagitta at least a quarter of tol).
    arcs = [((148, 12), 12), ((148, 88), 12), ((80, 100), 15)]
    on_line = shapely.LineString([(0, 0), (148, 0)]).union(shapely.MultiLineString(
        [[(160, 12), (160, 88)], [(148, 100), (95, 100)], [(65, 100), (0, 100)],
         [(0, 100), (0, 0)]]))
    pts = np.asarray(dr.outline)
    sagittas = []
    for k, p in enumerate(pts):
        q = pts[(k + 1) % len(pts)]
        on_arc = [(c, r) for c, r in arcs if abs(np.hypot(*(p - c)) - r) <= 1e-9 and
                  abs(np.hypot(*(q - c)) - r) <= 1e-9]
        if on_arc:
            c, r = on_arc[0]
            sagittas.append(r - float(np.hypot(*((p + q) / 2 - c))))
        else:
            assert on_line.distance(shapely.Point(p)) <= 1e-9, p
    assert len(sagittas) >= 6
    assert max(sagittas) <= tol * (1 + 1e-9)
    assert min(sagittas) >= tol / 4


def test_inches_and_units_option_give_the_same_part(tmp_path: Path) -> None:
    mm, inch, unitless = tmp_path / "mm.dxf", tmp_path / "in.dxf", tmp_path / "none.dxf"
    _sheet_metal(mm)
    _sheet_metal(inch, unit_code=1, scale=1 / 25.4)
    _sheet_metal(unitless, unit_code=0)
    ref = drawing_part(read_drawing(mm))
    for other in (drawing_part(read_drawing(inch)),
                  drawing_part(read_drawing(unitless, units="mm")),
                  drawing_part(read_drawing(mm, units="mm"))):
        assert np.max(np.abs(np.subtract(other.outline, ref.outline))) <= 1e-9
        assert np.max(np.abs(np.subtract(other.com, ref.com))) <= 1e-9
    dr = read_drawing(inch, units="cm")  # --units over $INSUNITS, with a warning
    assert any("$INSUNITS says in" in w for w in dr.warnings)
    assert shapely.Polygon(dr.outline).bounds[2] == pytest.approx(160 / 25.4 * 10)


def test_bulged_polyline_outline_and_chain_directions(tmp_path: Path) -> None:
    # A stadium (two semicircles of radius 20 on a 60 mm chord), drawn clockwise with
    # negative bulges (a bulge belongs to the segment that starts at its vertex): area
    # π r² + 2 r L, CoM at its centre; the outline keeps the drawn first vertex.
    doc = ezdxf.new()
    doc.header["$INSUNITS"] = 4
    doc.modelspace().add_lwpolyline([(0, 0, -1), (0, 40, 0), (60, 40, -1), (60, 0, 0)],
                                    format="xyb", close=True)
    path = tmp_path / "stadium.dxf"
    doc.saveas(path)
    dr = read_drawing(path)
    assert dr.outline[0] == (0.0, 0.0)
    poly = shapely.Polygon(dr.outline)
    exact = math.pi * 400 + 2 * 20 * 60
    assert 0 <= exact - poly.area <= 0.01 * 2 * math.pi * 20  # inscribed chords
    # with its curves bulging outwards (to x < 0 and x > 60)
    assert poly.bounds[0] == pytest.approx(-20, abs=0.01)
    assert poly.bounds[2] == pytest.approx(80, abs=0.01)
    assert np.allclose(drawing_part(dr).com, (30, 20), atol=1e-9)


def test_spline_and_ellipse_are_flattened_within_the_tolerance(tmp_path: Path) -> None:
    # An ellipse (a = 40, b = 25) as the outline and a closed spline hole: the area is
    # π a b within tol · perimeter.
    doc = ezdxf.new()
    doc.header["$INSUNITS"] = 4
    msp = doc.modelspace()
    msp.add_ellipse((50, 50), major_axis=(40, 0), ratio=25 / 40)
    msp.add_spline([(40, 45), (45, 40), (55, 42), (58, 50), (50, 58), (42, 55)]).closed = True
    path = tmp_path / "ellipse.dxf"
    doc.saveas(path)
    dr = read_drawing(path, chord_tol=0.005)
    perimeter = math.pi * (3 * 65 - math.sqrt((3 * 40 + 25) * (40 + 3 * 25)))  # Ramanujan
    assert abs(shapely.Polygon(dr.outline).area - math.pi * 40 * 25) <= 0.005 * perimeter
    assert len(dr.cutouts) == 1 and dr.holes == ()


def test_layer_picks_the_outline_and_blocks_are_read(tmp_path: Path) -> None:
    # A title frame on layer FRAME around the part on layer CUT: without --layer the frame
    # would be the outline (and the part an island), with --layer CUT the part is read.
    path = tmp_path / "framed.dxf"
    _sheet_metal(path)
    doc = ezdxf.readfile(path)
    doc.modelspace().add_lwpolyline([(-50, -50), (250, -50), (250, 200), (-50, 200)],
                                    close=True, dxfattribs={"layer": "FRAME"})
    doc.saveas(path)
    with pytest.raises(ValueError, match="pick the outline's with --layer"):
        read_drawing(path)
    dr = read_drawing(path, layer="cut")  # layer names: any case
    assert shapely.Polygon(dr.outline).bounds == pytest.approx((0, 0, 160, 100), abs=1e-9)
    # The same part as a block reference (INSERT), moved by (10, 5).
    doc = ezdxf.new()
    doc.header["$INSUNITS"] = 4
    block = doc.blocks.new("PLATE")
    block.add_lwpolyline([(0, 0), (80, 0), (80, 50), (0, 50)], close=True)
    block.add_circle((20, 20), 5)
    doc.modelspace().add_blockref("PLATE", (10, 5))
    doc.saveas(tmp_path / "block.dxf")
    part = drawing_part(read_drawing(tmp_path / "block.dxf"))
    assert part.holes == (((30.0, 25.0), 5.0),)
    assert part.outline[0] == (10.0, 5.0)


# --------------------------------------------------------------------------- SVG


SVG = """<svg xmlns="http://www.w3.org/2000/svg" width="150mm" height="100mm"
  viewBox="0 0 300 200">
  <g transform="translate(20 30) rotate(30)">
    <g transform="scale(2)">
      <path id="outline" d="M 0 0 L 60 0 A 10 10 0 0 1 70 10 L 70 40 C 60 50 20 50 0 40 Z"/>
      <circle id="bore" cx="20" cy="20" r="5"/>
    </g>
  </g>
</svg>
"""


def _svg_to_mm(x: float, y: float) -> np.ndarray:
    """The SVG's own transform, written out: scale(2), then rotate(30), translate(20, 30);
    the viewBox is 300 user units over 150 mm (0.5 mm each); y up."""
    c, s = math.cos(math.radians(30)), math.sin(math.radians(30))
    u, v = 2 * x, 2 * y
    px, py = 20 + c * u - s * v, 30 + s * u + c * v
    return np.array([0.5 * px, -0.5 * py])


def test_svg_with_transforms_viewbox_arcs_and_beziers(tmp_path: Path) -> None:
    path = tmp_path / "part.svg"
    path.write_text(SVG)
    dr = read_drawing(path)
    pts = np.asarray(dr.outline)
    for corner in [(0, 0), (60, 0), (70, 10), (70, 40), (0, 40)]:
        assert np.min(np.hypot(*(pts - _svg_to_mm(*corner)).T)) <= 1e-9, corner
    (centre, radius), = dr.holes
    assert np.allclose(centre, _svg_to_mm(20, 20), atol=1e-9)
    assert radius == pytest.approx(5 * 2 * 0.5, abs=1e-9)
    # The CoM against a far finer flattening by shapely (the arc by its buffer, the cubic
    # by 20,000 points of its Bernstein form), in the file's own units, then mapped.
    t = np.linspace(0, 1, 20_001)[:, None]
    p0, p1, p2, p3 = (np.array(q, float) for q in ((70, 40), (60, 50), (20, 50), (0, 40)))
    cubic = (1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t ** 2 * p2 + \
        t ** 3 * p3
    a = np.linspace(-math.pi / 2, 0, 5001)
    arc = np.column_stack([60 + 10 * np.cos(a), 10 + 10 * np.sin(a)])
    fine = shapely.Polygon(np.vstack([[(0, 0)], arc, cubic])).difference(
        shapely.Point(20, 20).buffer(5, quad_segs=4000))
    exact = _svg_to_mm(fine.centroid.x, fine.centroid.y)
    part = drawing_part(dr)
    assert np.hypot(*(np.asarray(part.com) - exact)) <= dr.com_bound + 1e-6
    assert abs(shapely.Polygon(dr.outline).area - 0.25 * 4 * shapely.Polygon(
        np.vstack([[(0, 0)], arc, cubic])).area) <= 0.01 * shapely.Polygon(dr.outline).length


# --------------------------------------------------------------------------- meshes


def _prism(shape: Any, height: float) -> Any:
    prism: Any = _make_drawings().prism
    return prism(shape, height)


def test_extruded_stl_rests_on_its_largest_face_anywhere_in_space(tmp_path: Path,
                                                                   rng: Any) -> None:
    # An L-shaped plate (2 mm thick, a hole) extruded, turned and moved at random: it rests
    # on its largest face (the bottom or the top), its outline the L (up to a rigid
    # motion: area, perimeter, distances CoM-vertices), its CoM the section's centroid,
    # its volume area x height.
    shape = shapely.Polygon([(0, 0), (90, 0), (90, 30), (30, 30), (30, 70), (0, 70)]).difference(
        shapely.Point(15, 15).buffer(5, quad_segs=8))
    mesh = _prism(shape, 2.0)
    turn = trimesh.transformations.random_rotation_matrix(rng.random(3))
    turn[:3, 3] = rng.normal(0, 50, 3)
    mesh.apply_transform(turn)
    path = tmp_path / "l.stl"
    mesh.export(path)
    dr = read_drawing(path)  # single precision, turned: agreement to 1e-6
    assert dr.volume == pytest.approx(shape.area * 2.0, rel=1e-6)
    assert dr.height == pytest.approx(2.0, abs=1e-5)
    outline = shapely.Polygon(dr.outline)
    assert outline.area == pytest.approx(shapely.Polygon(shape.exterior).area, rel=1e-6)
    assert outline.length == pytest.approx(shape.exterior.length, rel=1e-6)
    exact = np.array([shape.centroid.x, shape.centroid.y])
    want = sorted(np.hypot(*(np.asarray(shape.exterior.coords[:-1]) - exact).T))
    got = sorted(np.hypot(*(np.asarray(dr.outline) - np.asarray(dr.com)).T))
    got = [g for g in got if min(abs(g - w) for w in want) <= 1e-4]
    assert len(got) >= 6  # the L's six corners (the section may add points on its edges)
    assert not any("section changes" in w for w in dr.warnings)


def test_rest_face_normal_and_index(tmp_path: Path) -> None:
    # A 40 x 30 x 10 box resting on its 30 x 10 face (normal -x): the outline is 30 x 10
    # (as seen from +z after the turn), the CoM its centre.
    box = trimesh.creation.box((40, 30, 10))
    path = tmp_path / "box.stl"
    box.export(path)
    dr = read_drawing(path, rest_face="-1,0,0")
    b = shapely.Polygon(dr.outline).bounds
    assert sorted([b[2] - b[0], b[3] - b[1]]) == pytest.approx([10, 30])
    assert dr.height == pytest.approx(40)
    assert np.allclose(dr.com, ((b[0] + b[2]) / 2, (b[1] + b[3]) / 2), atol=1e-9)
    # By a triangle's index: the face whose normal is -x.
    face = int(np.flatnonzero(np.isclose(box.face_normals[:, 0], -1))[0])
    by_index = read_drawing(path, rest_face=str(face))
    assert by_index.outline == dr.outline
    # Default: the largest flat face, 40 x 30.
    b = shapely.Polygon(read_drawing(path).outline).bounds
    assert sorted([b[2] - b[0], b[3] - b[1]]) == pytest.approx([30, 40])


def test_frustum_section_at_the_finger_height_and_a_warning(tmp_path: Path) -> None:
    # A square frustum, 40 at the base and 20 at the top, 10 high: the section at h is a
    # square of side 40 - 2 h, the CoM over the centre; its section changes with h.
    base = np.array([[-20, -20, 0], [20, -20, 0], [20, 20, 0], [-20, 20, 0]], float)
    top = np.array([[-10, -10, 10], [10, -10, 10], [10, 10, 10], [-10, 10, 10]], float)
    mesh = trimesh.convex.convex_hull(np.vstack([base, top]))
    path = tmp_path / "frustum.ply"
    mesh.export(path)
    for h, side in ((None, 30.0), (2.5, 35.0)):
        dr = read_drawing(path, finger_height=h)
        assert shapely.Polygon(dr.outline).area == pytest.approx(side * side, rel=1e-9)
        assert np.allclose(dr.com, (0, 0), atol=1e-9)
        assert any("section changes over the part's height" in w for w in dr.warnings)
    # V = h/3 (A1 + A2 + sqrt(A1 A2))
    assert dr.volume == pytest.approx(10 / 3 * (1600 + 400 + 800), rel=1e-9)


# --------------------------------------------------------------------------- the command


def test_import_writes_a_part_file_naming_its_source(tmp_path: Path, capsys: Any) -> None:
    path = tmp_path / "plate.dxf"
    _sheet_metal(path)
    out = tmp_path / "plate.yaml"
    assert main(["import", str(path), "-o", str(out)]) == 0
    err = capsys.readouterr().err
    assert f"{out}:" in err and "from plate.dxf" in err
    text = out.read_text()
    assert text.startswith("# Imported by pushplan import from plate.dxf (DXF, units mm, "
                           "chord tolerance 0.01 mm).\n")
    assert "#   cut-out LWPOLYLINE #" in text and "round holes (in com_mm" in text
    spec = load_part_spec(out)
    dr = read_drawing(path)
    assert spec.part.com == drawing_part(dr).com  # the file's CoM is the drawing's
    # No overwriting without --force; with it, the mass form when only round holes.
    before = out.read_bytes()
    assert main(["import", str(DRAWINGS / "sheet-bracket.dxf"), "-o", str(out)]) == 2
    assert "--output" in capsys.readouterr().err and out.read_bytes() == before
    assert main(["import", str(DRAWINGS / "sheet-bracket.dxf"), "--mass-g", "100", "-o",
                 str(out), "--force"]) == 0
    part = load_part_spec(out).part
    assert part.mass == pytest.approx(100.0, rel=1e-12) and len(part.holes) == 3
    # Without -o the part file goes to the standard output.
    capsys.readouterr()
    assert main(["import", str(DRAWINGS / "cover-plate.svg")]) == 0
    assert capsys.readouterr().out.startswith("# Imported by pushplan import from "
                                              "cover-plate.svg (SVG")


def test_drawing_is_a_frozen_result() -> None:
    dr = read_drawing(DRAWINGS / "sheet-bracket.dxf")
    assert isinstance(dr, Drawing)
    with pytest.raises(AttributeError):
        dr.name = "x"  # type: ignore[misc]


def test_plan_of_a_yaml_part_imports_no_cad_library(tmp_path: Path) -> None:
    # The CAD libraries load only for drawings: `plan` of a YAML part imports none, `plan`
    # of a DXF does.
    code = ("import sys; from pushplan.cli import main\n"
            "args = ['--tool', {tool!r}, '--pose', '200,100,10', '--uncertainty', '1,1,3',"
            " '--analytic', '--no-verify', '--json']\n"
            "assert main(['plan', {part!r}, *args]) == 0\n"
            "cad = ('ezdxf', 'trimesh', 'svgelements', 'shapely')\n"
            "assert not [m for m in cad if m in sys.modules], sys.modules.keys()\n"
            "assert main(['plan', {dxf!r}, *args]) == 0\n"
            "assert 'ezdxf' in sys.modules and 'shapely' in sys.modules\n")
    proc = subprocess.run([sys.executable, "-c", code.format(
        tool=str(TOOL), part=str(DRAWINGS / "sheet-bracket.yaml"),
        dxf=str(DRAWINGS / "sheet-bracket.dxf"))], capture_output=True, text=True,
        cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr


def test_arcs_of_one_circle_make_a_round_hole_and_centre_lines_are_skipped(tmp_path: Path,
                                                                         ) -> None:
    # Two ARCs of one circle (a hole drawn in halves) are a round hole; a cross of centre
    # lines on their own layer is skipped with a warning; on the outline's layer it would be
    # an open chain.
    doc = ezdxf.new()
    doc.header["$INSUNITS"] = 4
    msp = doc.modelspace()
    msp.add_lwpolyline([(0, 0), (80, 0), (80, 50), (0, 50)], close=True)
    msp.add_arc((30, 25), 6, 0, 180)
    msp.add_arc((30, 25), 6, 180, 360)
    msp.add_line((20, 25), (40, 25), dxfattribs={"layer": "CENTER"})
    path = tmp_path / "halves.dxf"
    doc.saveas(path)
    dr = read_drawing(path)
    assert dr.holes == (((30.0, 25.0), 6.0),) and dr.cutouts == ()
    assert any("CENTER" in w and "skipped" in w for w in dr.warnings)
    # The plate's CoM: (A G − π a² h) / (A − π a²).
    a, h = 80 * 50, math.pi * 36
    assert np.allclose(drawing_part(dr).com, ((a * 40 - h * 30) / (a - h), 25), atol=1e-12)


def test_svg_use_nested_layers_and_elliptical_arcs(tmp_path: Path) -> None:
    # A plate copied by <use> inside the group "parts" (nested in "sheet"): --layer of
    # either group reads it; its ellipse hole (two elliptical arcs, a = 8, b = 4) is a
    # cut-out whose flattened area is within tol · perimeter of π a b.
    path = tmp_path / "use.svg"
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"'
        ' width="100mm" height="100mm" viewBox="0 0 100 100">'
        '<defs><rect id="plate" x="0" y="0" width="60" height="40"/></defs>'
        '<g id="sheet"><g id="parts"><use xlink:href="#plate" x="10" y="10"/>'
        '<path id="ellipse" d="M 22 30 A 8 4 0 0 1 38 30 A 8 4 0 0 1 22 30 Z"/></g></g>'
        '<g id="notes"><rect x="0" y="0" width="1" height="1"/></g></svg>')
    for layer in ("sheet", "parts"):
        dr = read_drawing(path, layer=layer)
        assert shapely.Polygon(dr.outline).bounds == pytest.approx((10, -50, 70, -10))
        (cut,) = dr.cutouts
        perimeter = math.pi * (3 * 12 - math.sqrt((3 * 8 + 4) * (8 + 3 * 4)))
        assert abs(shapely.Polygon(cut).area - math.pi * 32) <= 0.01 * perimeter
    with pytest.raises(ValueError, match="a loop outside the outline"):
        read_drawing(path)  # the note's square lies outside the plate


def test_mesh_units_and_formats(tmp_path: Path) -> None:
    # A 40 x 30 x 10 box as OBJ in centimetres: 400 x 300 mm with --units cm; an STL
    # states no unit and is read as mm with a warning.
    box = trimesh.creation.box((40, 30, 10))
    box.export(tmp_path / "box.obj")
    box.export(tmp_path / "box.stl")
    cm = read_drawing(tmp_path / "box.obj", units="cm")
    assert shapely.Polygon(cm.outline).area == pytest.approx(400 * 300, rel=1e-9)
    assert cm.volume == pytest.approx(400 * 300 * 100, rel=1e-9)
    mm = read_drawing(tmp_path / "box.stl")
    assert shapely.Polygon(mm.outline).area == pytest.approx(40 * 30, rel=1e-6)
    assert any("states no unit: read as millimetres" in w for w in mm.warnings)


def test_a_mesh_that_would_tip_over_its_rest_face_is_warned(tmp_path: Path) -> None:
    # An L standing on the end of its upright leg (the 10 x 10 face at y = 60): its CoM
    # (x = 30.7, the L's centroid) lies beyond that face (0 <= x <= 10).
    shape = shapely.Polygon([(0, 0), (90, 0), (90, 10), (10, 10), (10, 60), (0, 60)])
    mesh = _prism(shape, 10.0)
    mesh.export(tmp_path / "l.stl")
    face = int(np.flatnonzero(np.all(np.isclose(mesh.triangles[:, :, 1], 60), axis=1))[0])
    dr = read_drawing(tmp_path / "l.stl", rest_face=str(face))
    assert any("would tip over" in w for w in dr.warnings)
    assert not any("would tip over" in w for w in read_drawing(tmp_path / "l.stl").warnings)
