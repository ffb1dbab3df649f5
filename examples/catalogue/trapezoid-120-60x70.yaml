# A trapezoid plate: bottom 120 mm, top 60 mm from x = 20, 70 mm high.
name: trapezoid-120-60x70
outline_mm: [[0, 0], [120, 0], [80, 70], [20, 70]]
mass:
  body: {areal_density_g_per_mm2: 0.03925}
