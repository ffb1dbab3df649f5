"""Derive the paper's three Plexiglas parts and write their part files (``docs/parts.md``).

Balorda & Bajd (1994, §III) pushed Plexiglas polygons with corner angles α = 60°, 90° and
120°, each with three drilled holes; a 50 g weight in one hole gave the three centres of mass
of each α in Table I. The paper does not give the outlines or the holes, so they are derived
here: for an outline of uniform areal density ρ with three holes of radius a, the plate less
its holes has the mass m and the centre G; a weight W in hole j at h_j moves the centre to

    T_j = (m G + W h_j) / (m + W)   =>   h_j = G + (1 + m / W) (T_j − G).

G and m depend on the holes (their material is removed), so h is found by a fixed-point
iteration that converges in a few steps (the holes weigh little). The outlines are chosen so
that the three holes fall well inside. Run ``python examples/paper_parts.py --force`` to write
``examples/parts/paper-alpha*-row*.yaml`` again.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from pushplan.part import mass_centre
from pushplan.polygon import point_in_polygon
from pushplan.reference import TABLE_I

#: 6 mm Plexiglas (1.19 g/cm³): areal density in g/mm².
AREAL_DENSITY = 1.19e-3 * 6.0
#: The inserted weight (g) and the radius of the holes and of the weight (mm).
WEIGHT_G = 50.0
HOLE_RADIUS = 5.0


def _n_vertex(alpha_deg: float, length: float) -> list[float]:
    a = math.radians(alpha_deg)
    return [round(length * math.cos(a), 9), round(length * math.sin(a), 9)]


#: Outlines in each part's own frame, which is the pushed corner's part frame P: the corner
#: at the origin, its M facet along +x, its N facet at the angle α (counter-clockwise).
OUTLINES: dict[float, list[list[float]]] = {
    60.0: [[0.0, 0.0], [140.0, 0.0], [140.0, 70.0], _n_vertex(60.0, 70.0 / math.sin(
        math.radians(60.0)))],
    90.0: [[0.0, 0.0], [100.0, 0.0], [100.0, 80.0], [0.0, 80.0]],
    120.0: [[0.0, 0.0], [60.0, 0.0], [60.0, 90.0], [-40.0, 90.0], _n_vertex(120.0, 80.0)],
}


def holes_for(alpha_deg: float) -> np.ndarray:
    """The three hole centres (3, 2) that reproduce the Table I CoMs of this α."""
    outline = np.asarray(OUTLINES[alpha_deg])
    targets = np.array([[r.eta_mm, r.xi_mm] for r in TABLE_I if r.alpha_deg == alpha_deg])
    holes = targets.copy()
    for _ in range(50):
        g, m = mass_centre(outline, AREAL_DENSITY,
                           holes=tuple((tuple(h), HOLE_RADIUS) for h in holes))
        new = g + (1.0 + m / WEIGHT_G) * (targets - g)
        if np.max(np.abs(new - holes)) < 1e-12:
            break
        holes = new
    return holes


def part_yaml(alpha_deg: float, row: int, holes: np.ndarray, j: int) -> str:
    outline = OUTLINES[alpha_deg]
    lines = [
        f"# Balorda & Bajd 1994, Table I, row {row}: the alpha = {alpha_deg:g} deg Plexiglas "
        f"part with the {WEIGHT_G:g} g weight in hole {j + 1}.",
        "# Derived by examples/paper_parts.py (docs/parts.md); vertex 0 is the pushed corner.",
        f"name: paper-alpha{alpha_deg:g}-row{row}",
        "outline_mm: [" + ", ".join(f"[{x:.10g}, {y:.10g}]" for x, y in outline) + "]",
        "corner: 0",
        "mass:",
        f"  body: {{areal_density_g_per_mm2: {AREAL_DENSITY:.6g}}}",
        "  holes:",
    ]
    for h in holes:
        lines.append(f"    - {{center_mm: [{h[0]:.4f}, {h[1]:.4f}], radius_mm: {HOLE_RADIUS:g}}}")
    lines.append("  weights:")
    lines.append(f"    - {{position_mm: [{holes[j][0]:.4f}, {holes[j][1]:.4f}], "
                 f"mass_g: {WEIGHT_G:g}, radius_mm: {HOLE_RADIUS:g}}}")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(Path(__file__).parent / "parts"))
    ap.add_argument("--force", action="store_true", help="overwrite existing files")
    args = ap.parse_args()
    from pushplan.output import write_atomic

    for alpha in OUTLINES:
        holes = holes_for(alpha)
        outline = np.asarray(OUTLINES[alpha])
        assert np.all(point_in_polygon(holes, outline)), f"a hole outside the α={alpha} part"
        rows = [r.row for r in TABLE_I if r.alpha_deg == alpha]
        for j, row in enumerate(rows):
            path = Path(args.out) / f"paper-alpha{alpha:g}-row{row}.yaml"
            write_atomic(path, part_yaml(alpha, row, holes, j), force=args.force)
            print(f"{path}: holes {np.round(holes, 2).tolist()}")


if __name__ == "__main__":
    main()
