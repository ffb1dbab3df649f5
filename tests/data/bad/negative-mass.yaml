name: plate
outline_mm: [[0, 0], [50, 0], [50, 40], [0, 40]]
mass:
  body: {mass_g: 20}
  weights:
    - {position_mm: [10, 10], mass_g: -50}
