# ruff: noqa: E501  (the catalogue is a table: one case per line)
"""The catalogue of bad drawings: every one gives one line naming the entity (or the option),
exit status 2, no traceback, and writes nothing.

Each row is one bad drawing or option of ``pushplan import`` (or of ``plan``, which reads
drawings directly): a function that makes the drawing in the test's folder (with ezdxf, as
SVG text or with trimesh), the command line (``{file}`` the drawing, ``{out}`` the part file
that must not appear, ``{dir}`` the folder, ``{tool}`` the paper's tool) and the fragment
its one-line message must contain. The checks are those of ``test_bad_inputs.py``.
"""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

ezdxf = pytest.importorskip("ezdxf")
trimesh = pytest.importorskip("trimesh")

from pushplan.cli import main  # noqa: E402
from tests.conftest import EXAMPLES  # noqa: E402
from tests.robustness.test_bad_inputs import _check, _snapshot  # noqa: E402

TOOL = str(EXAMPLES / "tools" / "paper-tool.yaml")
IMPORT = ("import", "{file}", "-o", "{out}")
PLAN = ("plan", "{file}", "--tool", "{tool}", "--pose", "0,0,0", "--uncertainty", "1,1,3",
        "--analytic", "--no-verify")


def dxf(build: Callable[[Any], Any], insunits: int = 4) -> Callable[[Path], None]:
    """A DXF drawing in millimetres (or ``insunits``) whose modelspace ``build`` fills."""
    def make(path: Path) -> None:
        doc = ezdxf.new("R2010")
        doc.header["$INSUNITS"] = insunits
        build(doc.modelspace())
        doc.saveas(path)
    return make


def text(content: str) -> Callable[[Path], None]:
    return lambda path: path.write_text(content, encoding="utf-8")


def mesh(build: Callable[[], Any]) -> Callable[[Path], None]:
    return lambda path: build().export(path)


def square(msp: Any, layer: str = "0") -> None:
    msp.add_lwpolyline([(0, 0), (50, 0), (50, 40), (0, 40)], close=True,
                       dxfattribs={"layer": layer})


def lines(*points: tuple[float, float]) -> Callable[[Any], None]:
    def build(msp: Any) -> None:
        for a, b in zip(points, points[1:], strict=False):
            msp.add_line(a, b)
    return build


def with_circles(*circles: tuple[tuple[float, float], float]) -> Callable[[Any], None]:
    def build(msp: Any) -> None:
        square(msp)
        for c, r in circles:
            msp.add_circle(c, r)
    return build


def svg(body: str, size: str = 'width="100mm" height="50mm" viewBox="0 0 100 50"') -> Callable[[Path], None]:
    return text(f'<svg xmlns="http://www.w3.org/2000/svg" {size}>{body}</svg>\n')


def box() -> Any:
    return trimesh.creation.box((40, 30, 10))


def open_box() -> Any:
    m = box()
    m.update_faces(list(range(1, len(m.faces))))
    return m


def two_boxes() -> Any:
    a, b = box(), box()
    b.apply_translation((100, 0, 0))
    return trimesh.util.concatenate([a, b])


def u_block() -> Any:
    """A U-shaped block (the example script's prism): its centre of mass lies in the
    notch, outside the section."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "make_drawings", EXAMPLES / "drawings" / "make_drawings.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    from shapely import Polygon

    return module.prism(Polygon([(0, 0), (60, 0), (60, 60), (50, 60), (50, 10), (10, 10),
                                 (10, 60), (0, 60)]), 10.0)


@dataclass(frozen=True)
class Case:
    id: str
    args: tuple[str, ...]
    fragment: str
    make: Callable[[Path], None] | None
    suffix: str = ".dxf"
    existing: tuple[str, ...] = ()


C = Case
BOWTIE = lambda msp: msp.add_lwpolyline([(0, 0), (50, 40), (50, 0), (0, 40)], close=True)  # noqa: E731
CASES: list[Case] = [
    # ---- DXF: loops and chains
    C("dxf-nothing", IMPORT, "{file}: expected a closed outline (a closed polyline, a chain of lines and arcs, a circle or a closed curve), got 'no closed loop (no entities)'", dxf(lambda msp: None)),
    C("dxf-only-text", IMPORT, "expected a closed outline (a closed polyline, a chain of lines and arcs, a circle or a closed curve), got 'no closed loop (TEXT #", dxf(lambda msp: msp.add_text("bracket"))),
    C("dxf-open-chain", IMPORT, ": expected a closed chain (its ends meeting within the chord tolerance 0.01 mm), got 'an open chain whose ends (0, 0) and (0, 40) are 40 mm apart'", dxf(lines((0, 0), (50, 0), (50, 40), (0, 40)))),
    C("dxf-open-chain-names-its-lines", IMPORT, "LINE #", dxf(lines((0, 0), (50, 0), (50, 40), (0, 40)))),
    C("dxf-chain-small-gap", IMPORT, "got 'an open chain whose ends (0, 0) and (0, 0.5) are 0.5 mm apart'", dxf(lines((0, 0), (50, 0), (50, 40), (0, 40), (0, 0.5)))),
    C("dxf-open-polyline", IMPORT, "LWPOLYLINE #", dxf(lambda msp: msp.add_lwpolyline([(0, 0), (50, 0), (50, 40), (0, 40)]))),
    C("dxf-line-drawn-twice", IMPORT, "expected a chain in which two entity ends meet at each point (an entity drawn twice, or a branch), got '3 ends meeting at", dxf(lambda msp: [lines((0, 0), (50, 0), (50, 40), (0, 40), (0, 0))(msp), msp.add_line((0, 0), (50, 0))])),
    C("dxf-self-intersecting", IMPORT, "(layer 0): expected a simple loop (no edge crossing or touching another), got 'a loop that crosses itself at (25, 20)'", dxf(BOWTIE)),
    C("dxf-self-intersecting-names-it", IMPORT, "LWPOLYLINE #", dxf(BOWTIE)),
    C("dxf-hole-outside", IMPORT, "(layer 0): expected a hole inside the outline, got 'a loop outside the outline LWPOLYLINE #", dxf(with_circles(((100, 20), 5)))),
    C("dxf-hole-names-its-circle", IMPORT, ": CIRCLE #", dxf(with_circles(((100, 20), 5)))),
    C("dxf-hole-crosses-outline", IMPORT, "expected a hole inside the outline, got 'a loop that crosses or touches the outline LWPOLYLINE #", dxf(with_circles(((48, 20), 5)))),
    C("dxf-holes-overlap", IMPORT, "expected holes apart from one another, got 'a loop that overlaps or touches the hole CIRCLE #", dxf(with_circles(((20, 20), 5), ((26, 20), 5)))),
    C("dxf-island-in-hole", IMPORT, "expected a part in one piece (no island inside a hole), got 'a loop inside the hole CIRCLE #", dxf(with_circles(((25, 20), 10), ((25, 20), 4)))),
    C("dxf-zero-area-loop", IMPORT, "expected a closed loop with an area", dxf(lambda msp: msp.add_lwpolyline([(0, 0), (50, 0), (20, 0)], close=True))),
    C("dxf-3d-polyline", IMPORT, "(layer 0): expected a 2-D polyline (a flat drawing), got 'a 3-D polyline or mesh'", dxf(lambda msp: msp.add_polyline3d([(0, 0, 0), (50, 0, 5), (50, 40, 0)], close=True))),
    C("dxf-arc-in-another-plane", IMPORT, "expected an entity in the XY plane of a flat drawing, got 'an entity in another plane (extrusion (1, 0, 0))'", dxf(lambda msp: [square(msp), msp.add_circle((20, 20), 5, dxfattribs={"extrusion": (1, 0, 0)})])),
    C("dxf-com-outside-outline", IMPORT, "{file}: centre of mass: expected a centre of mass strictly inside the outline, got [30.0, 23.75]", dxf(lambda msp: msp.add_lwpolyline([(0, 0), (60, 0), (60, 60), (50, 60), (50, 10), (10, 10), (10, 60), (0, 60)], close=True))),
    C("dxf-not-a-dxf", IMPORT, "{file}: expected a DXF file, got 'text that ezdxf cannot read as DXF'", text("this is not a drawing\n")),
    C("dxf-empty-file", IMPORT, "{file}: expected a DXF file, got 'text that ezdxf cannot read as DXF'", text("")),
    # ---- DXF: units and layers
    C("dxf-unitless", IMPORT, "$INSUNITS: expected a drawing with units: give --units (mm, in, ...) to pushplan import, got '0 (unitless)'", dxf(square, insunits=0)),
    C("dxf-units-miles", IMPORT, "$INSUNITS: expected a unit of cm, dm, ft, in, m, mm, um, yd (or give --units), got 3", dxf(square, insunits=3)),
    C("dxf-units-option-unknown", (*IMPORT, "--units", "furlong"), "argument --units: invalid choice: 'furlong'", dxf(square, insunits=0)),
    C("dxf-layer-missing", (*IMPORT, "--layer", "CUT"), "--layer: expected a layer of the drawing (0, NOTES), got 'CUT'", dxf(lambda msp: [square(msp), msp.add_text("x", dxfattribs={"layer": "NOTES"})])),
    C("dxf-layer-without-loops", (*IMPORT, "--layer", "NOTES"), "expected a closed outline", dxf(lambda msp: [square(msp), msp.add_text("x", dxfattribs={"layer": "NOTES"})])),
    C("dxf-frame-needs-layer", IMPORT, "; the drawing's loops lie on layers 0, FRAME: pick the outline's with --layer, got 'a loop inside the hole LWPOLYLINE #", dxf(lambda msp: [square(msp), msp.add_circle((20, 20), 5), msp.add_lwpolyline([(-50, -50), (150, -50), (150, 100), (-50, 100)], close=True, dxfattribs={"layer": "FRAME"})])),
    # ---- options
    C("chord-tol-zero", (*IMPORT, "--chord-tol-mm", "0"), "--chord-tol-mm: expected a number > 0, got '0'", dxf(square)),
    C("chord-tol-text", (*IMPORT, "--chord-tol-mm", "fine"), "--chord-tol-mm: expected a number, got 'fine'", dxf(square)),
    C("chord-tol-too-fine", (*IMPORT, "--chord-tol-mm", "1e-9"), "--chord-tol-mm: expected a tolerance of at least 1e-06 mm, got 1e-09", dxf(square)),
    C("chord-tol-too-many-vertices", (*IMPORT, "--chord-tol-mm", "1e-6"), "--chord-tol-mm: expected a tolerance that flattens the outline CIRCLE #", dxf(lambda msp: msp.add_circle((0, 0), 1000))),
    C("density-and-mass", (*IMPORT, "--density", "0.01", "--mass-g", "5"), "argument --mass-g: not allowed with argument --density", dxf(square)),
    C("density-negative", (*IMPORT, "--density=-0.01"), "--density: expected a number > 0, got '-0.01'", dxf(square)),
    C("mass-nan", (*IMPORT, "--mass-g", "nan"), "--mass-g: expected a finite number", dxf(square)),
    C("finger-height-for-a-drawing", (*IMPORT, "--finger-height", "5"), "--finger-height: expected a mesh (STL, OBJ, PLY) for --finger-height, got 5.0", dxf(square)),
    C("output-exists", IMPORT, "--output: {out}: output file exists already; pass --force", dxf(square), existing=("part.yaml",)),
    C("output-json", ("import", "{file}", "-o", "{dir}/part.json"), "--output: expected a part file name ending in .yaml or .yml (its comment names the source)", dxf(square)),
    C("output-missing-folder", ("import", "{file}", "-o", "{dir}/no/part.yaml"), "--output: expected a path in an existing folder", dxf(square)),
    C("input-missing", ("import", "{dir}/none.dxf", "-o", "{out}"), "{dir}/none.dxf: expected an existing file", None),
    C("input-step-file", IMPORT, "{file}: expected a drawing: .dxf, .svg, .stl, .obj, .ply, got '.step'", text("ISO-10303-21;\n"), ".step"),
    # ---- SVG
    C("svg-unitless", IMPORT, "<svg> width: expected a width in mm, cm, in, pt or pc (an SVG's px have no physical size): give --units (mm, in, ...) to pushplan import, got '100'", svg('<path d="M 0 0 H 50 V 40 H 0 Z"/>', 'width="100" height="50"'), ".svg"),
    C("svg-no-width", IMPORT, "<svg> width: expected a width in mm", svg('<path d="M 0 0 H 50 V 40 H 0 Z"/>', 'viewBox="0 0 100 50"'), ".svg"),
    C("svg-open-path", IMPORT, "<path id='edge'>: expected a closed chain (its ends meeting within the chord tolerance 0.01 mm), got 'an open chain whose ends", svg('<path id="edge" d="M 0 0 H 50 V 40 H 0"/>'), ".svg"),
    C("svg-self-intersecting", IMPORT, "<polygon id='bow'>: expected a simple loop (no edge crossing or touching another), got 'a loop that crosses itself at (25, -20)'", svg('<polygon id="bow" points="0,0 50,40 50,0 0,40"/>'), ".svg"),
    C("svg-hole-outside", IMPORT, "<circle id='h'>: expected a hole inside the outline, got 'a loop outside the outline <rect> 1'", svg('<rect x="0" y="0" width="50" height="40"/><circle id="h" cx="80" cy="20" r="5"/>'), ".svg"),
    C("svg-nothing", IMPORT, "expected a closed outline", svg('<text x="1" y="1">no part</text>'), ".svg"),
    C("svg-not-xml", IMPORT, "{file}: expected an SVG file (XML), got", text("<svg <<<"), ".svg"),
    C("svg-layer-missing", (*IMPORT, "--layer", "cut"), "--layer: expected a group of the drawing (by id or label: parts), got 'cut'", svg('<g id="parts"><rect x="0" y="0" width="50" height="40"/></g>'), ".svg"),
    # ---- meshes
    C("stl-open", IMPORT, "mesh: expected a closed (watertight) mesh: its volume gives the centre of mass, got '", mesh(open_box), ".stl"),
    C("stl-two-pieces", IMPORT, "section at z = 5 mm: expected one piece at the finger height (one outer loop), got '2 separate loops'", mesh(two_boxes), ".stl"),
    C("stl-com-outside", IMPORT, "{file}: centre of mass: expected a centre of mass strictly inside the outline, got [30.0, 23.75]", mesh(u_block), ".stl"),
    C("stl-finger-height-above-top", (*IMPORT, "--finger-height", "50"), "--finger-height: expected a height above the support and below the part's top (0 < h < 10 mm), got 50.0", mesh(box), ".stl"),
    C("stl-finger-height-zero", (*IMPORT, "--finger-height", "0"), "--finger-height: expected a height above the support and below the part's top (0 < h < 10 mm)", mesh(box), ".stl"),
    C("stl-rest-face-index", (*IMPORT, "--rest-face", "99"), "--rest-face: expected a face index from 0 to 11, got '99'", mesh(box), ".stl"),
    C("stl-rest-face-normal", (*IMPORT, "--rest-face", "1,1,0"), "--rest-face: expected the outward normal of a flat face the part can rest on, within 1 deg (the nearest is", mesh(box), ".stl"),
    C("stl-rest-face-zero-normal", (*IMPORT, "--rest-face", "0,0,0"), "--rest-face: expected a face index or a normal nx,ny,nz (3 finite numbers, not all 0)", mesh(box), ".stl"),
    C("stl-density", (*IMPORT, "--density", "0.01"), "--density: expected --mass-g or nothing for a mesh", mesh(box), ".stl"),
    C("stl-mass", (*IMPORT, "--mass-g", "10"), "--mass-g: expected nothing for a mesh (a part file with the mesh's centre of mass holds no mass)", mesh(box), ".stl"),
    C("stl-layer", (*IMPORT, "--layer", "0"), "--layer: expected a drawing (DXF or SVG) for --layer: a mesh has no layers", mesh(box), ".stl"),
    C("stl-garbage", IMPORT, "{file}: mesh: expected a mesh of a solid part, got 'no triangles'", text("solid part\n  facet normal 0 0 1\n  outer loop\n"), ".stl"),
    C("obj-no-faces", IMPORT, "{file}: mesh: expected a mesh of a solid part, got 'no triangles'", text("v 0 0 0\nv 1 0 0\n"), ".obj"),
    # ---- other commands read drawings directly
    C("plan-unitless-dxf", PLAN, "$INSUNITS: expected a drawing with units: give --units (mm, in, ...) to pushplan import", dxf(square, insunits=0)),
    C("plan-open-chain", PLAN, "expected a closed chain (its ends meeting within the chord tolerance 0.01 mm)", dxf(lines((0, 0), (50, 0), (50, 40), (0, 40)))),
    C("plan-svg-hole-outside", PLAN, "expected a hole inside the outline", svg('<rect x="0" y="0" width="50" height="40"/><circle cx="80" cy="20" r="5"/>'), ".svg"),
]

#: Run also as a separate process (``python -m pushplan``): one of each kind.
SUBPROCESS = ("dxf-open-chain", "svg-unitless", "stl-open", "plan-unitless-dxf")


def _materialise(case: Case, tmp: Path) -> tuple[list[str], dict[str, str]]:
    names = {"file": str(tmp / f"drawing{case.suffix}"), "out": str(tmp / "part.yaml"),
             "dir": str(tmp), "tool": TOOL}
    for rel in case.existing:
        (tmp / rel).write_text("precious")
    if case.make is not None:
        case.make(Path(names["file"]))
    return [a.format(**names) for a in case.args], names


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_drawing(case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv, names = _materialise(case, tmp_path)
    before = _snapshot(tmp_path)
    status = main(argv)
    out, err = capsys.readouterr()
    _check(case, names, status, out, err, before, _snapshot(tmp_path))  # type: ignore[arg-type]


@pytest.mark.parametrize("case", [c for c in CASES if c.id in SUBPROCESS], ids=SUBPROCESS)
def test_bad_drawing_in_a_process(case: Case, tmp_path: Path) -> None:
    argv, names = _materialise(case, tmp_path)
    before = _snapshot(tmp_path)
    proc = subprocess.run([sys.executable, "-m", "pushplan", *argv], capture_output=True,
                          text=True, timeout=120)
    _check(case, names, proc.returncode, proc.stdout, proc.stderr, before,  # type: ignore[arg-type]
           _snapshot(tmp_path))


def test_catalogue_is_large_and_unique() -> None:
    ids = [c.id for c in CASES]
    assert len(set(ids)) == len(ids)
    assert len(CASES) >= 12
    assert set(SUBPROCESS) <= set(ids)
