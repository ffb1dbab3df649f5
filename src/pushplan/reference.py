"""Published values of Balorda & Bajd (1994) that pushplan reproduces.

Table I ("The results of the experiments"): the vertex angle α, the centre of mass
(η_T, ξ_T) in mm, the measured mean final orientation ω and repeatability Δω, and the tool
rotation γ the authors applied (criterion 16), for the tool N = (−28.5, −2.5) mm,
M = (29.4, −2.5) mm at γ = 0.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["TableIRow", "TABLE_I", "TABLE_I_FINGER_N", "TABLE_I_FINGER_M"]

#: Table I, header: the left finger N at γ = 0, mm.
TABLE_I_FINGER_N = (-28.5, -2.5)
#: Table I, header: the right finger M at γ = 0, mm.
TABLE_I_FINGER_M = (29.4, -2.5)


@dataclass(frozen=True)
class TableIRow:
    """One row of Table I."""

    row: int
    alpha_deg: float
    eta_mm: float
    xi_mm: float
    omega_deg: float
    delta_omega_deg: float
    gamma_deg: float


#: The nine rows of Table I, in the paper's order (row 1 at the top).
TABLE_I: tuple[TableIRow, ...] = (
    TableIRow(1, 60.0, 71.8, 43.8, 0.4, 0.4, -2.34),
    TableIRow(2, 60.0, 63.9, 30.1, -0.5, 0.2, 5.73),
    TableIRow(3, 60.0, 86.2, 30.2, -1.0, 1.5, 17.3),
    TableIRow(4, 90.0, 39.4, 44.7, 1.6, 0.5, -7.5),
    TableIRow(5, 90.0, 39.6, 30.2, 0.2, 0.6, 14.8),
    TableIRow(6, 90.0, 60.8, 30.4, -0.4, 0.9, 37.9),
    TableIRow(7, 120.0, 16.0, 59.2, -1.4, 1.3, 0.8),
    TableIRow(8, 120.0, 0.2, 59.1, 0.3, 0.9, -6.3),
    TableIRow(9, 120.0, 11.7, 39.9, -2.5, 1.0, -0.1),
)
