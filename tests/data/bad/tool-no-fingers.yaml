name: tool
finger_radius_mm: 1
