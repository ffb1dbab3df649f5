"""What a drawing gives: :class:`Drawing`, the part read from a drawing or a mesh in mm.

Also the units and chord tolerances every format reader shares, and the readers' helpers:
:func:`_lib` imports a CAD library (ezdxf, svgelements, trimesh, shapely) when a file
needs it, or says which extra to install; :func:`_first_line`, :func:`_xy` and
:func:`_vec` put an exception, a point and a vector into an error message.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import MissingExtraError

#: The file suffixes read as drawings (the rest are part files).
CAD_SUFFIXES = (".dxf", ".svg", ".stl", ".obj", ".ply")
_MESH_SUFFIXES = (".stl", ".obj", ".ply")
#: Millimetres per unit, for ``--units``.
UNITS_MM = {"um": 1e-3, "mm": 1.0, "cm": 10.0, "dm": 100.0, "m": 1000.0, "in": 25.4,
            "ft": 304.8, "yd": 914.4}
#: The default chord tolerance, mm: no chord of a flattened curve lies farther from it.
DEFAULT_CHORD_TOL = 0.01
#: The finest chord tolerance, mm (finer ones would flatten a curve to millions of points).
MIN_CHORD_TOL = 1e-6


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


def _vec(v: Any) -> str:
    return "(" + ", ".join(f"{x:.4g}" + "" for x in np.round(np.asarray(v, float), 6) + 0.0) \
        + ")"

