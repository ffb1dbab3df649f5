# An L-shaped bracket cut from 3 mm aluminium plate (non-convex: vertex 3 is reflex).
name: l-bracket
outline_mm: [[0, 0], [80, 0], [80, 30], [30, 30], [30, 70], [0, 70]]
mass:
  body: {mass_g: 29.2}
