# An L bracket, legs 100 and 70 mm, 40 mm wide.
name: l-bracket-100x70x40
outline_mm: [[0, 0], [100, 0], [100, 40], [40, 40], [40, 70], [0, 70]]
mass:
  body: {areal_density_g_per_mm2: 0.0162}
