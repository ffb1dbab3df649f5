# A trapezoid cover plate, vertices given clockwise; its centre of mass was measured.
name: trapezoid-plate
outline_mm: [[0, 0], [15, 50], [70, 50], [90, 0]]
com_mm: [44.0, 21.5]
