# A hex nut (plate), 110 mm across the flats, a 60 mm hole.
name: hex-nut-110
outline_mm: [[63.5085, 0], [31.7543, 55], [-31.7543, 55], [-63.5085, 0], [-31.7543, -55], [31.7543, -55]]
mass:
  body: {areal_density_g_per_mm2: 0.0162}
  holes:
    - {center_mm: [0, 0], radius_mm: 30}
