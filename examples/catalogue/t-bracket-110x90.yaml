# A T bracket, bar 110 x 30 mm on a stem 60 mm wide, 90 mm tall.
name: t-bracket-110x90
outline_mm: [[25, 0], [85, 0], [85, 60], [110, 60], [110, 90], [0, 90], [0, 60], [25, 60]]
mass:
  body: {areal_density_g_per_mm2: 0.03925}
