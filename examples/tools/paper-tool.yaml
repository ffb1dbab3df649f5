# The two-finger tool of Balorda & Bajd 1994, Table I (N left, M right, at gamma = 0).
name: paper-tool
finger_n_mm: [-28.5, -2.5]
finger_m_mm: [29.4, -2.5]
finger_radius_mm: 0
mu_contact: 0.3
