# An L bracket, legs 120 and 80 mm, 50 mm wide.
name: l-bracket-120x80x50
outline_mm: [[0, 0], [120, 0], [120, 50], [50, 50], [50, 80], [0, 80]]
mass:
  body: {areal_density_g_per_mm2: 0.0081}
