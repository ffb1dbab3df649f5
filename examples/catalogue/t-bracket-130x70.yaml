# A T bracket, bar 130 x 25 mm on a stem 70 mm wide, 70 mm tall.
name: t-bracket-130x70
outline_mm: [[30, 0], [100, 0], [100, 45], [130, 45], [130, 70], [0, 70], [0, 45], [30, 45]]
mass:
  body: {areal_density_g_per_mm2: 0.0081}
