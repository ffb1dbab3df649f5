"""Write the example drawings of this folder (run from the repository's root).

* ``sheet-bracket.dxf``: the part of ``sheet-bracket.yaml`` drawn in millimetres: its outline
  as one closed LWPOLYLINE and its three holes as CIRCLEs on layer CUT, a note on layer
  NOTES. ``pushplan import examples/drawings/sheet-bracket.dxf --density 0.011775`` gives
  that part file's part.
* ``cover-plate.svg``: a 150 x 100 mm plate with two rounded corners (radius 10 mm), a
  notch and a hole, its viewBox in millimetres.
* ``wedge-block.stl``: a 10 mm high block, a trapezoid extruded, with a through hole of
  radius 6 mm (48 facets), in millimetres.
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).resolve().parent

OUTLINE = [(0, 0), (120, 0), (120, 40), (70, 40), (50, 80), (0, 80)]
HOLES = [((20, 20), 6), ((100, 20), 5), ((20, 60), 5)]


def dxf(path: Path) -> None:
    import ezdxf

    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = 4  # millimetres
    msp = doc.modelspace()
    msp.add_lwpolyline(OUTLINE, close=True, dxfattribs={"layer": "CUT"})
    for centre, radius in HOLES:
        msp.add_circle(centre, radius, dxfattribs={"layer": "CUT"})
    msp.add_text("sheet bracket, 1.5 mm steel", dxfattribs={"layer": "NOTES", "height": 3,
                                                               "insert": (0, -10)})
    doc.saveas(path)


SVG = """<svg xmlns="http://www.w3.org/2000/svg" width="150mm" height="100mm"
     viewBox="0 0 150 100">
  <g id="cut">
    <!-- y grows downwards in SVG. The outline: the right-hand corners rounded (radius
         10 mm), a 20 x 10 mm notch in the bottom edge; a hole of radius 8 mm. -->
    <path id="outline" d="M 0 0 H 140 A 10 10 0 0 1 150 10 V 90 A 10 10 0 0 1 140 100
                          H 80 V 90 H 60 V 100 H 0 Z"/>
    <circle id="hole" cx="100" cy="50" r="8"/>
  </g>
</svg>
"""


def prism(shape: object, height: float) -> object:
    """A shapely polygon extruded by ``height`` (z from 0), as a trimesh mesh (shapely's
    constrained Delaunay triangulation: trimesh's own needs another package)."""
    import numpy as np
    import shapely
    import trimesh

    tris = shapely.constrained_delaunay_triangles(shape).geoms
    corners = np.array([t.exterior.coords[:3] for t in tris])  # (n, 3, 2)
    vertices, faces = np.unique(corners.reshape(-1, 2), axis=0, return_inverse=True)
    faces = faces.reshape(-1, 3)
    # counter-clockwise triangles (upward normals) for the extrusion's top
    a, b, c = (vertices[faces[:, k]] for k in range(3))
    cw = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0] < 0
    faces[cw] = faces[cw][:, ::-1]
    return trimesh.creation.extrude_triangulation(vertices, faces, height)


def stl(path: Path) -> None:
    from shapely.geometry import Point, Polygon

    shape = Polygon([(0, 0), (80, 0), (70, 50), (10, 50)]).difference(
        Point(40, 20).buffer(6, quad_segs=12))
    prism(shape, 10.0).export(path)  # type: ignore[attr-defined]


if __name__ == "__main__":
    dxf(HERE / "sheet-bracket.dxf")
    (HERE / "cover-plate.svg").write_text(SVG, encoding="utf-8")
    stl(HERE / "wedge-block.stl")
