# A trapezoid plate: bottom 80 mm, top 70 mm from x = 0, 45 mm high.
name: trapezoid-80-70x45
outline_mm: [[0, 0], [80, 0], [70, 45], [0, 45]]
mass:
  body: {areal_density_g_per_mm2: 0.0162}
