# Balorda & Bajd 1994, Table I, row 8: the alpha = 120 deg Plexiglas part with the 50 g weight in hole 2.
# Derived by examples/paper_parts.py (docs/parts.md); vertex 0 is the pushed corner.
name: paper-alpha120-row8
outline_mm: [[0, 0], [60, 0], [60, 90], [-40, 90], [-40, 69.2820323]]
corner: 0
mass:
  body: {areal_density_g_per_mm2: 0.00714}
  holes:
    - {center_mm: [14.7642, 70.2298], radius_mm: 5}
    - {center_mm: [-17.6840, 70.0245], radius_mm: 5}
    - {center_mm: [5.9334, 30.5937], radius_mm: 5}
  weights:
    - {position_mm: [-17.6840, 70.0245], mass_g: 50, radius_mm: 5}
