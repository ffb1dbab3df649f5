# A 140 x 60 mm plate with a 24 x 25 mm open slot and a 16 mm hole.
name: slotted-plate-140x60
outline_mm: [[0, 0], [140, 0], [140, 60], [82, 60], [82, 35], [58, 35], [58, 60], [0, 60]]
mass:
  body: {areal_density_g_per_mm2: 0.0081}
  holes:
    - {center_mm: [30, 20], radius_mm: 8}
