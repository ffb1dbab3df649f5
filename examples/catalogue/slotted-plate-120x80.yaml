# A 120 x 80 mm plate with a 20 x 40 mm open slot and a 16 mm hole.
name: slotted-plate-120x80
outline_mm: [[0, 0], [120, 0], [120, 80], [70, 80], [70, 40], [50, 40], [50, 80], [0, 80]]
mass:
  body: {areal_density_g_per_mm2: 0.0162}
  holes:
    - {center_mm: [25, 25], radius_mm: 8}
