"""A drawing as a part: the :class:`~pushplan.part.Part` it describes, the part file's content
and the file's heading comment that names the source.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import FileFormatError, InputError
from ..part import Part
from ..polygon import centroid, signed_area
from .drawing import Drawing, _xy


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

