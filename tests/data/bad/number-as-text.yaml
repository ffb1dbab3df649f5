name: plate
outline_mm: [[0, 0], [50, 0], [50, 40], [0, 40]]
com_mm: ["25", 20]
