# A 80 x 80 mm plate with a 12 x 25 mm open slot and a 10 mm hole.
name: slotted-plate-80x80
outline_mm: [[0, 0], [80, 0], [80, 80], [46, 80], [46, 55], [34, 55], [34, 80], [0, 80]]
mass:
  body: {areal_density_g_per_mm2: 0.03925}
  holes:
    - {center_mm: [20, 18], radius_mm: 5}
