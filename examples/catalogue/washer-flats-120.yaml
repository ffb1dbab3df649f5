# A washer of 120 mm with two flats 90 mm apart and a 50 mm hole (the round edge as 3 chords per arc).
name: washer-flats-120
outline_mm: [[39.6863, -45], [57.6186, -16.7362], [57.6186, 16.7362], [39.6863, 45], [-39.6863, 45], [-57.6186, 16.7362], [-57.6186, -16.7362], [-39.6863, -45]]
mass:
  body: {areal_density_g_per_mm2: 0.0162}
  holes:
    - {center_mm: [0, 0], radius_mm: 25}
