"""Parts from CAD: a flat drawing (DXF, SVG) or a solid mesh (STL, OBJ, PLY) as a part.

A drawing's closed loops become the part: the largest is the outline, the loops inside it
are holes (round loops, such as a DXF ``CIRCLE``, the part file's round holes; any other
shape a cut-out that the centre of mass accounts for). Curves are flattened to polylines
whose vertices lie on the curve and whose chords stay within the chord tolerance of it
(``docs/cad.md`` bounds the centre-of-mass error this gives). A mesh rests on a flat face;
its outline is the section at the finger height and its centre of mass comes from its
volume, projected on the support plane.

Each format is read by its own library, imported only here and only when such a file is
read: ezdxf (DXF), svgelements (SVG), trimesh (meshes), with shapely checking the loops
(``pip install 'pushplan[cad]'``). Every error names the file and the entity (``LINE #2A
(layer 0)``, ``<circle id='h1'>``, ``face 12``) and what was expected, as a
:class:`~pushplan.errors.FileFormatError`; an option's error names the option.

All lengths here are millimetres; the drawing's unit comes from the file (DXF ``$INSUNITS``,
an SVG's ``width``/``height``) or from ``units``.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .errors import FileFormatError, InputError, MissingExtraError
from .geometry import FloatArray
from .part import MAX_VERTICES, Part
from .polygon import centroid, signed_area

__all__ = ["CAD_SUFFIXES", "UNITS_MM", "DEFAULT_CHORD_TOL", "MIN_CHORD_TOL", "Drawing",
           "read_drawing", "flatten_arc", "arc_steps", "bezier_steps", "drawing_part",
           "part_document", "source_comment"]

PathLike = str | os.PathLike[str]

#: The file suffixes read as drawings (the rest are part files).
CAD_SUFFIXES = (".dxf", ".svg", ".stl", ".obj", ".ply")
_MESH_SUFFIXES = (".stl", ".obj", ".ply")
#: Millimetres per unit, for ``--units``.
UNITS_MM = {"um": 1e-3, "mm": 1.0, "cm": 10.0, "dm": 100.0, "m": 1000.0, "in": 25.4,
            "ft": 304.8, "yd": 914.4}
#: DXF ``$INSUNITS`` codes of the units above (0 is unitless).
_INSUNITS = {1: "in", 2: "ft", 4: "mm", 5: "cm", 6: "m", 10: "yd", 13: "um", 14: "dm"}
#: The default chord tolerance, mm: no chord of a flattened curve lies farther from it.
DEFAULT_CHORD_TOL = 0.01
#: The finest chord tolerance, mm (finer ones would flatten a curve to millions of points).
MIN_CHORD_TOL = 1e-6
#: The most vertices one flattened curve may get (the outline may have MAX_VERTICES).
_MAX_CURVE_STEPS = 1_000_000
#: The largest step of a flattened arc (an arc of 120 degrees or more gets vertices).
_MAX_STEP = 2.0 * math.pi / 3.0
#: SVG lengths that fix a drawing's size, in mm.
_SVG_ABSOLUTE = {"mm": 1.0, "cm": 10.0, "in": 25.4, "pt": 25.4 / 72.0, "pc": 25.4 / 6.0,
                 "q": 0.25}
#: Entities that carry no geometry of the part (skipped without a word).
_DXF_SKIPPED = {"TEXT", "MTEXT", "DIMENSION", "ATTRIB", "ATTDEF", "POINT", "HATCH", "LEADER",
                "MLEADER", "VIEWPORT", "IMAGE", "WIPEOUT", "SOLID", "TRACE", "XLINE", "RAY",
                "TOLERANCE", "ACAD_TABLE", "MULTILEADER"}
#: The flat faces a mesh may rest on: its normal within this angle of --rest-face's.
_REST_NORMAL_TOL_DEG = 1.0
#: Heights at which a mesh's section is compared with the one at the finger height.
_SECTION_LEVELS = 9


@dataclass(frozen=True)
class Drawing:
    """A part as read from a drawing or a mesh, millimetres, in the drawing's own frame.

    ``outline`` is the flattened outer loop (as drawn: first vertex and order kept),
    ``holes`` the round inner loops as (centre, radius), ``cutouts`` the other inner loops
    (flattened). ``com`` is the centre of mass a mesh's volume gives (None for a flat
    drawing: a uniform plate's follows from the loops). ``com_bound`` bounds the distance
    between the flattened part's plate centre of mass and the drawn (curved) one
    (``docs/cad.md``), 0 for a mesh. A mesh also has its ``height`` above the support,
    the ``finger_height`` of its section and its ``volume`` (mm, mm³).
    """

    name: str
    source: str
    kind: str
    outline: tuple[tuple[float, float], ...]
    holes: tuple[tuple[tuple[float, float], float], ...] = ()
    cutouts: tuple[tuple[tuple[float, float], ...], ...] = ()
    com: tuple[float, float] | None = None
    units: str = "mm"
    chord_tol: float = DEFAULT_CHORD_TOL
    entities: tuple[str, ...] = ()
    warnings: tuple[str, ...] = ()
    com_bound: float = 0.0
    height: float | None = None
    finger_height: float | None = None
    volume: float | None = None
    layer: str | None = None
    path: str = ""


@dataclass
class _Piece:
    """An open curve of a drawing: points (m, 2) from its start to its end, in mm."""

    name: str
    layer: str
    points: FloatArray
    circle: tuple[tuple[float, float], float] | None = None
    curved: float = 0.0  # the length of its curved part (flattened), mm


@dataclass
class _Loop:
    """A closed loop: its vertices (n, 2), the first not repeated at the end."""

    names: list[str]
    layer: str
    points: FloatArray
    circle: tuple[tuple[float, float], float] | None = None
    curved: float = 0.0
    polygon: Any = field(default=None, repr=False)

    @property
    def name(self) -> str:
        shown = ", ".join(self.names[:3])
        if len(self.names) > 3:
            shown += f" and {len(self.names) - 3} more"
        return f"{shown} (layer {self.layer})" if self.layer else shown


def _lib(name: str) -> Any:
    import importlib

    try:
        return importlib.import_module(name)
    except ImportError:
        raise MissingExtraError("cad", name) from None


def _first_line(exc: BaseException) -> str:
    """An exception's message, its first line (or its type's name)."""
    return str(exc).splitlines()[0] if str(exc).strip() else type(exc).__name__


def _xy(v: Any) -> str:
    return f"({v[0]:.6g}, {v[1]:.6g})"


# --------------------------------------------------------------------------- flattening

def arc_steps(radius: float, sweep: float, tol: float) -> int:
    """Chords of an arc of ``radius`` and ``sweep`` (radians) within ``tol`` of it.

    A chord over the angle δ lies r (1 − cos(δ/2)) = 2 r sin²(δ/4) from the arc at most
    (its sagitta), so δ ≤ 4 asin(√(tol / 2r)) keeps every chord within ``tol``; no step
    exceeds 120°.
    """
    if not radius > 0:
        return 1
    step = min(4.0 * math.asin(min(1.0, math.sqrt(tol / (2.0 * radius)))), _MAX_STEP)
    return _steps(abs(sweep) / step - 1e-12, tol)


def _steps(n: float, tol: float) -> int:
    """``ceil(n)`` steps, at least 1, refused when a curve would get too many vertices."""
    if not n <= _MAX_CURVE_STEPS:
        raise InputError("--chord-tol-mm", tol, "a tolerance that flattens each curve to "
                         f"at most {_MAX_CURVE_STEPS} vertices")
    return max(1, math.ceil(n))


def flatten_arc(centre: Any, radius: float, start: float, sweep: float,
                tol: float) -> FloatArray:
    """The vertices of an arc flattened within ``tol``: shape (n + 1, 2), on the circle.

    The arc starts at the angle ``start`` and turns by ``sweep`` (radians, positive
    counter-clockwise); the chords are equal, :func:`arc_steps` of them.
    """
    n = arc_steps(radius, sweep, tol)
    t = start + sweep * np.arange(n + 1) / n
    c = np.asarray(centre, dtype=float)
    return np.column_stack([c[0] + radius * np.cos(t), c[1] + radius * np.sin(t)])


def bezier_steps(control: Any, tol: float) -> int:
    """Equal parameter steps that keep a Bézier curve's chords within ``tol`` of it.

    A chord over a parameter step h lies at most h² max|B''| / 8 from the curve; for a
    curve of degree d, |B''| ≤ d (d − 1) max_i |P_i − 2 P_{i+1} + P_{i+2}|.
    """
    p = np.asarray(control, dtype=float)
    d = len(p) - 1
    if d < 2:
        return 1
    second = p[:-2] - 2.0 * p[1:-1] + p[2:]
    bound = d * (d - 1) * float(np.max(np.hypot(second[:, 0], second[:, 1])))
    return _steps(math.sqrt(bound / (8.0 * tol)), tol) if bound > 0 else 1


def _bulge_arc(p0: FloatArray, p1: FloatArray, bulge: float, tol: float,
               ) -> tuple[FloatArray, tuple[tuple[float, float], float], float]:
    """A DXF bulge segment from p0 to p1 flattened: its points, (centre, radius), length.

    The bulge is tan(θ/4) of the signed sweep θ; the centre lies (c/2) cot(θ/2) to the
    left of the chord's midpoint (c the chord's length).
    """
    theta = 4.0 * math.atan(bulge)
    d = p1 - p0
    c = float(np.hypot(*d))
    normal = np.array([-d[1], d[0]]) / c
    centre = (p0 + p1) / 2.0 + normal * (c / 2.0) / math.tan(theta / 2.0)
    radius = abs(c / (2.0 * math.sin(theta / 2.0)))
    start = math.atan2(p0[1] - centre[1], p0[0] - centre[0])
    pts = flatten_arc(centre, radius, start, theta, tol)
    pts[0], pts[-1] = p0, p1  # the ends exactly as drawn
    return pts, ((float(centre[0]), float(centre[1])), radius), radius * abs(theta)


# --------------------------------------------------------------------------- loops

class _Reader:
    """Collects a drawing's pieces and closed loops (in mm), then makes the part's loops."""

    def __init__(self, path: str, kind: str, scale: float, tol: float) -> None:
        self.path = path
        self.kind = kind
        self.scale = scale  # mm per drawing unit
        self.tol = tol      # mm
        self.pieces: list[_Piece] = []
        self.loops: list[_Loop] = []
        self.warnings: list[str] = []
        self.skipped: list[str] = []

    def error(self, entity: str, value: Any, expected: str) -> FileFormatError:
        return FileFormatError(self.path, entity, value, expected)

    def add(self, name: str, layer: str, points: FloatArray, *, closed: bool,
            circle: tuple[tuple[float, float], float] | None = None,
            curved: float = 0.0) -> None:
        """Add a curve (points in mm, shape (m, 2)); a closed one is a loop."""
        pts = np.asarray(points, dtype=float)
        if not np.all(np.isfinite(pts)):
            raise self.error(f"{name} (layer {layer})" if layer else name, "a coordinate "
                             "that is not a finite number", "finite coordinates")
        step = np.hypot(*np.diff(pts, axis=0).T) if len(pts) > 1 else np.zeros(0)
        keep = np.concatenate([[True], step > 1e-12 * max(1.0, float(np.max(np.abs(pts))))])
        pts = pts[keep]
        if len(pts) >= 2 and np.hypot(*(pts[-1] - pts[0])) <= self.tol:
            closed = True
        if closed:
            if len(pts) >= 2 and np.hypot(*(pts[-1] - pts[0])) <= self.tol:
                pts = pts[:-1]
            self.loops.append(_Loop([name], layer, pts, circle, curved))
        elif len(pts) >= 2:
            self.pieces.append(_Piece(name, layer, pts, circle, curved))
        else:
            self.warnings.append(f"{name} has no length: skipped")

    def chain(self) -> None:
        """Join the open pieces end to end (ends within the chord tolerance) into loops."""
        if not self.pieces:
            return
        ends = np.array([p.points[k] for p in self.pieces for k in (0, -1)])
        node = _cluster(ends, self.tol)
        n_nodes = int(node.max()) + 1
        degree = np.bincount(node, minlength=n_nodes)
        at: dict[int, list[int]] = {}
        for e, nd in enumerate(node):
            at.setdefault(int(nd), []).append(e)
        branch = np.flatnonzero(degree > 2)
        if len(branch):
            nd = int(branch[0])
            names = [self.pieces[e // 2].name for e in at[nd]]
            raise self.error(_names(names, self.pieces[at[nd][0] // 2].layer),
                             f"{int(degree[nd])} ends meeting at {_xy(ends[at[nd][0]])}",
                             "a chain in which two entity ends meet at each point (an entity "
                             "drawn twice, or a branch)")
        used = [False] * len(self.pieces)
        loop_layers = {lp.layer for lp in self.loops}
        chains: list[tuple[list[int], list[bool], bool]] = []
        for start in range(len(self.pieces)):
            if used[start]:
                continue
            # Walk to one end of this component, then along it.
            order, flips, closed = _walk(start, node, at, used)
            chains.append((order, flips, closed))
        for order, flips, closed in chains:
            if closed:
                pts = []
                for i, flip in zip(order, flips, strict=True):
                    q = self.pieces[i].points[::-1] if flip else self.pieces[i].points
                    pts.append(q[:-1])
                names = [self.pieces[i].name for i in order]
                circles = {self.pieces[i].circle for i in order}
                circle = circles.pop() if len(circles) == 1 else None
                if circle is not None and not _full_turn(self.pieces, order):
                    circle = None
                loop_layers.add(self.pieces[order[0]].layer)
                self.loops.append(_Loop(names, self.pieces[order[0]].layer,
                                        np.concatenate(pts), circle,
                                        sum(self.pieces[i].curved for i in order)))
        for order, flips, closed in chains:
            if closed:
                continue
            first, last = self.pieces[order[0]], self.pieces[order[-1]]
            a = first.points[-1] if flips[0] else first.points[0]
            b = last.points[0] if flips[-1] else last.points[-1]
            names = [self.pieces[i].name for i in order]
            layer = first.layer
            if layer in loop_layers or not self.loops:
                raise self.error(_names(names, layer), f"an open chain whose ends {_xy(a)} and "
                                 f"{_xy(b)} are {_mm(float(np.hypot(*(a - b))))} apart",
                                 "a closed chain (its ends meeting within the chord "
                                 f"tolerance {_mm(self.tol)})")
            self.warnings.append(f"{_names(names, layer)}: an open chain on a layer without "
                                 "closed loops, skipped")

    def part_loops(self, layers: list[str]) -> tuple[_Loop, list[_Loop]]:
        """The outline (the largest loop) and the loops inside it, each checked."""
        shapely = _lib("shapely")
        from shapely.validation import explain_validity

        hint = ""
        if len(set(layers)) > 1:
            hint = f"; the drawing's loops lie on layers {', '.join(sorted(set(layers)))}: " \
                   "pick the outline's with --layer"
        if not self.loops:
            what = ", ".join(self.skipped[:3]) or "no entities"
            raise self.error("", f"no closed loop ({what})",
                             "a closed outline (a closed polyline, a chain of lines and arcs, "
                             "a circle or a closed curve)")
        for lp in self.loops:
            if len(lp.points) < 3:
                raise self.error(lp.name, f"{len(lp.points)} distinct vertices",
                                 "a closed loop with an area")
            poly = shapely.Polygon(lp.points)
            tiny = 1e-12 * max(1.0, poly.length) ** 2
            if abs(float(signed_area(lp.points))) <= tiny and (poly.is_valid or
                                                         poly.buffer(0).area <= tiny):
                raise self.error(lp.name, "a loop of zero area", "a closed loop with an area")
            if not poly.is_valid:
                why = explain_validity(poly)
                where = why[why.find("[") + 1:why.find("]")].split() if "[" in why else []
                at = f" at ({float(where[0]):.6g}, {float(where[1]):.6g})" if len(where) == 2 \
                    else ""
                raise self.error(lp.name, f"a loop that crosses itself{at}",
                                 "a simple loop (no edge crossing or touching another)")
            lp.polygon = poly
        loops = sorted(self.loops, key=lambda lp: -float(lp.polygon.area))
        outline, inner = loops[0], loops[1:]
        for lp in inner:
            if outline.polygon.contains(lp.polygon):
                continue
            if outline.polygon.disjoint(lp.polygon):
                raise self.error(lp.name, f"a loop outside the outline {outline.name}",
                                 "a hole inside the outline" + hint)
            raise self.error(lp.name, f"a loop that crosses or touches the outline "
                             f"{outline.name}", "a hole inside the outline" + hint)
        tree = shapely.STRtree([lp.polygon for lp in inner])
        for i, lp in enumerate(inner):
            for j in tree.query(lp.polygon):
                j = int(j)
                if j <= i or not lp.polygon.intersects(inner[j].polygon):
                    continue
                other = inner[j]
                if lp.polygon.contains(other.polygon):
                    raise self.error(other.name, f"a loop inside the hole {lp.name}",
                                     "a part in one piece (no island inside a hole)" + hint)
                raise self.error(other.name, f"a loop that overlaps or touches the hole "
                                 f"{lp.name}", "holes apart from one another" + hint)
        return outline, inner


def _names(names: list[str], layer: str) -> str:
    shown = ", ".join(names[:3]) + (f" and {len(names) - 3} more" if len(names) > 3 else "")
    return f"{shown} (layer {layer})" if layer else shown


def _mm(x: float) -> str:
    return f"{x:.6g} mm"


def _cluster(points: FloatArray, tol: float) -> np.ndarray:
    """Group points closer than ``tol`` (a grid of cells ``tol`` wide); a label each."""
    parent = list(range(len(points)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    cells: dict[tuple[int, int], list[int]] = {}
    keys = np.floor(points / tol).astype(np.int64)
    for i, (kx, ky) in enumerate(keys.tolist()):
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for j in cells.get((kx + dx, ky + dy), ()):
                    if np.hypot(*(points[i] - points[j])) <= tol:
                        ri, rj = find(i), find(j)
                        if ri != rj:
                            parent[ri] = rj
        cells.setdefault((kx, ky), []).append(i)
    roots = [find(i) for i in range(len(points))]
    _, labels = np.unique(roots, return_inverse=True)
    return np.asarray(labels)


def _walk(start: int, node: np.ndarray, at: dict[int, list[int]], used: list[bool],
          ) -> tuple[list[int], list[bool], bool]:
    """The chain of piece ``start``: its pieces in order, whether each runs backwards, and
    whether it closes (then it begins with ``start``, as drawn). End ``2i``/``2i + 1`` is
    piece i's start/end, ``node`` the point each lies at, ``at`` the ends at each point
    (two at most)."""
    # Backwards from the start piece's start to a free end, unless the chain closes.
    piece, end = start, 0  # the piece reached and the end it is left through
    while True:
        nxt = [e for e in at[int(node[2 * piece + end])] if e != 2 * piece + end]
        if not nxt:
            break
        if nxt[0] // 2 == start:
            piece, end = start, 0
            break
        piece, end = nxt[0] // 2, 1 - nxt[0] % 2
    order: list[int] = []
    flips: list[bool] = []
    cur, out = piece, 1 - end
    while True:
        order.append(cur)
        flips.append(out == 0)
        used[cur] = True
        nxt = [e for e in at[int(node[2 * cur + out])] if e != 2 * cur + out]
        if not nxt:
            return order, flips, False
        if nxt[0] // 2 == order[0]:
            return order, flips, True
        cur, out = nxt[0] // 2, 1 - nxt[0] % 2


def _full_turn(pieces: list[_Piece], order: list[int]) -> bool:
    """Whether arcs of one circle make a whole circle (their lengths add up to 2πr)."""
    circle = pieces[order[0]].circle
    if circle is None:
        return False
    total = sum(pieces[i].curved for i in order)
    return abs(total - 2.0 * math.pi * circle[1]) <= 1e-9 * total


# --------------------------------------------------------------------------- DXF

def _dxf_units(path: str, insunits: int, units: str | None, warnings: list[str]) -> str:
    drawn = _INSUNITS.get(insunits)
    if units is not None:
        if drawn is not None and drawn != units:
            warnings.append(f"the drawing's $INSUNITS says {drawn}; read as {units} (--units)")
        return units
    if insunits == 0:
        raise FileFormatError(path, "$INSUNITS", "0 (unitless)",
                              "a drawing with units: give --units (mm, in, ...) to pushplan "
                              "import")
    if drawn is None:
        raise FileFormatError(path, "$INSUNITS", insunits,
                              "a unit of " + ", ".join(sorted(UNITS_MM)) + " (or give --units)")
    return drawn


def _dxf_entities(entities: Any, depth: int = 0) -> Any:
    """The entities, with block references (INSERT) exploded into theirs."""
    for e in entities:
        if e.dxftype() == "INSERT" and depth < 8:
            yield from _dxf_entities(e.virtual_entities(), depth + 1)
        else:
            yield e


def _read_dxf(path: str, *, layer: str | None, units: str | None, tol: float,
              ) -> tuple[_Reader, str, str | None, list[str]]:
    ezdxf = _lib("ezdxf")
    from ezdxf.math import OCS, Vec3

    try:
        doc = ezdxf.readfile(path)
    except (OSError, UnicodeDecodeError) as exc:
        if Path(path).is_file() and not isinstance(exc, PermissionError):
            raise FileFormatError(path, "", "text that ezdxf cannot read as DXF",
                                  "a DXF file") from None
        raise FileFormatError(path, "", type(exc).__name__, "a readable DXF file") from None
    except ezdxf.DXFError as exc:
        raise FileFormatError(path, "", _first_line(exc), "a DXF file") from None
    warnings: list[str] = []
    unit = _dxf_units(path, int(doc.header.get("$INSUNITS", 0)), units, warnings)
    scale = UNITS_MM[unit]
    rd = _Reader(path, "DXF", scale, tol)
    rd.warnings = warnings
    t = tol / scale  # in drawing units
    entities = list(_dxf_entities(doc.modelspace()))
    all_layers = sorted({e.dxf.get("layer", "0") for e in entities}, key=str.casefold)
    if layer is not None:
        chosen = [name for name in all_layers if name.casefold() == layer.casefold()]
        if not chosen:
            raise InputError("--layer", layer, "a layer of the drawing ("
                             + ", ".join(all_layers) + ")")
        entities = [e for e in entities if e.dxf.get("layer", "0").casefold()
                    == layer.casefold()]
    loop_layers: list[str] = []
    for e in entities:
        kind = e.dxftype()
        lay = e.dxf.get("layer", "0")
        name = f"{kind} #{e.dxf.handle}"
        label = f"{name} (layer {lay})"
        if kind in _DXF_SKIPPED:
            rd.skipped.append(name)
            continue
        ext = Vec3(e.dxf.get("extrusion", (0.0, 0.0, 1.0))) if e.dxf.hasattr("extrusion") \
            else Vec3(0, 0, 1)
        if kind in ("ARC", "CIRCLE", "LWPOLYLINE", "POLYLINE"):  # in their OCS
            if not ext.isclose(Vec3(0, 0, 1)) and not ext.isclose(Vec3(0, 0, -1)):
                raise rd.error(label, f"an entity in another plane (extrusion {_vec(ext)})",
                               "an entity in the XY plane of a flat drawing")
        ocs = OCS(ext)

        def wcs(pts: Any, ocs: Any = ocs) -> FloatArray:
            return np.array([[v.x, v.y] for v in ocs.points_to_wcs(
                [Vec3(p[0], p[1], 0.0) for p in pts])], dtype=float) * scale

        if kind == "LINE":
            a, b = e.dxf.start, e.dxf.end
            rd.add(name, lay, np.array([[a.x, a.y], [b.x, b.y]]) * scale, closed=False)
        elif kind in ("ARC", "CIRCLE"):
            c, r = e.dxf.center, float(e.dxf.radius)
            if kind == "CIRCLE":
                a0, sweep = 0.0, 2.0 * math.pi
            else:
                a0 = math.radians(e.dxf.start_angle)
                sweep = math.radians(e.dxf.end_angle) - a0
                sweep = sweep % (2.0 * math.pi) or 2.0 * math.pi
            pts = wcs(flatten_arc((c.x, c.y), r, a0, sweep, t))
            cw = ocs.to_wcs(Vec3(c.x, c.y, 0.0))
            circle = ((float(cw.x) * scale, float(cw.y) * scale), r * scale)
            rd.add(name, lay, pts, closed=kind == "CIRCLE", circle=circle,
                   curved=r * abs(sweep) * scale)
        elif kind in ("LWPOLYLINE", "POLYLINE"):
            if kind == "POLYLINE":
                if not e.is_2d_polyline:
                    raise rd.error(label, "a 3-D polyline or mesh",
                                   "a 2-D polyline (a flat drawing)")
                verts = [(v.dxf.location.x, v.dxf.location.y, v.dxf.get("bulge", 0.0))
                         for v in e.vertices]
                closed = bool(e.is_closed)
            else:
                verts = [(x, y, b) for x, y, b in e.get_points("xyb")]
                closed = bool(e.closed)
            if len(verts) < 2:
                rd.warnings.append(f"{label} has fewer than 2 vertices: skipped")
                continue
            flat, round_, curved = _polyline(verts, closed, t)
            circle = None
            if round_ is not None:
                cx, cy = wcs([round_[0]])[0].tolist()
                circle = ((float(cx), float(cy)), round_[1] * scale)
            rd.add(name, lay, wcs(flat), closed=closed, circle=circle, curved=curved * scale)
        elif kind in ("SPLINE", "ELLIPSE"):
            try:
                pts = np.array([[v.x, v.y] for v in e.flattening(t)], dtype=float)
            except Exception as exc:  # ezdxf's construction errors: a bad curve
                raise rd.error(label, str(exc) or type(exc).__name__,
                               "a curve that can be flattened") from None
            closed = kind == "SPLINE" and bool(e.closed) or kind == "ELLIPSE" and \
                abs(abs(e.dxf.end_param - e.dxf.start_param) - 2 * math.pi) < 1e-9
            length = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
            rd.add(name, lay, pts * scale, closed=closed, curved=length * scale)
        else:
            rd.skipped.append(name)
            rd.warnings.append(f"{label}: a {kind} is not read (only lines, arcs, circles, "
                               "polylines, splines and ellipses are): skipped")
            continue
        loop_layers.append(lay)
    return rd, unit, layer, loop_layers


def _polyline(verts: list[tuple[float, float, float]], closed: bool, tol: float,
              ) -> tuple[FloatArray, tuple[tuple[float, float], float] | None, float]:
    """A polyline with bulges flattened (drawing units, OCS): its points, its circle when
    all its segments are arcs of one circle making a whole turn, and its curved length."""
    pts: list[FloatArray] = [np.array(verts[0][:2], dtype=float)[None, :]]
    n = len(verts)
    segments = n if closed else n - 1
    circles: set[tuple[tuple[float, float], float]] = set()
    curved = 0.0
    not_round = False
    sweep_total = 0.0
    for k in range(segments):
        p0 = np.array(verts[k][:2], dtype=float)
        p1 = np.array(verts[(k + 1) % n][:2], dtype=float)
        bulge = float(verts[k][2])
        if bulge == 0.0 or np.hypot(*(p1 - p0)) == 0.0:
            pts.append(p1[None, :])
            not_round = True
            continue
        arc, circle, length = _bulge_arc(p0, p1, bulge, tol)
        pts.append(arc[1:])
        curved += length
        sweep_total += 4.0 * math.atan(abs(bulge))
        circles.add(((round(circle[0][0], 9), round(circle[0][1], 9)), round(circle[1], 9)))
    out = np.concatenate(pts)
    if closed:
        out = out[:-1] if np.hypot(*(out[-1] - out[0])) == 0.0 else out
    one = None
    if closed and not not_round and len(circles) == 1 and \
            abs(sweep_total - 2.0 * math.pi) < 1e-9:
        one = circles.pop()
    return out, one, curved


# --------------------------------------------------------------------------- SVG

def _read_svg(path: str, *, layer: str | None, units: str | None, tol: float,
              ) -> tuple[_Reader, str, str | None, list[str]]:
    se = _lib("svgelements")
    try:
        svg = se.SVG.parse(path, reify=True, ppi=96.0)
    except (OSError, UnicodeDecodeError) as exc:
        raise FileFormatError(path, "", _first_line(exc), "a readable SVG file") from None
    except Exception as exc:  # the XML parser's errors
        raise FileFormatError(path, "", _first_line(exc), "an SVG file (XML)") from None
    if not isinstance(svg, se.SVG):
        raise FileFormatError(path, "", "no <svg> element", "an SVG file")
    warnings: list[str] = []
    # User space: px coordinates back through the root's viewBox transform.
    root = se.Matrix(svg.viewbox_transform) if svg.viewbox is not None else se.Matrix()
    inv = ~root
    width = svg.values.get("width")
    size_mm = None
    if width is not None:
        length = se.Length(width)
        unit = (length.units or "").lower()
        if unit in _SVG_ABSOLUTE:
            size_mm = float(length.amount) * _SVG_ABSOLUTE[unit]
    if units is not None:
        scale = UNITS_MM[units]
        unit_name = units
        if size_mm is not None:
            warnings.append(f"the SVG's width says {width}; its user unit read as {units} "
                            "(--units)")
    elif size_mm is None:
        raise FileFormatError(path, "<svg> width", width if width is not None else "none",
                              "a width in mm, cm, in, pt or pc (an SVG's px have no physical "
                              "size): give --units (mm, in, ...) to pushplan import")
    else:
        vb_w = float(svg.viewbox.width) if svg.viewbox is not None else \
            float(se.Length(width).value(ppi=96.0))
        scale = size_mm / vb_w
        unit_name = f"mm (width {width}, {vb_w:.6g} user units)"
    rd = _Reader(path, "SVG", scale, tol)
    rd.warnings = warnings
    t = tol / scale  # in user units
    layers: list[str] = []
    found: list[str] = []
    count = [0]

    def user(pt: Any) -> FloatArray:
        q = inv.point_in_matrix_space(pt)
        return np.array([float(q.x), float(q.y)])

    def walk(group: Any, labels: tuple[str, ...]) -> None:
        for el in group:
            if isinstance(el, (se.Group, se.Use)):  # a <use> holds its copy
                names = {str(n) for n in (
                    el.values.get("{http://www.inkscape.org/namespaces/inkscape}label"),
                    el.values.get("inkscape:label"), el.id) if n}
                found.extend(names)
                walk(el, labels + tuple(sorted(names)))
            elif isinstance(el, se.Shape):
                count[0] += 1
                label = labels[-1] if labels else ""
                if layer is not None and layer.casefold() not in {n.casefold() for n in labels}:
                    continue
                tag = el.values.get("tag", type(el).__name__.lower())
                name = f"<{tag} id='{el.id}'>" if el.id else f"<{tag}> {count[0]}"
                _svg_shape(rd, se, el, name, label, user, t)
                layers.append(label)

    walk(svg, ())
    if layer is not None and layer.casefold() not in {f.casefold() for f in found}:
        raise InputError("--layer", layer, "a group of the drawing (by id or label: "
                         + (", ".join(sorted(set(found))) or "none") + ")")
    return rd, unit_name, layer, layers


def _svg_shape(rd: _Reader, se: Any, el: Any, name: str, layer: str, user: Any,
               t: float) -> None:
    """One SVG shape (already transformed, in px) as pieces or loops (mm, y up)."""
    scale = rd.scale

    def mm(p: FloatArray) -> FloatArray:
        return np.column_stack([p[:, 0], -p[:, 1]]) * scale + 0.0  # y up, no -0.0

    if isinstance(el, (se.Circle, se.Ellipse)):
        # A reified circle: its centre and two radii, in px; round when they are equal.
        # A circle or ellipse may keep a transform that reifying cannot fold into it.
        m = el.transform

        def at(x: float, y: float) -> FloatArray:
            return np.asarray(user(m.point_in_matrix_space(se.Point(x, y))))

        c = at(el.cx, el.cy)
        va, vb = at(el.cx + el.rx, el.cy) - c, at(el.cx, el.cy + el.ry) - c
        ra, rb = float(np.hypot(*va)), float(np.hypot(*vb))
        if ra > 0 and abs(ra - rb) <= 1e-9 * max(ra, rb) and \
                abs(float(va @ vb)) <= 1e-9 * ra * rb:
            rd.add(name, layer, mm(flatten_arc(c, ra, 0.0, 2.0 * math.pi, t)), closed=True,
                   circle=((float(c[0]) * scale, -float(c[1]) * scale), ra * scale),
                   curved=2.0 * math.pi * ra * scale)
            return
    path = se.Path(el)
    path.reify()  # the shape's own transform into its segments
    for sub in path.as_subpaths():
        pts: list[FloatArray] = []
        curved = 0.0
        closed = False
        circles: set[tuple[float, float, float]] = set()
        sweep = 0.0
        not_round = False
        for seg in sub:
            if isinstance(seg, se.Move):
                if seg.end is not None:
                    pts = [user(seg.end)[None, :]]
                continue
            if not pts:
                continue
            if isinstance(seg, se.Close):
                closed = True
                not_round = not_round or np.hypot(*(user(seg.end) - pts[0][0])) > 0 \
                    if seg.end is not None else not_round
                continue
            if isinstance(seg, (se.Line,)):
                pts.append(user(seg.end)[None, :])
                not_round = True
                continue
            if isinstance(seg, se.Arc):
                # The ellipse's centre and the ends of its axes (prx, pry), in user units.
                c = user(seg.center)
                r0 = float(np.hypot(*(user(seg.prx) - c)))
                r1 = float(np.hypot(*(user(seg.pry) - c)))
                radius = max(r0, r1)
                circular = abs(r0 - r1) <= 1e-9 * radius
                n = arc_steps(radius, float(seg.sweep), t) if circular \
                    else _steps(abs(float(seg.sweep)) * math.sqrt(radius / (8 * t)), t)
                q = np.array([user(seg.point(k / n)) for k in range(1, n + 1)])
                pts.append(q)
                length = float(np.sum(np.hypot(*np.diff(np.vstack([pts[-2][-1:], q]),
                                                         axis=0).T)))
                curved += length
                sweep += abs(float(seg.sweep))
                if circular:
                    circles.add((round(float(c[0]), 9), round(float(c[1]), 9),
                                 round(radius, 9)))
                else:
                    not_round = True  # an elliptical arc
                continue
            # Bézier curves (quadratic, cubic)
            ctrl = [seg.start, *(getattr(seg, k) for k in ("control", "control1", "control2")
                                 if hasattr(seg, k)), seg.end]
            cu = np.array([user(p) for p in ctrl])
            n = bezier_steps(cu, t)
            q = np.array([user(seg.point(k / n)) for k in range(1, n + 1)])
            pts.append(q)
            curved += float(np.sum(np.hypot(*np.diff(np.vstack([pts[-2][-1:], q]),
                                                     axis=0).T)))
            not_round = True
        if not pts:
            continue
        arr = np.concatenate(pts)
        circle = None
        if closed and not not_round and len(circles) == 1 and \
                abs(sweep - 2.0 * math.pi) < 1e-9:
            cx, cy, r = circles.pop()
            circle = ((cx * scale, -cy * scale), r * scale)
        rd.add(name, layer, mm(arr), closed=closed, circle=circle, curved=curved * scale)


# --------------------------------------------------------------------------- meshes

def _rest_face(mesh: Any, rest_face: str | None, path: str) -> tuple[FloatArray, FloatArray,
                                                                     str]:
    """The flat face the mesh rests on: its outward normal, a point of it, its name."""
    facets = [np.asarray(f) for f in mesh.facets]
    in_facet = np.zeros(len(mesh.faces), dtype=bool)
    for f in facets:
        in_facet[f] = True
    groups = facets + [np.array([i]) for i in np.flatnonzero(~in_facet)]
    verts = np.asarray(mesh.vertices)
    normals = np.empty((len(groups), 3))
    points = np.empty((len(groups), 3))
    for k, g in enumerate(groups):
        # The plane that fits the flat face's vertices best (single-precision files tilt
        # each triangle's own normal a little): their mean, the normal of least spread.
        on = verts[np.unique(mesh.faces[g])]
        points[k] = on.mean(axis=0)
        n = np.linalg.svd(on - points[k])[2][-1]
        normals[k] = n if float(n @ mesh.face_normals[g[0]]) > 0 else -n
    areas = np.array([float(np.sum(mesh.area_faces[g])) for g in groups])
    size = float(np.max(mesh.extents))
    slack = 1e-6 * max(size, float(np.max(np.abs(verts))))  # single-precision files
    on_hull = np.array([float(np.max((verts - p) @ n)) <= slack
                        for p, n in zip(points, normals, strict=True)])

    def name(k: int) -> str:
        g = groups[k]
        return f"the flat face of {len(g)} triangles (face {int(g.min())}, normal " \
               f"{_vec(normals[k])}, {areas[k]:.6g} mm²)"

    if rest_face is None:
        cand = np.flatnonzero(on_hull)
        if not len(cand):
            raise FileFormatError(path, "mesh", "no flat face on its convex hull",
                                  "a part with a flat face to rest on (or give --rest-face)")
        k = int(cand[np.argmax(areas[cand])])
        return normals[k], points[k], name(k)
    text = rest_face.strip()
    if "," in text:
        parts = text.split(",")
        try:
            want = np.array([float(p) for p in parts])
        except ValueError:
            want = np.zeros(0)
        if want.shape != (3,) or not np.all(np.isfinite(want)) or not np.hypot(*want[:2],
                                                                                 ) + abs(want[2]):
            raise InputError("--rest-face", rest_face, "a face index or a normal nx,ny,nz "
                             "(3 finite numbers, not all 0)")
        want = want / np.linalg.norm(want)
        cos = normals @ want
        k = int(np.argmax(np.where(on_hull, cos, -2.0)))
        angle = math.degrees(math.acos(min(1.0, max(-1.0, float(cos[k])))))
        if angle > _REST_NORMAL_TOL_DEG:
            raise InputError("--rest-face", rest_face, "the outward normal of a flat face the "
                             f"part can rest on, within {_REST_NORMAL_TOL_DEG:g} deg (the "
                             f"nearest is {_vec(normals[k])}, {angle:.3g} deg away)")
        return normals[k], points[k], name(k)
    try:
        index = int(text)
    except ValueError:
        raise InputError("--rest-face", rest_face, "a face index or a normal nx,ny,nz") \
            from None
    if not 0 <= index < len(mesh.faces):
        raise InputError("--rest-face", rest_face, f"a face index from 0 to "
                         f"{len(mesh.faces) - 1}")
    k = next(i for i, g in enumerate(groups) if index in g)
    if not on_hull[k]:
        raise InputError("--rest-face", rest_face, "a face the part can rest on (on its "
                         f"convex hull; face {index} is {name(k)}, not)")
    return normals[k], points[k], name(k)


def _vec(v: Any) -> str:
    return "(" + ", ".join(f"{x:.4g}" + "" for x in np.round(np.asarray(v, float), 6) + 0.0) \
        + ")"


def _section_loops(mesh: Any, z: float) -> list[FloatArray]:
    """The closed loops of the mesh's section at height z (x, y), unordered."""
    sec = mesh.section(plane_origin=[0.0, 0.0, z], plane_normal=[0.0, 0.0, 1.0])
    if sec is None:
        return []
    v = np.asarray(sec.vertices)[:, :2]
    loops = []
    for ent in sec.entities:
        idx = np.asarray(ent.points)
        if len(idx) > 2 and idx[0] == idx[-1]:
            loops.append(v[idx[:-1]])
        else:
            loops.append(v[idx])  # open: reported by the caller
    return loops


def _read_mesh(path: str, *, units: str | None, tol: float, finger_height: float | None,
               rest_face: str | None) -> Drawing:
    trimesh = _lib("trimesh")
    shapely = _lib("shapely")
    try:
        mesh = trimesh.load(path, force="mesh", process=True)
    except (OSError, UnicodeDecodeError) as exc:
        raise FileFormatError(path, "", _first_line(exc), "a readable mesh file") from None
    except Exception as exc:  # the format readers' errors
        kind = Path(path).suffix[1:].upper()
        raise FileFormatError(path, "", _first_line(exc), f"a {kind} mesh") from None
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise FileFormatError(path, "mesh", "no triangles", "a mesh of a solid part")
    warnings: list[str] = []
    meta = getattr(mesh, "units", None)
    if units is not None:
        factor, unit_name = UNITS_MM[units], units
    elif meta is not None:  # the file's own unit, by trimesh's names
        try:
            factor = float(trimesh.units.unit_conversion(str(meta), "millimeters"))
        except (ValueError, KeyError, TypeError):
            raise FileFormatError(path, "units", str(meta), "a unit of length (or give "
                                  "--units)") from None
        unit_name = str(meta)
    else:
        factor, unit_name = 1.0, "mm"
        warnings.append(f"{Path(path).name} states no unit: read as millimetres "
                        "(give --units otherwise)")
    mesh.apply_scale(factor)
    if not mesh.is_watertight:
        edges = trimesh.grouping.group_rows(mesh.edges_sorted, require_count=1)
        raise FileFormatError(path, "mesh", f"{len(edges)} edges with one face only (open)",
                              "a closed (watertight) mesh: its volume gives the centre of mass")
    if mesh.volume < 0:
        mesh.invert()
    if not mesh.volume > 0:
        raise FileFormatError(path, "mesh", f"a volume of {mesh.volume:.6g} mm³",
                              "a solid with a volume")
    normal, point, face = _rest_face(mesh, rest_face, path)
    turn = trimesh.geometry.align_vectors(normal, [0.0, 0.0, -1.0])
    mesh.apply_transform(turn)
    p = (turn @ np.append(point, 1.0))[:3]
    mesh.apply_translation([0.0, 0.0, -p[2]])
    height = float(mesh.bounds[1][2])
    if finger_height is None:
        z = height / 2.0
    else:
        if not 0.0 < finger_height < height:
            raise InputError("--finger-height", finger_height,
                             f"a height above the support and below the part's top "
                             f"(0 < h < {height:.6g} mm)")
        z = float(finger_height)
    com3 = np.asarray(mesh.center_mass, dtype=float)
    verts = np.asarray(mesh.vertices)
    foot = shapely.MultiPoint(verts[np.abs(verts[:, 2]) <= 1e-6 * max(height, 1.0)][:, :2])
    if not foot.convex_hull.contains(shapely.Point(com3[:2])):
        warnings.append(f"the centre of mass lies outside {face}: the part would tip over "
                        "from it (--rest-face picks another)")

    def section(h: float) -> tuple[Any, list[FloatArray]]:
        loops = _section_loops(mesh, h)
        polys = [shapely.Polygon(lp) for lp in loops if len(lp) >= 3]
        polys = sorted(polys, key=lambda q: -q.area)
        return polys, loops

    polys, loops = section(z)
    where = f"section at z = {z:.6g} mm"
    if not polys:
        raise FileFormatError(path, where, "nothing", "a section of the part")
    outer = polys[0]
    inner = []
    for q in polys[1:]:
        if outer.contains(q):
            inner.append(q)
        else:
            raise FileFormatError(path, where, f"{len(polys)} separate loops",
                                  "one piece at the finger height (one outer loop)")
    if not outer.is_valid:
        raise FileFormatError(path, where, "a loop that crosses itself", "a simple outline")
    worst, worst_z = 0.0, z
    for k in range(_SECTION_LEVELS):
        h = height * (k + 0.5) / _SECTION_LEVELS
        other, _ = section(h)
        if not other:
            continue
        d = float(outer.exterior.hausdorff_distance(other[0].exterior))  # what fingers touch
        if d > worst:
            worst, worst_z = d, h
    if worst > max(tol, 1e-6 * height):
        warnings.append(f"the section changes over the part's height: at z = {worst_z:.3g} "
                        f"mm it lies up to {worst:.3g} mm from the section at the finger "
                        f"height z = {z:.3g} mm (the outline is the latter; --finger-height "
                        "moves it)")
    ring = np.asarray(outer.exterior.coords)[:-1]
    if inner:
        warnings.append(f"the section has {len(inner)} hole(s): the centre of mass includes "
                        "them, the part file does not list them")
    com = (float(com3[0]), float(com3[1]))
    entities = (f"{face} at z = 0", f"the section at z = {z:.6g} mm",
                f"the centre of mass of the volume {mesh.volume:.6g} mm³")
    return Drawing(name=Path(path).stem or "part", source=Path(path).name, kind="mesh",
                   outline=tuple((float(x), float(y)) for x, y in ring), com=com,
                   units=unit_name, chord_tol=tol, entities=entities,
                   warnings=tuple(warnings),
                   height=height, finger_height=z, volume=float(mesh.volume), path=path)


# --------------------------------------------------------------------------- the part

def read_drawing(path: PathLike, *, layer: str | None = None, units: str | None = None,
                 chord_tol: float = DEFAULT_CHORD_TOL, finger_height: float | None = None,
                 rest_face: str | None = None) -> Drawing:
    """Read a drawing (DXF, SVG) or a mesh (STL, OBJ, PLY) as a part, in millimetres.

    Parameters
    ----------
    path : str or path
        The file; its suffix says its format.
    layer : str, optional
        Read only this DXF layer (or SVG group, by id or Inkscape label).
    units : str, optional
        The drawing's unit (a key of :data:`UNITS_MM`), over what the file says.
    chord_tol : float
        Curves are flattened so that no chord lies farther than this from them, mm.
    finger_height : float, optional
        A mesh's section height above the support, mm (default: half its height).
    rest_face : str, optional
        A mesh's face to rest on: a triangle's index, or an outward normal ``nx,ny,nz``
        (default: the largest flat face on its convex hull).
    """
    name = str(path)
    suffix = Path(name).suffix.lower()
    if suffix not in CAD_SUFFIXES:
        raise FileFormatError(name, "", suffix or "no suffix", "a drawing: "
                              + ", ".join(CAD_SUFFIXES))
    if not (isinstance(chord_tol, (int, float)) and math.isfinite(chord_tol)
            and chord_tol >= MIN_CHORD_TOL):
        raise InputError("--chord-tol-mm", chord_tol,
                         f"a tolerance of at least {MIN_CHORD_TOL:g} mm")
    if units is not None and units not in UNITS_MM:
        raise InputError("--units", units, "one of " + ", ".join(UNITS_MM))
    p = Path(name)
    if not p.exists():
        raise FileFormatError(name, "", name, "an existing file")
    if p.is_dir():
        raise FileFormatError(name, "", name, "a file, not a folder")
    if suffix in _MESH_SUFFIXES:
        if layer is not None:
            raise InputError("--layer", layer, "a drawing (DXF or SVG) for --layer: a mesh "
                             "has no layers")
        return _read_mesh(name, units=units, tol=chord_tol, finger_height=finger_height,
                          rest_face=rest_face)
    for option, value in (("--finger-height", finger_height), ("--rest-face", rest_face)):
        if value is not None:
            raise InputError(option, value, f"a mesh (STL, OBJ, PLY) for {option}")
    reader = _read_dxf if suffix == ".dxf" else _read_svg
    try:
        rd, unit, chosen, layers = reader(name, layer=layer, units=units, tol=chord_tol)
    except InputError as exc:  # a curve's steps, counted in the drawing's unit: in mm
        if exc.field != "--chord-tol-mm":
            raise
        raise InputError(exc.field, chord_tol, exc.expected) from None
    rd.chain()
    outline, inner = rd.part_loops(layers if chosen is None else [])
    for what, lp in [("outline", outline), *(("hole", q) for q in inner)]:
        if len(lp.points) > MAX_VERTICES:
            raise InputError("--chord-tol-mm", chord_tol, f"a tolerance that flattens the "
                             f"{what} {lp.name} to at most {MAX_VERTICES} vertices (it has "
                             f"{len(lp.points)})")
    holes = tuple(lp.circle for lp in inner if lp.circle is not None)
    cutouts = tuple(tuple(map(tuple, lp.points.tolist())) for lp in inner if lp.circle is None)
    if outline.circle is not None:
        rd.warnings.append(f"the outline {outline.name} is a circle: it has no corner to push")
    entities = (f"outline {outline.name}",) + tuple(
        f"{'hole' if lp.circle is not None else 'cut-out'} {lp.name}" for lp in inner)
    bound = _com_bound(outline, inner, holes, chord_tol)
    return Drawing(name=Path(name).stem or "part", source=Path(name).name, kind=rd.kind,
                   outline=tuple(map(tuple, outline.points.tolist())),  # type: ignore[arg-type]
                   holes=holes, cutouts=cutouts,  # type: ignore[arg-type]
                   units=unit, chord_tol=chord_tol, entities=entities,
                   warnings=tuple(rd.warnings), com_bound=bound, layer=chosen, path=name)


def _com_bound(outline: _Loop, inner: list[_Loop],
               holes: tuple[tuple[tuple[float, float], float], ...], tol: float) -> float:
    """The bound of ``docs/cad.md`` on the plate CoM's flattening error, mm.

    The flattened and the drawn region differ by at most the band within ``tol`` of the
    curved boundary (area ≤ tol · L, L the curved length), every point of it within R of
    the flattened CoM; hence |ΔG| ≤ tol · L · R / A, A the flattened plate's area. Round
    holes are exact discs and add nothing.
    """
    area = float(outline.polygon.area) - sum(math.pi * r * r for _, r in holes) - \
        sum(float(lp.polygon.area) for lp in inner if lp.circle is None)
    curved = outline.curved + sum(lp.curved for lp in inner if lp.circle is None)
    if curved == 0.0 or area <= 0:
        return 0.0
    xy = np.asarray(outline.points)
    reach = float(np.max(np.ptp(xy, axis=0))) * math.sqrt(2.0) + tol
    return tol * curved * reach / area


def _plate(drawing: Drawing, density: float | None, mass: float | None,
           ) -> tuple[Part, dict[str, Any]]:
    """The part and the part file's content for a drawing and its body's mass."""
    outline = drawing.outline
    doc: dict[str, Any] = {"name": drawing.name, "outline_mm": [list(v) for v in outline]}
    holes = drawing.holes
    hole_rows = [{"center_mm": list(c), "radius_mm": r} for c, r in holes]
    try:
        if drawing.com is not None:  # a mesh: the volume's centre of mass
            part = Part(outline, drawing.com, name=drawing.name)
            doc["com_mm"] = list(part.com)
            return part, doc
        if not drawing.cutouts and (density is not None or mass is not None):
            area = abs(float(signed_area(outline))) - sum(math.pi * r * r for _, r in holes)
            rho = density if density is not None else mass / area  # type: ignore[operator]
            part = Part.from_mass(outline, areal_density=rho, holes=holes, name=drawing.name,
                                  mass_unit="g")
            body = {"areal_density_g_per_mm2": density} if density is not None else \
                {"mass_g": mass}
            doc["mass"] = {"body": body, "holes": hole_rows} if holes else {"body": body}
            return part, doc
        # The centre of mass of a uniform plate (independent of its density), with the
        # cut-outs taken out as polygons.
        ref = Part.from_mass(outline, areal_density=1.0, holes=holes, name=drawing.name)
        com = np.asarray(ref.com)
        total = ref.mass
        if drawing.cutouts:
            moment = com * total
            for cut in drawing.cutouts:
                a = abs(float(signed_area(cut)))
                moment = moment - a * centroid(cut)
                total -= a
            if not total > 0:
                raise InputError("mass", total, "a plate with material left (holes smaller "
                                 "than the outline)")
            com = moment / total
        m = math.nan
        if density is not None:
            m = density * total
        elif mass is not None:
            m = float(mass)
        part = Part(outline, (float(com[0]), float(com[1])), name=drawing.name, mass=m,
                    holes=holes, mass_unit="g")
        doc["com_mm"] = list(part.com)
        return part, doc
    except InputError as exc:
        raise _named(drawing, exc) from None


def _named(drawing: Drawing, exc: InputError) -> FileFormatError:
    """A part's error with the drawing's entity named instead of the part's field."""
    fld = exc.field
    entity = "outline"
    if fld.startswith("holes["):
        k = int(fld[6:fld.index("]")])
        names = [e for e in drawing.entities if e.startswith("hole ")]
        entity = names[k][5:] if k < len(names) else fld
    elif fld == "com":
        entity = "centre of mass"
    elif fld.startswith("outline"):
        entity = next((e[8:] for e in drawing.entities if e.startswith("outline ")), "outline")
    return FileFormatError(drawing.path or drawing.source, entity, exc.value, exc.expected)


def drawing_part(drawing: Drawing, *, density: float | None = None,
                 mass: float | None = None) -> Part:
    """The part a drawing describes (``density`` g/mm², or the body's ``mass`` g)."""
    return _plate(drawing, density, mass)[0]


def part_document(drawing: Drawing, *, density: float | None = None,
                  mass: float | None = None) -> dict[str, Any]:
    """The part file's content for a drawing (see ``docs/parts.md``).

    With ``density`` or ``mass`` and only round holes, the file holds the body's mass and
    the holes (``mass``); otherwise the plate's centre of mass (``com_mm``): a part file's
    holes are round and need the body's mass, and a mesh's centre of mass comes from its
    volume.
    """
    return _plate(drawing, density, mass)[1]


def source_comment(drawing: Drawing, doc: dict[str, Any]) -> str:
    """The part file's heading comment: the source file and what was read from it."""
    lines = [f"Imported by pushplan import from {drawing.source} ({drawing.kind}, units "
             f"{drawing.units}, chord tolerance {drawing.chord_tol:g} mm"
             + (f", layer {drawing.layer}" if drawing.layer else "") + ")."]
    lines += [f"  {e}" for e in drawing.entities]
    if drawing.kind == "mesh":
        lines.append(f"  height {drawing.height:.6g} mm, outline = section at the finger "
                     f"height {drawing.finger_height:.6g} mm")
    if drawing.com_bound > 0:
        lines.append(f"  flattening moves the plate's centre of mass by at most "
                     f"{drawing.com_bound:.3g} mm")
    if "com_mm" in doc and drawing.holes:
        holes = ", ".join(f"centre {_xy(c)} radius {r:.6g}" for c, r in drawing.holes)
        lines.append(f"  round holes (in com_mm; give --density or --mass-g to list them): "
                     f"{holes}")
    lines += [f"  warning: {w}" for w in drawing.warnings]
    return "".join(f"# {line}\n" for line in lines)

