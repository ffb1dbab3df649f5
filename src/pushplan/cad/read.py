"""Reading a drawing: the file and the options checked, the format's reader picked by the
suffix, the loops made into a :class:`~pushplan.cad.drawing.Drawing` with the bound on its
flattening error.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from ..errors import FileFormatError, InputError
from ..part import MAX_VERTICES
from .drawing import (
    _MESH_SUFFIXES,
    CAD_SUFFIXES,
    DEFAULT_CHORD_TOL,
    MIN_CHORD_TOL,
    UNITS_MM,
    Drawing,
)
from .dxf import _read_dxf
from .loops import _Loop
from .mesh import _read_mesh
from .svg import _read_svg

PathLike = str | os.PathLike[str]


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

