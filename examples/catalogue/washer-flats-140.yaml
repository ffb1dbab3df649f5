# A washer of 140 mm with two flats 100 mm apart and a 60 mm hole (the round edge as 3 chords per arc).
name: washer-flats-140
outline_mm: [[48.9898, -50], [67.5528, -18.3472], [67.5528, 18.3472], [48.9898, 50], [-48.9898, 50], [-67.5528, 18.3472], [-67.5528, -18.3472], [-48.9898, -50]]
mass:
  body: {areal_density_g_per_mm2: 0.0081}
  holes:
    - {center_mm: [0, 0], radius_mm: 30}
