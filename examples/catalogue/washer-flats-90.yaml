# A washer of 90 mm with two flats 60 mm apart and a 30 mm hole (the round edge as 3 chords per arc).
name: washer-flats-90
outline_mm: [[33.541, -30], [43.6753, -10.8383], [43.6753, 10.8383], [33.541, 30], [-33.541, 30], [-43.6753, 10.8383], [-43.6753, -10.8383], [-33.541, -30]]
mass:
  body: {areal_density_g_per_mm2: 0.02355}
  holes:
    - {center_mm: [0, 0], radius_mm: 15}
