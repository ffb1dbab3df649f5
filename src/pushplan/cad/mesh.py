"""Solid meshes (STL, OBJ, PLY), read with trimesh: the part resting on a flat face, its outline
the section at the finger height, its centre of mass that of its volume.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import FileFormatError, InputError
from ..geometry import FloatArray
from .drawing import UNITS_MM, Drawing, _first_line, _lib, _vec

#: The flat faces a mesh may rest on: its normal within this angle of --rest-face's.
_REST_NORMAL_TOL_DEG = 1.0
#: Heights at which a mesh's section is compared with the one at the finger height.
_SECTION_LEVELS = 9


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
    """The mesh file as a part: resting on its face ``rest_face``, the outline its section at
    ``finger_height``, the centre of mass that of its volume."""
    trimesh = _lib("trimesh")
    shapely = _lib("shapely")
    mesh, unit_name, warnings = _load_mesh(trimesh, path, units)
    height, z, face = _rest(trimesh, mesh, rest_face, finger_height, path)
    com3 = np.asarray(mesh.center_mass, dtype=float)
    verts = np.asarray(mesh.vertices)
    foot = shapely.MultiPoint(verts[np.abs(verts[:, 2]) <= 1e-6 * max(height, 1.0)][:, :2])
    if not foot.convex_hull.contains(shapely.Point(com3[:2])):
        warnings.append(f"the centre of mass lies outside {face}: the part would tip over "
                        "from it (--rest-face picks another)")
    outer, inner = _section(shapely, mesh, z, height, tol, path, warnings)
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


def _load_mesh(trimesh: Any, path: str, units: str | None) -> tuple[Any, str, list[str]]:
    """The file's mesh in mm, closed, its faces turned outwards; the unit it was read in and
    a warning when the file states none."""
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
    return mesh, unit_name, warnings


def _rest(trimesh: Any, mesh: Any, rest_face: str | None, finger_height: float | None,
          path: str) -> tuple[float, float, str]:
    """Turn and move ``mesh`` onto its rest face (:func:`_rest_face`) on the support z = 0:
    the part's height, the finger height (checked; half the height by default) and the
    face's name."""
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
    return height, z, face


def _section(shapely: Any, mesh: Any, z: float, height: float, tol: float, path: str,
             warnings: list[str]) -> tuple[Any, list[Any]]:
    """The section at the finger height z: its outer loop and the loops inside it (shapely
    polygons), checked; a warning in ``warnings`` when the section at another height lies
    farther than ``tol`` from it."""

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
    return outer, inner
