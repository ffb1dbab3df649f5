"""Write the catalogue of everyday parts that ``pushplan sweep`` runs over (docs/sweep.md).

Six families of four sizes each, cut from steel or aluminium plate, and the nine parts of
Balorda & Bajd (1994), Table I, copied from examples/parts:

* L brackets and T brackets (non-convex outlines),
* washers with two flats (each round arc as 3 chords, a centre hole),
* hex nuts (a regular hexagon with its threaded hole),
* trapezoid plates,
* slotted plates (an open slot cut from one edge, one round hole).

Every centre of mass follows from the outline, the holes and the plate's areal density
(``mass: body: areal_density_g_per_mm2``). Run ``python make_catalogue.py [FOLDER]``; the
default folder is this script's. The output is the same, byte for byte, on every run.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
PAPER_PARTS = HERE.parent / "parts"

#: Areal densities, g/mm^2: steel (7.85 g/cm^3) and aluminium (2.70 g/cm^3) plate.
STEEL_3MM = 0.02355
STEEL_5MM = 0.03925
ALU_3MM = 0.0081
ALU_6MM = 0.0162


def _num(x: float) -> str:
    """A coordinate in mm, to 4 decimals, without trailing zeros."""
    text = f"{x:.4f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _pts(points: list[tuple[float, float]]) -> str:
    return "[" + ", ".join(f"[{_num(x)}, {_num(y)}]" for x, y in points) + "]"


def part_yaml(name: str, comment: str, outline: list[tuple[float, float]], density: float,
              holes: list[tuple[tuple[float, float], float]] = ()) -> str:
    """A part file: outline, plate density and round holes (mm, g)."""
    lines = [f"# {comment}", f"name: {name}", f"outline_mm: {_pts(outline)}", "mass:",
             f"  body: {{areal_density_g_per_mm2: {density}}}"]
    if holes:
        lines.append("  holes:")
        lines += [f"    - {{center_mm: [{_num(c[0])}, {_num(c[1])}], radius_mm: {_num(r)}}}"
                  for c, r in holes]
    return "\n".join(lines) + "\n"


def l_bracket(a: float, b: float, t: float) -> list[tuple[float, float]]:
    """An L of legs a (along x) and b (along y), both t thick."""
    return [(0, 0), (a, 0), (a, t), (t, t), (t, b), (0, b)]


def t_bracket(w: float, h: float, t: float, s: float) -> list[tuple[float, float]]:
    """A T: a bar w wide and t thick on top of a stem s wide, h tall overall."""
    x0, x1 = (w - s) / 2, (w + s) / 2
    return [(x0, 0), (x1, 0), (x1, h - t), (w, h - t), (w, h), (0, h), (0, h - t),
            (x0, h - t)]


def washer_arcs(radius: float, flat: float, segments: int = 8) -> list[tuple[float, float]]:
    """A disc of ``radius`` with two flats at y = ±flat (the arcs left and right of them),
    counter-clockwise from the lower flat's right end."""
    a = math.asin(flat / radius)  # angle of the flats' right ends: ±a
    pts = []
    for k in range(segments + 1):  # right arc: -a .. a
        phi = -a + 2 * a * k / segments
        pts.append((radius * math.cos(phi), radius * math.sin(phi)))
    for k in range(segments + 1):  # left arc: π - a .. π + a
        phi = math.pi - a + 2 * a * k / segments
        pts.append((radius * math.cos(phi), radius * math.sin(phi)))
    return pts


def hexagon(across_flats: float) -> list[tuple[float, float]]:
    """A regular hexagon centred at the origin, flats top and bottom."""
    r = across_flats / math.sqrt(3.0)  # the circumradius
    return [(r * math.cos(math.radians(60 * k)), r * math.sin(math.radians(60 * k)))
            for k in range(6)]


def trapezoid(bottom: float, top: float, height: float, shift: float,
              ) -> list[tuple[float, float]]:
    """Bottom edge on the x axis from 0; the top edge ``top`` long, its left end at ``shift``."""
    return [(0, 0), (bottom, 0), (shift + top, height), (shift, height)]


def slotted_plate(w: float, h: float, slot_w: float, slot_d: float,
                  ) -> list[tuple[float, float]]:
    """A w × h plate with an open slot slot_w wide and slot_d deep cut down from the top
    edge's middle."""
    x0, x1 = (w - slot_w) / 2, (w + slot_w) / 2
    return [(0, 0), (w, 0), (w, h), (x1, h), (x1, h - slot_d), (x0, h - slot_d), (x0, h),
            (0, h)]


def catalogue() -> dict[str, str]:
    """File name -> content of every generated part (not the paper's copies)."""
    out: dict[str, str] = {}
    for a, b, t, rho in ((80, 60, 35, STEEL_3MM), (100, 70, 40, ALU_6MM),
                         (90, 90, 45, STEEL_5MM), (120, 80, 50, ALU_3MM)):
        name = f"l-bracket-{a}x{b}x{t}"
        out[f"{name}.yaml"] = part_yaml(name, f"An L bracket, legs {a} and {b} mm, {t} mm wide.",
                                        l_bracket(a, b, t), rho)
    for w, h, t, s, rho in ((100, 80, 25, 50, STEEL_3MM), (120, 80, 25, 30, ALU_6MM),
                            (110, 90, 30, 60, STEEL_5MM), (130, 70, 25, 70, ALU_3MM)):
        name = f"t-bracket-{w}x{h}"
        out[f"{name}.yaml"] = part_yaml(
            name, f"A T bracket, bar {w} x {t} mm on a stem {s} mm wide, {h} mm tall.",
            t_bracket(w, h, t, s), rho)
    for d, f, hole, rho in ((90, 30, 15, STEEL_3MM), (100, 35, 20, STEEL_5MM),
                            (120, 45, 25, ALU_6MM), (140, 50, 30, ALU_3MM)):
        name = f"washer-flats-{d}"
        out[f"{name}.yaml"] = part_yaml(
            name, f"A washer of {d} mm with two flats {2 * f} mm apart and a {2 * hole} mm "
                  "hole (the round edge as 3 chords per arc).",
            washer_arcs(d / 2, f, 3), rho, [((0.0, 0.0), hole)])
    for s, hole, rho in ((75, 20, STEEL_5MM), (90, 24, STEEL_3MM), (110, 30, ALU_6MM),
                         (130, 36, ALU_3MM)):
        name = f"hex-nut-{s}"
        out[f"{name}.yaml"] = part_yaml(
            name, f"A hex nut (plate), {s} mm across the flats, a {2 * hole} mm hole.",
            hexagon(s), rho, [((0.0, 0.0), hole)])
    for bot, top, h, sh, rho in ((90, 55, 50, 15, ALU_3MM), (110, 40, 60, 50, STEEL_3MM),
                                 (80, 70, 45, 0, ALU_6MM), (120, 60, 70, 20, STEEL_5MM)):
        name = f"trapezoid-{bot}-{top}x{h}"
        out[f"{name}.yaml"] = part_yaml(
            name, f"A trapezoid plate: bottom {bot} mm, top {top} mm from x = {sh}, "
                  f"{h} mm high.", trapezoid(bot, top, h, sh), rho)
    for w, h, sw, sd, hole, rho in ((100, 70, 16, 30, (22, 20, 6), STEEL_3MM),
                                    (120, 80, 20, 40, (25, 25, 8), ALU_6MM),
                                    (80, 80, 12, 25, (20, 18, 5), STEEL_5MM),
                                    (140, 60, 24, 25, (30, 20, 8), ALU_3MM)):
        name = f"slotted-plate-{w}x{h}"
        out[f"{name}.yaml"] = part_yaml(
            name, f"A {w} x {h} mm plate with a {sw} x {sd} mm open slot and a "
                  f"{2 * hole[2]} mm hole.",
            slotted_plate(w, h, sw, sd), rho, [((hole[0], hole[1]), hole[2])])
    return out


def main(argv: list[str]) -> int:
    folder = Path(argv[0]) if argv else HERE
    folder.mkdir(parents=True, exist_ok=True)
    files = catalogue()
    for src in sorted(PAPER_PARTS.glob("paper-*.yaml")):  # Table I, as they are
        files[src.name] = src.read_text(encoding="utf-8")
    for name, text in sorted(files.items()):
        (folder / name).write_bytes(text.encode("utf-8"))
    print(f"{len(files)} parts written to {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
