# A washer of 100 mm with two flats 70 mm apart and a 40 mm hole (the round edge as 3 chords per arc).
name: washer-flats-100
outline_mm: [[35.7071, -35], [48.3392, -12.7799], [48.3392, 12.7799], [35.7071, 35], [-35.7071, 35], [-48.3392, 12.7799], [-48.3392, -12.7799], [-35.7071, -35]]
mass:
  body: {areal_density_g_per_mm2: 0.03925}
  holes:
    - {center_mm: [0, 0], radius_mm: 20}
