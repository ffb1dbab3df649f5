"""SVG drawings, read with svgelements: every shape of the drawing (paths, circles, ellipses,
polygons, ...) transformed into user units, sized by the root's ``width``, y turned up.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import FileFormatError, InputError
from ..geometry import FloatArray
from .drawing import UNITS_MM, _first_line, _lib
from .flatten import _steps, arc_steps, bezier_steps, flatten_arc
from .loops import _Reader

#: SVG lengths that fix a drawing's size, in mm.
_SVG_ABSOLUTE = {"mm": 1.0, "cm": 10.0, "in": 25.4, "pt": 25.4 / 72.0, "pc": 25.4 / 6.0,
                 "q": 0.25}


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

