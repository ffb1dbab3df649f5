# A T bracket, bar 120 x 25 mm on a stem 30 mm wide, 80 mm tall.
name: t-bracket-120x80
outline_mm: [[45, 0], [75, 0], [75, 55], [120, 55], [120, 80], [0, 80], [0, 55], [45, 55]]
mass:
  body: {areal_density_g_per_mm2: 0.0162}
