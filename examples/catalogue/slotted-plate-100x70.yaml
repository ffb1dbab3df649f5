# A 100 x 70 mm plate with a 16 x 30 mm open slot and a 12 mm hole.
name: slotted-plate-100x70
outline_mm: [[0, 0], [100, 0], [100, 70], [58, 70], [58, 40], [42, 40], [42, 70], [0, 70]]
mass:
  body: {areal_density_g_per_mm2: 0.02355}
  holes:
    - {center_mm: [22, 20], radius_mm: 6}
