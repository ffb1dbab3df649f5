"""The capture set of a corner: which starts (C_x, ϑ0) end with the corner between the fingers.

The paper's stage-2 region (eqs. 2–7, Fig. 4) is a sufficient condition: the first finger
turns the part towards the other one and keeps doing so. Many more starts are captured: a
part that first turns the "wrong" way also slides across the push and often still lands on
both fingers. A :class:`CaptureSet` holds, on a grid of starts in the paper's (C_x, ϑ)
plane, three nested tiers (``docs/capture.md``):

``analytic``
    inside the region of eqs. 2–7 (:func:`pushplan.mechanics.stage2.capture_region`);
``guaranteed``
    proven captured for every support pressure distribution centred at the CoM
    (:func:`pushplan.mechanics.robust.guaranteed_capture`);
``simulated``
    captured by the quasi-static simulator under every model of a pressure family
    (:data:`pushplan.sim.pressure.PRESSURE_FAMILY`), to the final orientation ϑ_f and with
    both rest contacts clear of the facets' ends: simulated, not proven.

A start is the part at the vertex position C_x (the x_G of the real vertex C) and the
orientation ϑ0 (x_G to x_P), placed along y_G so that it lies ``clearance`` ahead of the
nearer finger (:func:`start_poses`); the outcome of a quasi-static push does not depend on
how far ahead the part starts. This module holds the data and the geometry; the simulated
tier is computed by :mod:`pushplan.sim.capture`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._serialize import SCHEMA_VERSION, from_dict, to_dict
from .errors import InputError
from .geometry import FloatArray, first_hits, rotate
from .mechanics.guarantee import two_contact_positions
from .part import Part, PartCorner, effective_offset
from .tool import Tool

__all__ = [
    "TIERS",
    "REST_MARGIN",
    "CaptureSet",
    "GridRegion",
    "start_grid",
    "start_poses",
    "first_contact",
    "rest_contacts_clear",
    "fingers_clear",
]

#: The tiers, from the smallest (the paper's) to the largest.
TIERS = ("analytic", "guaranteed", "simulated")

#: A rest is refused when a finger's contact lies within this fraction of a facet's length
#: from either of its ends (the vertex included): there the rest hangs on a vertex.
REST_MARGIN = 0.05


def theta_rows(alpha: float, dth: float,
               theta_window: tuple[float, float] | None = None) -> FloatArray:
    """The grid's orientations ϑ0 for a corner of angle ``alpha``: the lattice at most
    ``dth`` apart over the open interval in which a facet faces the tool, −π/2 < ϑ0 <
    3π/2 − α (edge-on, a facet is struck nowhere); with ``theta_window`` only its rows
    within the window and one more on each side (empty where none is)."""
    if not (math.isfinite(dth) and dth > 0):
        raise InputError("resolution", math.degrees(dth), "an angular resolution > 0")
    lo, hi = -math.pi / 2, 1.5 * math.pi - alpha
    k = max(2, math.ceil((hi - lo) / dth))
    theta = np.linspace(lo, hi, k + 1)[1:-1]
    if theta_window is not None:
        step = (hi - lo) / k
        w0, w1 = theta_window
        theta = theta[(theta >= w0 - step) & (theta <= w1 + step)]
    return np.asarray(theta)


def start_grid(pc: PartCorner, tool: Tool, resolution: tuple[float, float],
               theta_window: tuple[float, float] | None = None,
               ) -> tuple[FloatArray, FloatArray]:
    """The grid of starts from which a finger can strike one of the corner's facets.

    ϑ0 spans the orientations at which at least one facet faces the tool (the M facet for
    |ϑ| < π/2, the N facet for π/2 < ϑ + α < 3π/2), C_x every position at which a finger's
    straight path crosses a facet at some ϑ0 of the grid. Points are at most
    ``resolution`` = (ΔC_x, Δϑ) apart, the ends included. ``theta_window`` keeps the
    rows of that lattice within it (and one more on each side), so that windows of one
    corner share their grid points.

    Returns
    -------
    vertex_x : ndarray, shape (J,)
    theta : ndarray, shape (I,)
    """
    dx, dth = resolution
    if not (math.isfinite(dx) and dx > 0):
        raise InputError("resolution", dx, "a lateral resolution > 0")
    theta = theta_rows(pc.alpha, dth, theta_window)
    if theta.size == 0:
        assert theta_window is not None
        lo, hi = -math.pi / 2, 1.5 * math.pi - pc.alpha
        raise InputError("theta_window", [math.degrees(w) for w in theta_window],
                         "orientations at which a facet of the corner faces the tool "
                         f"({math.degrees(lo):.1f} to {math.degrees(hi):.1f} deg)")
    r = tool.finger_radius
    fx = np.array([tool.n[0], tool.m[0]])
    reach_m = pc.length_m * np.cos(theta)
    reach_n = pc.length_n * np.cos(theta + pc.alpha)
    ext = np.concatenate([reach_m, reach_n, [0.0]])
    x_lo = float(fx.min() - r - ext.max())
    x_hi = float(fx.max() + r - ext.min())
    j = max(1, math.ceil((x_hi - x_lo) / dx))
    return np.linspace(x_lo, x_hi, j + 1), theta


def _outline_in_g(part: Part, pc: PartCorner, vertex_x: FloatArray, theta: FloatArray,
                  ) -> FloatArray:
    """The outline in G for the vertex C at (C_x, 0) and x_P at ϑ0, shape (S, n, 2)."""
    local = pc.to_part_frame(part.vertices)  # (n, 2) in P
    pts = rotate(local[None, :, :], theta[:, None])
    pts[..., 0] += vertex_x[:, None]
    return np.asarray(pts)


def start_poses(part: Part, pc: PartCorner, tool: Tool, vertex_x: ArrayLike, theta: ArrayLike,
                clearance: float) -> FloatArray:
    """The pose (x, y, θ) in G of the part's body frame B for each start, shape (..., 3).

    The vertex C lies at x_G = C_x and x_P at ϑ0; along y_G the part lies ``clearance``
    ahead of the nearer finger (its lowest point over each finger's width, as
    :func:`pushplan.sim.corner_scene.corner_scene` places it).
    """
    cx, th = np.broadcast_arrays(np.asarray(vertex_x, dtype=float),
                                 np.asarray(theta, dtype=float))
    shape = cx.shape
    cxf, thf = cx.ravel(), th.ravel()
    outline = _outline_in_g(part, pc, cxf, thf)
    r = tool.finger_radius
    n, m = tool.n, tool.m
    fx = np.array([n[0] - r, n[0], n[0] + r, m[0] - r, m[0], m[0] + r])
    fy = np.array([n[1]] * 3 + [m[1]] * 3) + r
    _, yhit = first_hits(outline, fx)
    lift = np.max(np.where(np.isfinite(yhit), fy[None, :] - yhit, -np.inf), axis=1)
    lift = np.where(np.isfinite(lift), lift, max(n[1], m[1]) - outline[..., 1].min(axis=1))
    y0 = lift + clearance
    # B in G: P at (C_x, y0, ϑ0), then B = P ∘ (P in B)⁻¹.
    inv = pc.frame.inverse()
    off = rotate(np.array([inv.x, inv.y]), thf)
    out = np.stack([cxf + off[:, 0], y0 + off[:, 1], thf + inv.theta], axis=-1)
    return np.asarray(out.reshape(*shape, 3))


def first_contact(part: Part, pc: PartCorner, tool: Tool, vertex_x: ArrayLike,
                  theta: ArrayLike) -> np.ndarray:
    """Where each start's first contact falls: 1 on one of the corner's facets, 0 on another
    edge of the outline, −1 nowhere (both fingers miss the part), shape (...).

    Each finger is probed along its centre line and its two sides (±r); the finger with the
    lower hit strikes first.
    """
    cx, th = np.broadcast_arrays(np.asarray(vertex_x, dtype=float),
                                 np.asarray(theta, dtype=float))
    outline = _outline_in_g(part, pc, cx.ravel(), th.ravel())
    r = tool.finger_radius
    n, m = tool.n, tool.m
    fx = np.array([n[0] - r, n[0], n[0] + r, m[0] - r, m[0], m[0] + r])
    fy = np.array([n[1]] * 3 + [m[1]] * 3)
    edge, yhit = first_hits(outline, fx)
    gap = yhit - fy[None, :]
    k = np.argmin(gap, axis=1)
    rows = np.arange(len(k))
    first = edge[rows, k]
    nn = len(part.outline)
    own = (first == pc.index) | (first == (pc.index - 1) % nn)
    out = np.where(~np.isfinite(gap[rows, k]), -1, np.where(own, 1, 0))
    return np.asarray(out.reshape(cx.shape))


def rest_contacts_clear(pc: PartCorner, tool: Tool, theta: ArrayLike,
                        margin: float = REST_MARGIN) -> np.ndarray:
    """Whether both fingers in two-finger contact at ϑ (eq. 10) lie on their facets at
    least ``margin`` × the facet's length from either end of its flat part (bool array).

    ``tool`` is after γ; lengths are those of the offset facets of round fingers
    (:attr:`pushplan.part.PartCorner.reach_m`).
    """
    return fingers_clear(pc, tool.n, tool.m, theta, margin)


def fingers_clear(pc: PartCorner, finger_n: ArrayLike, finger_m: ArrayLike, theta: ArrayLike,
                  margin: float = REST_MARGIN) -> np.ndarray:
    """:func:`rest_contacts_clear` for fingers given in G after γ, shape (2,) or (..., 2)
    broadcast with ϑ (many tool rotations at once)."""
    lam_m, lam_n = two_contact_positions(theta, pc.alpha, finger_n, finger_m)
    (m0, m1), (n0, n1) = pc.reach_m, pc.reach_n
    dm, dn = margin * pc.length_m, margin * pc.length_n
    return np.asarray((lam_m >= m0 + dm) & (lam_m <= m1 - dm) &
                      (lam_n >= n0 + dn) & (lam_n <= n1 - dn))


def _runs(row: np.ndarray) -> tuple[int, int] | None:
    """The longest run of True in a boolean row: (first, last) indices, or None."""
    best: tuple[int, int] | None = None
    j = 0
    n = len(row)
    while j < n:
        if row[j]:
            k = j
            while k + 1 < n and row[k + 1]:
                k += 1
            if best is None or k - j > best[1] - best[0]:
                best = (j, k)
            j = k + 1
        else:
            j += 1
    return best


class GridRegion:
    """One tier of a :class:`CaptureSet` with the interface of
    :class:`~pushplan.mechanics.stage2.CaptureRegion`, in the effective vertex's C_x.

    Each grid row ϑ_i keeps its longest run of captured starts, from its first to its last
    captured point (the boundary is not extrapolated past a captured grid point); between
    two rows the interval is the intersection of theirs. The rows kept are the longest
    block of consecutive rows with a run. Lengths are those of the effective vertex C' the
    planner places (C'_x = C_x + x_G·R(ϑ)(C' in P)).
    """

    def __init__(self, vertex_x: FloatArray, theta: FloatArray, mask: np.ndarray,
                 pc: PartCorner, tool: Tool, mu_contact: float) -> None:
        self.alpha = pc.alpha
        self.finger_n = (float(tool.n[0]), float(tool.n[1]))
        self.finger_m = (float(tool.m[0]), float(tool.m[1]))
        self.mu_contact = mu_contact
        self.finger_radius = tool.finger_radius
        ox, oy = effective_offset(pc.alpha, tool.finger_radius)
        self._off = (ox, oy)
        lo = np.full(len(theta), np.nan)
        hi = np.full(len(theta), np.nan)
        for i in range(len(theta)):
            run = _runs(mask[i])
            if run is not None:
                lo[i], hi[i] = vertex_x[run[0]], vertex_x[run[1]]
        has = np.isfinite(lo)
        block = _runs(has)
        keep = np.zeros(len(theta), dtype=bool)
        if block is not None:
            keep[block[0]: block[1] + 1] = True
        self._theta = theta[keep]
        self._lo = lo[keep]
        self._hi = hi[keep]

    @property
    def empty(self) -> bool:
        return len(self._theta) == 0

    @property
    def theta_range(self) -> tuple[float, float]:
        if self.empty:
            return (0.0, 0.0)
        return (float(self._theta[0]), float(self._theta[-1]))

    def _shift(self, th: FloatArray) -> FloatArray:
        ox, oy = self._off
        return np.asarray(ox * np.cos(th) - oy * np.sin(th))

    def bounds(self, theta: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The effective vertex's C_x interval at each ϑ (NaN outside the set)."""
        th = np.asarray(theta, dtype=float)
        if self.empty:
            nan = np.full(th.shape, np.nan)
            return nan, nan.copy()
        t = self._theta
        i = np.clip(np.searchsorted(t, th, side="right") - 1, 0, len(t) - 1)
        j = np.clip(i + 1, 0, len(t) - 1)
        on = np.isclose(th, t[i], rtol=0, atol=1e-12)
        j = np.where(on, i, j)
        inside = (th >= t[0] - 1e-12) & (th <= t[-1] + 1e-12)
        lo = np.maximum(self._lo[i], self._lo[j])
        hi = np.minimum(self._hi[i], self._hi[j])
        ok = inside & (hi >= lo)
        s = self._shift(th)
        return (np.asarray(np.where(ok, lo + s, np.nan)),
                np.asarray(np.where(ok, hi + s, np.nan)))

    def contains(self, cx: ArrayLike, theta: ArrayLike) -> np.ndarray:
        lo, hi = self.bounds(theta)
        c = np.asarray(cx, dtype=float)
        with np.errstate(invalid="ignore"):
            return np.asarray((c >= lo) & (c <= hi))

    def max_width(self, num: int = 721) -> float:
        if self.empty:
            return 0.0
        return float(np.max(self._hi - self._lo))


@dataclass(frozen=True)
class CaptureSet:
    """The capture set of one corner and tool on a grid of starts (``docs/capture.md``).

    Lengths in the part's unit, angles in radians. The boolean grids are indexed
    ``[i_theta][j_x]``.

    Attributes
    ----------
    part_name : str
    corner_index : int
        The pushed vertex in the outline as given.
    alpha, gamma : float
        The vertex angle and the tool rotation γ (eq. 16).
    finger_n, finger_m : (x, y)
        The fingers in G after γ.
    finger_radius, mu_contact, clearance : float
    theta_f : float
        The stage-3 rest orientation the simulated tier ends at (eqs. 13–15).
    vertex_x : tuple of float
        The grid of C_x, the real vertex's x_G at the start.
    theta : tuple of float
        The grid of ϑ0.
    analytic, guaranteed, simulated : tuple of tuple of bool
        The tiers.
    push_distance : tuple of tuple of float
        The worst settle distance of the simulated pushes from each start (tool travel
        from the start, to within ``settle_tolerance`` of the rest), NaN where not
        captured.
    pressure_models : tuple of str
        The pressure family of the simulated tier.
    rest_margin : float
        The fraction of a facet's length a rest contact keeps from the facet's ends.
    settle_tolerance : float
    pushes : int
        How many pushes were simulated.
    """

    part_name: str
    corner_index: int
    alpha: float
    gamma: float
    finger_n: tuple[float, float]
    finger_m: tuple[float, float]
    finger_radius: float
    mu_contact: float
    clearance: float
    theta_f: float
    vertex_x: tuple[float, ...]
    theta: tuple[float, ...]
    analytic: tuple[tuple[bool, ...], ...]
    guaranteed: tuple[tuple[bool, ...], ...]
    simulated: tuple[tuple[bool, ...], ...]
    push_distance: tuple[tuple[float, ...], ...]
    pressure_models: tuple[str, ...]
    rest_margin: float
    settle_tolerance: float
    pushes: int
    schema_version: int = SCHEMA_VERSION

    def tier(self, name: str) -> np.ndarray:
        """One tier as a boolean array, shape (I, J)."""
        if name not in TIERS:
            raise InputError("tier", name, f"one of {', '.join(TIERS)}")
        return np.asarray(getattr(self, name), dtype=bool).reshape(len(self.theta),
                                                                   len(self.vertex_x))

    def count(self, name: str) -> int:
        """The number of starts in a tier."""
        return int(np.count_nonzero(self.tier(name)))

    @property
    def tool(self) -> Tool:
        """The tool after γ (its fingers as held here)."""
        return Tool(self.finger_n, self.finger_m, 0.0, self.finger_radius)

    def region(self, name: str, part: Part) -> GridRegion:
        """A tier as a region for the planner (:class:`GridRegion`)."""
        pc = part.corner(self.corner_index, self.finger_radius)
        return GridRegion(np.asarray(self.vertex_x), np.asarray(self.theta), self.tier(name),
                          pc, self.tool, self.mu_contact)

    def distances(self) -> FloatArray:
        """The push distances as an array (I, J), NaN where not captured."""
        return np.asarray(self.push_distance, dtype=float).reshape(len(self.theta),
                                                                   len(self.vertex_x))

    def to_dict(self) -> dict[str, Any]:
        return to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> CaptureSet:
        return from_dict(cls, data)
