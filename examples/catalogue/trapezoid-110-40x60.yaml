# A trapezoid plate: bottom 110 mm, top 40 mm from x = 50, 60 mm high.
name: trapezoid-110-40x60
outline_mm: [[0, 0], [110, 0], [90, 60], [50, 60]]
mass:
  body: {areal_density_g_per_mm2: 0.02355}
