# Balorda & Bajd 1994, Table I, row 5: the alpha = 90 deg Plexiglas part with the 50 g weight in hole 2.
# Derived by examples/paper_parts.py (docs/parts.md); vertex 0 is the pushed corner.
name: paper-alpha90-row5
outline_mm: [[0, 0], [100, 0], [100, 80], [0, 80]]
corner: 0
mass:
  body: {areal_density_g_per_mm2: 0.00714}
  holes:
    - {center_mm: [27.3976, 49.5514], radius_mm: 5}
    - {center_mm: [27.8193, 18.9744], radius_mm: 5}
    - {center_mm: [72.5249, 19.3962], radius_mm: 5}
  weights:
    - {position_mm: [27.8193, 18.9744], mass_g: 50, radius_mm: 5}
