# A hex nut (plate), 75 mm across the flats, a 40 mm hole.
name: hex-nut-75
outline_mm: [[43.3013, 0], [21.6506, 37.5], [-21.6506, 37.5], [-43.3013, 0], [-21.6506, -37.5], [21.6506, -37.5]]
mass:
  body: {areal_density_g_per_mm2: 0.03925}
  holes:
    - {center_mm: [0, 0], radius_mm: 20}
