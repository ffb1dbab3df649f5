"""``pushplan import``: a drawing (DXF, SVG) or mesh (STL, OBJ, PLY) as a part file."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..output import check_output_path, write_atomic
from ._common import parse_number

__all__ = ["register", "run"]


def register(sub: Any) -> None:
    from ..cad import DEFAULT_CHORD_TOL, UNITS_MM

    p = sub.add_parser(
        "import", help="read a part from a drawing (DXF, SVG) or a mesh (STL, OBJ, PLY)",
        description="Write a part file from a drawing or a mesh (docs/cad.md): the largest "
                    "closed loop is the outline, the loops inside it its holes; curves are "
                    "flattened within --chord-tol-mm. A mesh rests on its largest flat face "
                    "(or --rest-face); the outline is its section at --finger-height and its "
                    "centre of mass that of its volume. Every command that takes a part "
                    "reads these files directly too, with the defaults.")
    p.add_argument("file", metavar="FILE", help="the drawing or mesh: .dxf, .svg, .stl, .obj "
                   "or .ply")
    p.add_argument("--layer", metavar="L",
                   help="read only the DXF layer L (an SVG: the group with id or label L)")
    p.add_argument("--units", metavar="U", choices=sorted(UNITS_MM, key=UNITS_MM.__getitem__),
                   help="the drawing's unit, over what the file says: "
                        + ", ".join(sorted(UNITS_MM, key=UNITS_MM.__getitem__))
                        + " (required for a unitless DXF or SVG; meshes default to mm)")
    mass = p.add_mutually_exclusive_group()
    mass.add_argument("--density", metavar="G_PER_MM2",
                      help="the plate's areal density, g/mm²: the file lists its round holes "
                           "and the CoM follows from them")
    mass.add_argument("--mass-g", metavar="M",
                      help="the plate's mass after its holes, g (as --density)")
    p.add_argument("--finger-height", metavar="MM",
                   help="a mesh's section height above the support, where the fingers touch "
                        "it (default: half the part's height)")
    p.add_argument("--rest-face", metavar="INDEX|NX,NY,NZ",
                   help="a mesh's face to rest on: a triangle's index or an outward normal "
                        "(default: the largest flat face on its convex hull)")
    p.add_argument("--chord-tol-mm", metavar="T", default=str(DEFAULT_CHORD_TOL),
                   help="flatten curves so that no chord lies farther than T from them, mm "
                        f"(default {DEFAULT_CHORD_TOL:g})")
    p.add_argument("-o", "--output", metavar="PART.yaml",
                   help="write the part file (YAML) to PART.yaml (default: print it)")
    p.add_argument("--force", action="store_true", help="overwrite an existing output file")
    p.set_defaults(func=run)


def _positive(option: str, text: str | None) -> float | None:
    if text is None:
        return None
    x = parse_number(option, text)
    if not x > 0:
        raise InputError(option, text, "a number > 0")
    return x


def run(args: argparse.Namespace) -> int:
    from ..cad import part_document, read_drawing, source_comment
    from ..io import _yaml

    density = _positive("--density", args.density)
    mass = _positive("--mass-g", args.mass_g)
    tol = _positive("--chord-tol-mm", args.chord_tol_mm)
    height = None
    if args.finger_height is not None:
        height = parse_number("--finger-height", args.finger_height)
    if args.output is not None:
        if Path(args.output).suffix.lower() not in (".yaml", ".yml"):
            raise InputError("--output", args.output, "a part file name ending in .yaml or "
                             ".yml (its comment names the source)")
        check_output_path(args.output, force=args.force, field="--output")
    if Path(args.file).suffix.lower() in (".stl", ".obj", ".ply") and density is not None:
        raise InputError("--density", args.density, "--mass-g or nothing for a mesh (its "
                         "centre of mass comes from its volume; an areal density is a plate's)")
    drawing = read_drawing(args.file, layer=args.layer, units=args.units,
                           chord_tol=tol if tol is not None else 0.0,
                           finger_height=height, rest_face=args.rest_face)
    if drawing.kind == "mesh" and mass is not None:
        raise InputError("--mass-g", args.mass_g, "nothing for a mesh (a part file with "
                         "the mesh's centre of mass holds no mass)")
    doc = part_document(drawing, density=density, mass=mass)
    text = source_comment(drawing, doc) + str(_yaml().safe_dump(
        doc, sort_keys=False, default_flow_style=None, width=100))
    if args.output is None:
        sys.stdout.write(text)
    else:
        write_atomic(args.output, text, force=args.force, field="--output")
        holes = len(doc.get("mass", {}).get("holes", []))
        com = "CoM from the body and its holes" if "mass" in doc else \
            f"CoM ({doc['com_mm'][0]:.6g}, {doc['com_mm'][1]:.6g}) mm"
        sys.stderr.write(f"{args.output}: {len(doc['outline_mm'])} vertices, {holes} holes, "
                         f"{com}, from {drawing.source}\n")
    for w in drawing.warnings:
        sys.stderr.write(f"warning: {w}\n")
    return 0
