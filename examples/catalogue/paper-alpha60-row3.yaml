# Balorda & Bajd 1994, Table I, row 3: the alpha = 60 deg Plexiglas part with the 50 g weight in hole 3.
# Derived by examples/paper_parts.py (docs/parts.md); vertex 0 is the pushed corner.
name: paper-alpha60-row3
outline_mm: [[0, 0], [140, 0], [140, 70], [40.41451884, 70]]
corner: 0
mass:
  body: {areal_density_g_per_mm2: 0.00714}
  holes:
    - {center_mm: [62.3778, 56.4575], radius_mm: 5}
    - {center_mm: [45.2838, 26.8134], radius_mm: 5}
    - {center_mm: [93.5366, 27.0298], radius_mm: 5}
  weights:
    - {position_mm: [93.5366, 27.0298], mass_g: 50, radius_mm: 5}
