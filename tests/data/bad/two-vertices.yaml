name: sliver
outline_mm: [[0, 0], [50, 0]]
com_mm: [25, 10]
