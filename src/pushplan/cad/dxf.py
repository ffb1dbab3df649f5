"""DXF drawings, read with ezdxf: lines, arcs, circles, polylines (with bulges), splines and
ellipses of the model space, block references exploded, in the unit of ``$INSUNITS``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import FileFormatError, InputError
from ..geometry import FloatArray
from .drawing import UNITS_MM, _first_line, _lib, _vec
from .flatten import _bulge_arc, flatten_arc
from .loops import _Reader

#: DXF ``$INSUNITS`` codes of the units above (0 is unitless).
_INSUNITS = {1: "in", 2: "ft", 4: "mm", 5: "cm", 6: "m", 10: "yd", 13: "um", 14: "dm"}
#: Entities that carry no geometry of the part (skipped without a word).
_DXF_SKIPPED = {"TEXT", "MTEXT", "DIMENSION", "ATTRIB", "ATTDEF", "POINT", "HATCH", "LEADER",
                "MLEADER", "VIEWPORT", "IMAGE", "WIPEOUT", "SOLID", "TRACE", "XLINE", "RAY",
                "TOLERANCE", "ACAD_TABLE", "MULTILEADER"}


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
    """The DXF file's entities (of ``layer`` if given) as a :class:`_Reader`'s curves in mm,
    the drawing's unit, the layer read and the layer of each curve."""
    ezdxf = _lib("ezdxf")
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
        lay = e.dxf.get("layer", "0")
        if _dxf_entity(rd, e, lay, t):
            loop_layers.append(lay)
    return rd, unit, layer, loop_layers


def _dxf_entity(rd: _Reader, e: Any, lay: str, t: float) -> bool:
    """Add one entity of layer ``lay`` to ``rd``, its curves flattened within ``t`` (drawing
    units); False when it is skipped (no geometry of the part, or not read)."""
    from ezdxf.math import OCS, Vec3

    scale = rd.scale
    kind = e.dxftype()
    name = f"{kind} #{e.dxf.handle}"
    label = f"{name} (layer {lay})"
    if kind in _DXF_SKIPPED:
        rd.skipped.append(name)
        return False
    ext = Vec3(e.dxf.get("extrusion", (0.0, 0.0, 1.0))) if e.dxf.hasattr("extrusion") \
        else Vec3(0, 0, 1)
    if kind in ("ARC", "CIRCLE", "LWPOLYLINE", "POLYLINE"):  # in their OCS
        if not ext.isclose(Vec3(0, 0, 1)) and not ext.isclose(Vec3(0, 0, -1)):
            raise rd.error(label, f"an entity in another plane (extrusion {_vec(ext)})",
                           "an entity in the XY plane of a flat drawing")
    ocs = OCS(ext)

    def wcs(pts: Any, ocs: Any = ocs) -> FloatArray:
        return np.asarray(np.array([[v.x, v.y] for v in ocs.points_to_wcs(
            [Vec3(p[0], p[1], 0.0) for p in pts])], dtype=float) * scale, dtype=float)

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
            return False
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
        return False
    return True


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

