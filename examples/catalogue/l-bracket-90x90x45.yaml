# An L bracket, legs 90 and 90 mm, 45 mm wide.
name: l-bracket-90x90x45
outline_mm: [[0, 0], [90, 0], [90, 45], [45, 45], [45, 90], [0, 90]]
mass:
  body: {areal_density_g_per_mm2: 0.03925}
