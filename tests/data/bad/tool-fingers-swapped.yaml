name: tool
finger_n_mm: [28.5, -2.5]
finger_m_mm: [-29.4, -2.5]
