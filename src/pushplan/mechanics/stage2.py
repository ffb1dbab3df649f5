"""Stage 2: the first finger's push and the capture region (Balorda & Bajd 1994, eqs. 2–7).

In stage 2 one finger touches the part, and the part must turn towards the other finger:
counter-clockwise when M strikes first, clockwise when N does. By Mason's rule (the pushing
line and the two edges of the friction cone, two of three against the centre of mass) and
the demand that a sliding contact slides away from the vertex, the contact point on the M
facet must lie beyond λ_M(ϑ) = η_T − ξ_T tan δ_M (eqs. 2–3) and on the N facet beyond λ_N(ϑ)
(eqs. 4–5). That bounds the vertex's position across the pushing direction (eq. 6) for the
orientations of eq. (7):

    C_Nx(ϑ) = N_x − λ_N(ϑ) cos(ϑ + α) <= C_x <= C_Mx(ϑ) = M_x − λ_M(ϑ) cos ϑ,
    −arctan μ_c < ϑ < π − α + arctan μ_c.

Where a facet cannot be reached (ϑ >= π/2 for M, ϑ + α <= π/2 for N) its finger must miss
the part, so the bound becomes the finger's own x (the vertical segments of Fig. 4). Finite
facets add that the contact must lie on the facet (λ <= its length), and round fingers of
radius r work on the effective corner of :mod:`pushplan.part`: every length here is measured
on the facets moved outwards by r, from the effective vertex C', except the friction-cone
lever, which acts at the true contact point r inside (``docs/planning.md``).

All functions broadcast over orientations and vertex positions without a Python loop.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _display
from ..corner import Corner
from ..errors import InputError
from ..geometry import FloatArray, check_finite
from ..tool import MU_CONTACT_MAX, Tool

if TYPE_CHECKING:  # pragma: no cover
    from ..part import Part, PartCorner

__all__ = [
    "MU_CONTACT_MAX",
    "check_friction",
    "CaptureRegion",
    "capture_region",
    "contact_bound",
    "SpreadStatus",
    "SpreadAdvice",
    "recommended_spread",
]

_INF = math.inf


def check_friction(name: str, value: Any) -> float:
    """μ_c as a float in [0, MU_CONTACT_MAX], or :class:`InputError` naming ``name``."""
    mu = check_finite(name, value)
    if not 0.0 <= mu <= MU_CONTACT_MAX:
        raise InputError(name, value, f"a friction coefficient from 0 to {MU_CONTACT_MAX:g}")
    return mu


def contact_bound(theta: ArrayLike, alpha: float, com: ArrayLike, mu_contact: float,
                  finger: str = "M", *, lever_offset: float = 0.0) -> FloatArray:
    """λ_M(ϑ) (eqs. 2–3) or λ_N(ϑ) (eqs. 4–5): the nearest valid contact point on a facet.

    Parameters
    ----------
    theta : array_like, shape (...)
        Part orientation ϑ (radians).
    alpha : float
        Vertex angle α.
    com : array_like, shape (2,)
        (η_T, ξ_T) in P (the effective corner's for round fingers).
    mu_contact : float
        Finger friction μ_c >= 0.
    finger : {"M", "N"}
    lever_offset : float
        Subtracted from the CoM's height over the facet in the friction term: the finger
        radius r, since the cone's apex is the true contact point r inside the offset facet.

    Returns
    -------
    ndarray, shape (...)
        Distance from the vertex along the facet beyond which a contact turns the part the
        right way (eq. 3 for M, eq. 5 for N).
    """
    th = np.asarray(theta, dtype=float)
    t = np.asarray(com, dtype=float)
    eta, xi = float(t[0]), float(t[1])
    cone = math.atan(mu_contact)
    if finger == "M":
        along, height, tilt = eta, xi, th  # eq. (2)
    elif finger == "N":
        along = eta * math.cos(alpha) + xi * math.sin(alpha)  # T·(α)
        height = eta * math.sin(alpha) - xi * math.cos(alpha)  # T·(α − π/2)
        tilt = math.pi - th - alpha  # eq. (4)
    else:
        raise ValueError(f"finger: expected 'M' or 'N', got {finger!r}")
    delta = np.minimum(tilt, cone)
    return np.asarray(along - (height - lever_offset) * np.tan(delta))


@dataclass(frozen=True)
class CaptureRegion:
    """The stage-2 capture region in the (C_x, ϑ) plane (eqs. 2–7, Fig. 4).

    A point (C_x, ϑ) — the x_G coordinate of the (effective) vertex and the part's
    orientation in the tool frame G when the tool starts — lies inside when the finger that
    strikes first, whichever it is, turns the part towards the other finger and keeps doing
    so, and a finger whose facet cannot be reached misses the part.

    Attributes
    ----------
    alpha, com : the (effective) corner: α and (η', ξ') in P'.
    finger_n, finger_m : (x, y)
        The fingers' centres in G, after the tool rotation γ.
    mu_contact : float
        Finger friction μ_c.
    finger_radius : float
        r (0: point fingers).
    reach_m, reach_n : (float, float)
        The range of contact positions on each (offset) facet, from C'; ``(0, inf)`` is the
        paper's infinite facets.
    """

    alpha: float
    com: tuple[float, float]
    finger_n: tuple[float, float]
    finger_m: tuple[float, float]
    mu_contact: float
    finger_radius: float = 0.0
    reach_m: tuple[float, float] = (0.0, _INF)
    reach_n: tuple[float, float] = (0.0, _INF)

    @property
    def theta_range(self) -> tuple[float, float]:
        """The open orientation range of eq. (7): (−arctan μ_c, π − α + arctan μ_c)."""
        c = math.atan(self.mu_contact)
        return (-c, math.pi - self.alpha + c)

    def _miss_shift(self, th: FloatArray) -> FloatArray:
        """x_G of the true vertex minus x_G of C', plus r: where a missing finger must stay."""
        r = self.finger_radius
        if r == 0.0:
            return np.zeros_like(th)
        return np.asarray(r - r / math.tan(self.alpha / 2) * np.cos(th) + r * np.sin(th))

    def bounds(self, theta: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The leftmost and rightmost vertex position C_x at each ϑ (eq. 6 with its limits).

        Parameters
        ----------
        theta : array_like, shape (...)

        Returns
        -------
        left, right : ndarray, shape (...)
            NaN outside the range of eq. (7); where ``left >= right`` the region is empty.
        """
        th = np.asarray(theta, dtype=float)
        a = self.alpha
        nx, mx = self.finger_n[0], self.finger_m[0]
        r = self.finger_radius
        lam_m = np.maximum(contact_bound(th, a, self.com, self.mu_contact, "M",
                                         lever_offset=r), self.reach_m[0])
        lam_n = np.maximum(contact_bound(th, a, self.com, self.mu_contact, "N",
                                         lever_offset=r), self.reach_n[0])
        cm, cn = np.cos(th), np.cos(th + a)
        miss = self._miss_shift(th)
        m_reach = cm > 0.0
        n_reach = cn < 0.0
        with np.errstate(invalid="ignore"):
            right = np.where(m_reach, mx - lam_m * cm, mx - miss)
            left = np.where(n_reach, nx - lam_n * cn, nx + miss)
            # Finite facets: the first contact must lie on the facet.
            far_m = self.reach_m[1]
            far_n = self.reach_n[1]
            if math.isfinite(far_m):
                left = np.where(m_reach, np.maximum(left, mx - far_m * cm), left)
            if math.isfinite(far_n):
                right = np.where(n_reach, np.minimum(right, nx - far_n * cn), right)
        lo, hi = self.theta_range
        out = ~((th > lo) & (th < hi))
        return (np.asarray(np.where(out, np.nan, left)),
                np.asarray(np.where(out, np.nan, right)))

    def contains(self, cx: ArrayLike, theta: ArrayLike) -> np.ndarray:
        """Whether the points (C_x, ϑ) lie strictly inside; broadcasts, boolean (...).

        Vectorised over any number of poses: no Python loop per point.
        """
        x = np.asarray(cx, dtype=float)
        left, right = self.bounds(theta)
        with np.errstate(invalid="ignore"):
            return np.asarray((x > left) & (x < right))

    def clearance(self, cx: ArrayLike, theta: ArrayLike) -> FloatArray:
        """The lateral room min(C_x − left, right − C_x) at each point (negative outside)."""
        x = np.asarray(cx, dtype=float)
        left, right = self.bounds(theta)
        return np.asarray(np.where(np.isnan(left), -np.inf, np.minimum(x - left, right - x)))

    def polygons(self, num: int = 721) -> list[FloatArray]:
        """The region as closed polygons in (C_x, ϑ), each shape (k, 2), for drawing.

        The region is bounded left and right by C_Nx and C_Mx over ϑ; where it pinches to
        nothing it splits into several polygons.
        """
        lo, hi = self.theta_range
        eps = 1e-9 * max(1.0, hi - lo)
        th = np.linspace(lo + eps, hi - eps, num)
        left, right = self.bounds(th)
        ok = right > left
        polys: list[FloatArray] = []
        idx = np.flatnonzero(ok)
        if idx.size == 0:
            return polys
        runs = np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1)
        for run in runs:
            if run.size < 2:
                continue
            r_side = np.stack([right[run], th[run]], axis=1)
            l_side = np.stack([left[run], th[run]], axis=1)[::-1]
            polys.append(np.concatenate([r_side, l_side, r_side[:1]]))
        return polys

    def area(self, num: int = 2001) -> float:
        """The region's area in the (C_x, ϑ) plane (length × radians)."""
        lo, hi = self.theta_range
        th = np.linspace(lo, hi, num)[1:-1]
        left, right = self.bounds(th)
        w = np.clip(right - left, 0.0, None)
        return float(np.sum(w) * (th[1] - th[0]))

    def max_width(self, num: int = 721) -> float:
        """The widest lateral cross-section max_ϑ (right − left) (0 if empty)."""
        lo, hi = self.theta_range
        left, right = self.bounds(np.linspace(lo, hi, num)[1:-1])
        return float(max(0.0, np.max(right - left)))

    def plot(self, ax: Any = None, *, frictionless: bool = True) -> Any:
        """Draw Fig. 4 for this region (needs the ``plot`` extra); returns the Axes."""
        return _display.plot(self, ax, frictionless=frictionless)

    def _repr_png_(self) -> bytes | None:
        """Fig. 4 for Jupyter (None without the ``plot`` extra)."""
        return _display.repr_png(self)

    def frictionless(self) -> CaptureRegion:
        """The same region for μ_c = 0 (Fig. 4, dashed)."""
        return CaptureRegion(self.alpha, self.com, self.finger_n, self.finger_m, 0.0,
                             self.finger_radius, self.reach_m, self.reach_n)


def capture_region(corner: Corner | PartCorner, tool: Tool, mu_contact: float = 0.0, *,
                   finite_facets: bool = True) -> CaptureRegion:
    """The capture region (eqs. 2–7, Fig. 4) of a corner for a tool and finger friction μ_c.

    Parameters
    ----------
    corner : Corner or PartCorner
        A bare :class:`Corner` has infinite facets and point fingers (the paper's setting,
        the tool's ``finger_radius`` must then be 0); a :class:`~pushplan.part.PartCorner`
        brings its facet lengths and is re-derived for the tool's finger radius.
    tool : Tool
        Its rotation γ is applied.
    mu_contact : float
        Finger friction μ_c >= 0.
    finite_facets : bool
        Apply a PartCorner's facet lengths (False: infinite facets as in Fig. 4).

    Examples
    --------
    >>> reg = capture_region(Corner(math.radians(90), (39.6, 30.2)),
    ...                      Tool((-28.5, -2.5), (29.4, -2.5)), 0.3)
    >>> bool(reg.contains(0.0, math.radians(45)))
    True
    """
    mu = check_friction("mu_contact", mu_contact)
    n, m = tool.n, tool.m
    fn = (float(n[0]), float(n[1]))
    fm = (float(m[0]), float(m[1]))
    if isinstance(corner, Corner):
        if tool.finger_radius != 0.0:
            raise InputError("finger_radius", tool.finger_radius,
                             "0 for a bare Corner (use Part.corners(r) for round fingers)")
        return CaptureRegion(corner.alpha, corner.com, fn, fm, mu)
    pc = corner
    if pc.finger_radius != tool.finger_radius:
        pc = pc.with_radius(tool.finger_radius)
    reach_m = pc.reach_m if finite_facets else (pc.reach_m[0], _INF)
    reach_n = pc.reach_n if finite_facets else (pc.reach_n[0], _INF)
    return CaptureRegion(pc.alpha, pc.corner.com, fn, fm, mu, pc.finger_radius, reach_m,
                         reach_n)


class SpreadStatus(enum.StrEnum):
    """How the tool's finger width compares with the part (eq. 7's cross-sections)."""

    OK = "ok"
    #: The fingers are wider than the part's smallest cross-section: it may slip through.
    TOO_WIDE = "too-wide"
    #: The capture region cannot hold the lateral uncertainty (or is empty).
    TOO_NARROW = "too-narrow"


@dataclass(frozen=True)
class SpreadAdvice:
    """The recommended finger spread of §II (after eq. 7) and how the tool compares.

    Attributes
    ----------
    recommended : float
        The smallest cross-section of the part across the pushing direction over the
        orientations of eq. (7) (the widest finger spread that cannot let it through).
    theta_at_min : float
        The orientation ϑ where that cross-section occurs.
    tool_width : float
        The tool's finger width |M_x − N_x| after γ.
    region_width : float
        The widest lateral cross-section of the capture region.
    status : SpreadStatus
    warnings : tuple of str
    """

    recommended: float
    theta_at_min: float
    tool_width: float
    region_width: float
    status: SpreadStatus
    warnings: tuple[str, ...]


def recommended_spread(part: Part, corner: PartCorner, tool: Tool, mu_contact: float = 0.0,
                       *, lateral_uncertainty: float = 0.0, num: int = 721) -> SpreadAdvice:
    """The recommended finger spread for a corner, with warnings for the given tool.

    The warnings give lengths in millimetres, the unit of part and tool files (they are
    printed by ``pushplan plan``); in the Python API read them in the part's own unit.

    The cross-section at orientation ϑ is the part's extent along x_G (the width the
    fingers must not exceed lest the part pass between them); the recommended spread is its
    minimum over eq. (7)'s range (Balorda & Bajd 1994, §II, end of the stage-2 discussion).

    Parameters
    ----------
    part : Part
    corner : PartCorner
        One of ``part.corners(tool.finger_radius)``.
    tool : Tool
    mu_contact : float
    lateral_uncertainty : float
        Half-width ±ε of the vertex position across the pushing direction; the tool is too
        narrow when the capture region is not 2ε wide anywhere.
    """
    reg = capture_region(corner, tool, mu_contact)
    lo, hi = reg.theta_range
    # The cross-section is piecewise sinusoidal in ϑ with its minima where x_G is normal to
    # an edge: add those orientations to the grid.
    v = part.vertices
    e = np.roll(v, -1, axis=0) - v
    edge = np.arctan2(e[:, 1], e[:, 0])
    cand = corner.frame.theta - edge[:, None] + np.array([-np.pi / 2, np.pi / 2])[None, :]
    cand = (cand.ravel() - lo) % (2 * np.pi) + lo
    th = np.sort(np.concatenate([np.linspace(lo, hi, num), cand[cand < hi]]))
    # x_G lies at the B angle φ − ϑ (x_P at φ in B, x_G at −ϑ from x_P).
    widths = part.width(corner.frame.theta - th) + 2.0 * tool.finger_radius
    k = int(np.argmin(widths))
    rec = float(widths[k])
    tool_width = abs(float(tool.m[0] - tool.n[0]))
    region_width = reg.max_width()
    warnings: list[str] = []
    status = SpreadStatus.OK
    if tool_width >= rec:
        status = SpreadStatus.TOO_WIDE
        warnings.append(
            f"the fingers are {tool_width:.1f} mm apart across the push, at least the part's "
            f"smallest cross-section {rec:.1f} mm (at ϑ = {math.degrees(float(th[k])):.1f} "
            "deg): the part may slip through between them")
    if region_width <= 2.0 * lateral_uncertainty:
        status = SpreadStatus.TOO_NARROW
        if region_width <= 0.0:
            warnings.append("the capture region is empty: no start pose turns the part the "
                            "right way for this tool")
        else:
            warnings.append(
                f"the capture region is at most {region_width:.1f} mm wide, less than the "
                f"lateral uncertainty ±{lateral_uncertainty:.1f} mm: a wider tool (up to "
                f"{rec:.1f} mm) tolerates more (Fig. 4)")
    return SpreadAdvice(rec, float(th[k]), tool_width, region_width, status, tuple(warnings))


def region_summary(reg: CaptureRegion) -> dict[str, Any]:
    """The region's numbers in mm and degrees, for JSON."""
    lo, hi = reg.theta_range
    return {"theta_range_deg": [math.degrees(lo), math.degrees(hi)],
            "mu_contact": reg.mu_contact, "max_width_mm": reg.max_width(),
            "area_mm_rad": reg.area()}
