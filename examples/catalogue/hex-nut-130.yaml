# A hex nut (plate), 130 mm across the flats, a 72 mm hole.
name: hex-nut-130
outline_mm: [[75.0555, 0], [37.5278, 65], [-37.5278, 65], [-75.0555, 0], [-37.5278, -65], [37.5278, -65]]
mass:
  body: {areal_density_g_per_mm2: 0.0081}
  holes:
    - {center_mm: [0, 0], radius_mm: 36}
