"""The two-finger tool G (Balorda & Bajd 1994, §II, Figs. 2 and 10).

Tool frame G: y_G is the pushing direction, x_G points to the right. N is the left finger,
M the right finger. The tool may be turned by the angle γ (counter-clockwise positive, seen
from above) about the origin of G before the push; the pushing direction stays y_G, so only
the finger offset M − N changes shape (the paper's tool width M_x − N_x and height
M_y − N_y).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .errors import InputError
from .geometry import FloatArray, check_finite, check_point, rotate

__all__ = ["Tool", "check_tool", "MU_CONTACT_MAX", "Wiggle"]

#: The largest finger friction μ_c accepted. Coulomb coefficients of real finger materials
#: lie far below (the paper's example: 0.3); above 10 the friction angle arctan μ_c exceeds
#: 84° and eqs. (2)–(7) no longer change (the cone has swallowed every pushing direction),
#: so a larger value is a slip, most likely a friction angle given in degrees.
MU_CONTACT_MAX = 10.0


@dataclass(frozen=True)
class Tool:
    """Two finger points in the tool frame G.

    Parameters
    ----------
    finger_n, finger_m : tuple of float
        Left finger N and right finger M in G at γ = 0.
    rotation : float, optional
        Tool rotation γ in radians about the origin of G (counter-clockwise positive).
    finger_radius : float, optional
        Radius of the round fingers (0: the paper's point fingers).

    Examples
    --------
    >>> t = Tool((-28.5, -2.5), (29.4, -2.5))  # Table I's tool
    >>> t.width, t.height
    (57.9, 0.0)
    """

    finger_n: tuple[float, float]
    finger_m: tuple[float, float]
    rotation: float = 0.0
    finger_radius: float = 0.0

    def __post_init__(self) -> None:
        n, m, g, r = check_tool(self.finger_n, self.finger_m, self.rotation, self.finger_radius)
        object.__setattr__(self, "finger_n", n)
        object.__setattr__(self, "finger_m", m)
        object.__setattr__(self, "rotation", g)
        object.__setattr__(self, "finger_radius", r)

    @classmethod
    def from_spread(cls, spread: float, *, rotation: float = 0.0, finger_radius: float = 0.0,
                    y: float = 0.0) -> Tool:
        """A tool with the fingers ``spread`` apart, symmetric about the origin of G."""
        s = check_finite("spread", spread)
        if s <= 0:
            raise InputError("spread", spread, "a finger distance > 0")
        return cls((-s / 2, y), (s / 2, y), rotation, finger_radius)

    @property
    def n(self) -> FloatArray:
        """Left finger N in G after the rotation γ, shape (2,)."""
        return rotate(self.finger_n, self.rotation)

    @property
    def m(self) -> FloatArray:
        """Right finger M in G after the rotation γ, shape (2,)."""
        return rotate(self.finger_m, self.rotation)

    @property
    def offset(self) -> FloatArray:
        """M − N after the rotation γ, shape (2,)."""
        return self.m - self.n

    @property
    def spread(self) -> float:
        """The distance |M − N| between the fingers."""
        return float(np.hypot(*self.offset))

    @property
    def width(self) -> float:
        """Width M_x − N_x across the pushing direction (after γ)."""
        return round(float(self.offset[0]), 12)

    @property
    def height(self) -> float:
        """Height M_y − N_y along the pushing direction (after γ)."""
        return round(float(self.offset[1]), 12)

    def with_rotation(self, gamma: float) -> Tool:
        """The same tool at the rotation ``gamma`` (radians, absolute: the result's
        :attr:`rotation` is ``gamma`` whatever this tool's was).

        Examples
        --------
        >>> Tool((-1.0, 0.0), (1.0, 0.0), 0.3).with_rotation(0.5).rotation
        0.5
        """
        return replace(self, rotation=gamma)

    def rotated_by(self, delta: float) -> Tool:
        """The same tool turned further by ``delta`` (radians, relative: the result's
        :attr:`rotation` is ``rotation + delta``).

        Examples
        --------
        >>> Tool((-1.0, 0.0), (1.0, 0.0), 0.25).rotated_by(0.5).rotation
        0.75
        """
        return replace(self, rotation=self.rotation + check_finite("delta", delta))

    def rotated(self, gamma: float) -> Tool:
        """Deprecated alias of :meth:`with_rotation` (absolute, despite its name)."""
        warnings.warn("Tool.rotated(gamma) is deprecated: it sets the absolute rotation; use "
                      "Tool.with_rotation(gamma), or Tool.rotated_by(delta) to turn further",
                      DeprecationWarning, stacklevel=2)
        return self.with_rotation(gamma)

    def translated(self, shift: Any) -> Tool:
        """The same tool with both fingers moved by ``shift`` (in G at γ = 0)."""
        s = np.asarray(shift, dtype=float)
        n = np.asarray(self.finger_n) + s
        m = np.asarray(self.finger_m) + s
        return replace(self, finger_n=(float(n[0]), float(n[1])),
                       finger_m=(float(m[0]), float(m[1])))

    def to_dict(self) -> dict[str, Any]:
        return {
            "finger_n": list(self.finger_n),
            "finger_m": list(self.finger_m),
            "gamma_deg": math.degrees(self.rotation),
            "finger_radius": self.finger_radius,
        }


def check_tool(finger_n: Any, finger_m: Any, rotation: Any = 0.0, finger_radius: Any = 0.0,
               ) -> tuple[tuple[float, float], tuple[float, float], float, float]:
    """Validate tool parameters or raise :class:`InputError` naming the field.

    Coincident point fingers (M = N) are allowed here: stage 3 reports them with the status
    ``degenerate-tool`` (Balorda & Bajd 1994, §II-B: the single-point push). Round fingers
    must not overlap (r <= |M − N| / 2).
    """
    n = check_point("finger_n", finger_n)
    m = check_point("finger_m", finger_m)
    g = check_finite("gamma", rotation)
    r = check_finite("finger_radius", finger_radius)
    if r < 0:
        raise InputError("finger_radius", finger_radius, "a radius >= 0")
    half = 0.5 * math.hypot(m[0] - n[0], m[1] - n[1])
    if r > half:
        raise InputError("finger_radius", finger_radius,
                         f"a radius of at most half the finger distance ({half:g}): round "
                         "fingers may not overlap")
    return n, m, g, r


@dataclass(frozen=True)
class Wiggle:
    """Vertical oscillation of the fingers during the push (§II-C, Fig. 12).

    The fingers' height is ``amplitude * sin(2π frequency t)`` while they advance at the
    scene's ``speed``; the finger friction opposes the relative velocity at the contact,
    vertical part included.
    """

    amplitude: float
    frequency: float

    def __post_init__(self) -> None:
        a = check_finite("wiggle.amplitude", self.amplitude)
        f = check_finite("wiggle.frequency", self.frequency)
        if a <= 0:
            raise InputError("wiggle.amplitude", self.amplitude, "an amplitude > 0")
        if f <= 0:
            raise InputError("wiggle.frequency", self.frequency, "a frequency > 0")
