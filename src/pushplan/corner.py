"""The pushed corner: vertex angle α and centre of mass T = (η_T, ξ_T) in the part frame P.

The part frame P (Balorda & Bajd 1994, §II, Fig. 2) has its origin at the pushed vertex C,
x_P along the facet that the right finger M touches and y_P into the part. The facet that
the left finger N touches leaves C at the angle α from x_P.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import InputError
from .geometry import check_finite, check_point

__all__ = ["Corner", "check_corner", "inside_wedge"]


@dataclass(frozen=True)
class Corner:
    """A convex corner of a part and the part's centre of mass.

    Parameters
    ----------
    alpha : float
        Vertex angle α in radians, ``0 < alpha < pi``.
    com : tuple of float
        Centre of mass ``(eta_T, xi_T)`` in the part frame P; it must lie strictly inside
        the corner's wedge (between the two facets' rays).

    Examples
    --------
    >>> c = Corner(math.radians(90), (39.6, 30.2))  # Table I, middle row
    >>> round(math.degrees(c.alpha))
    90
    """

    alpha: float
    com: tuple[float, float]

    def __post_init__(self) -> None:
        alpha, com = check_corner(self.alpha, self.com)
        object.__setattr__(self, "alpha", alpha)
        object.__setattr__(self, "com", com)

    @property
    def eta(self) -> float:
        """η_T, the CoM's coordinate along x_P."""
        return self.com[0]

    @property
    def xi(self) -> float:
        """ξ_T, the CoM's coordinate along y_P."""
        return self.com[1]

    def mirrored(self) -> Corner:
        """The mirror image of this corner (x_P swapped to the other facet).

        Mirroring the scene about the pushing direction swaps the fingers and the facets:
        the new x_P runs along the old N facet.
        """
        a = self.alpha
        eta, xi = self.com
        # Coordinates along the N facet (cos α, sin α) and its inward normal (sin α, -cos α).
        e2 = eta * math.cos(a) + xi * math.sin(a)
        x2 = eta * math.sin(a) - xi * math.cos(a)
        return Corner(a, (e2, x2))

    def scaled(self, k: float) -> Corner:
        """The same corner with every length multiplied by ``k > 0``."""
        return Corner(self.alpha, (self.com[0] * k, self.com[1] * k))

    def to_dict(self) -> dict[str, Any]:
        return {"alpha_deg": math.degrees(self.alpha), "com": list(self.com)}


def inside_wedge(alpha: float, eta: float, xi: float) -> bool:
    """Whether the CoM (η_T, ξ_T) lies strictly inside the wedge of angle α (conditions of
    §II): left of the M facet (ξ_T > 0) and right of the N facet."""
    return (xi > 0.0 and eta * math.sin(alpha) - xi * math.cos(alpha) > 0.0
            and math.hypot(eta, xi) != 0.0)


def check_corner(alpha: Any, com: Any, *, alpha_name: str = "alpha",
                 com_name: str = "com") -> tuple[float, tuple[float, float]]:
    """Validate a corner; return ``(alpha, (eta, xi))`` or raise :class:`InputError`.

    The CoM must lie strictly inside the wedge ``0 < arg(T) < alpha`` (conditions of §II).
    """
    a = check_finite(alpha_name, alpha)
    if not 0.0 < a < math.pi:
        raise InputError(alpha_name, alpha, "a vertex angle strictly between 0 and 180 degrees")
    eta, xi = check_point(com_name, com)
    if not inside_wedge(a, eta, xi):
        raise InputError(
            com_name, (eta, xi),
            f"a centre of mass strictly inside the corner's wedge (polar angle between 0 and "
            f"{math.degrees(a):g} degrees in the part frame)",
        )
    return a, (float(np.float64(eta)), float(np.float64(xi)))
