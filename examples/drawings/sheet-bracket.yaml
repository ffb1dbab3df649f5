# The part drawn in sheet-bracket.dxf, typed by hand: a bracket cut from 1.5 mm steel
# (7.85 g/cm³: 0.011775 g/mm²) with three drilled holes.
name: sheet-bracket
outline_mm: [[0, 0], [120, 0], [120, 40], [70, 40], [50, 80], [0, 80]]
mass:
  body: {areal_density_g_per_mm2: 0.011775}
  holes:
    - {center_mm: [20, 20], radius_mm: 6}
    - {center_mm: [100, 20], radius_mm: 5}
    - {center_mm: [20, 60], radius_mm: 5}
