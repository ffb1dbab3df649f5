# A T bracket, bar 100 x 25 mm on a stem 50 mm wide, 80 mm tall.
name: t-bracket-100x80
outline_mm: [[25, 0], [75, 0], [75, 55], [100, 55], [100, 80], [0, 80], [0, 55], [25, 55]]
mass:
  body: {areal_density_g_per_mm2: 0.02355}
