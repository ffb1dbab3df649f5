# A trapezoid plate: bottom 90 mm, top 55 mm from x = 15, 50 mm high.
name: trapezoid-90-55x50
outline_mm: [[0, 0], [90, 0], [70, 50], [15, 50]]
mass:
  body: {areal_density_g_per_mm2: 0.0081}
