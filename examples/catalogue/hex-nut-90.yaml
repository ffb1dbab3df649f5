# A hex nut (plate), 90 mm across the flats, a 48 mm hole.
name: hex-nut-90
outline_mm: [[51.9615, 0], [25.9808, 45], [-25.9808, 45], [-51.9615, 0], [-25.9808, -45], [25.9808, -45]]
mass:
  body: {areal_density_g_per_mm2: 0.02355}
  holes:
    - {center_mm: [0, 0], radius_mm: 24}
