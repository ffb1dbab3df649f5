# An L bracket, legs 80 and 60 mm, 35 mm wide.
name: l-bracket-80x60x35
outline_mm: [[0, 0], [80, 0], [80, 35], [35, 35], [35, 60], [0, 60]]
mass:
  body: {areal_density_g_per_mm2: 0.02355}
