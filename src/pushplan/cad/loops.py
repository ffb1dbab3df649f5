"""A drawing's curves made into the part's loops: open pieces chained end to end, closed loops
checked, the largest the outline and the others its holes and cut-outs.

Each format reader adds its curves, in mm, to a :class:`_Reader`; :meth:`_Reader.chain`
joins the open ones whose ends meet within the chord tolerance, and
:meth:`_Reader.part_loops` checks every loop with shapely (an area, no crossing, inside the
outline, apart from one another), naming the entities of the one that fails.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import FileFormatError
from ..geometry import FloatArray
from ..polygon import signed_area
from .drawing import _lib, _xy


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

