"""The early stop of the quasi-static simulator (:mod:`pushplan.sim.quasistatic`,
``stop_early``): when a push has settled between both fingers or has escaped them."""

from __future__ import annotations

import math

import numpy as np

from ..geometry import FloatArray
from ._qs_contact import _OFF
from ._qs_model import SimSettings, _Batch, _fingers_world, _rot

#: With ``stop_early``, a settled push stops once the bound on its remaining turn is below
#: this fraction of the settle tolerance.
TAIL_FRACTION = 0.25
#: Contact normals (sine of their angle) at least this far from parallel fix the part.
NONPARALLEL = math.sin(math.radians(1.0))
#: Clearance (× L) by which both finger paths must miss the part for it to have escaped.
ESCAPE_MARGIN = 1e-6


class _EarlyStop:
    """The stop tests of ``stop_early`` (see ``docs/simulator.md``), per push.

    *Settled.* From the moment both fingers touch, with contact normals at least 1° from
    parallel (so that the orientation fixes the part's place; on one facet it could still
    slide along the fingers), the orientation is sampled at checkpoints every L/4 of tool
    travel (interpolated inside the step that passes one); a finger that leaves starts
    them afresh. With the last five, and the turns a₁, a₂ over the last two quarters:
    stage 3 approaches its rest as e^(−ks), so a₂/a₁ = ρ = e^(−kL/4) and the turn still to
    come is the geometric tail |a₂| ρ/(1 − ρ); and while the turning rate does not grow
    again it is at most |a₂| × (the rest of the travel)/(L/4). The push stops once it
    has turned less than the settle tolerance over the last L and the smaller of these
    bounds (the first only where a₁, a₂ turn the same way and ρ < 1) is below
    ``TAIL_FRACTION`` × the tolerance.

    *Escaped.* No finger in contact, and the straight path of each finger from where it
    is (a ray along the push) stays farther than its radius from the part, which does
    not move without contact: no polygon edge crosses the ray, no vertex lies within the
    radius of it, and the finger lies farther than the radius from every edge.
    """

    def __init__(self, b: _Batch, cfg: SimSettings) -> None:
        self.b = b
        self.tol = cfg.settle_tolerance
        self.quarter = 0.25 * b.size
        self.next = np.full(b.m, np.inf)  # travel of the next checkpoint
        self.theta = np.zeros((b.m, 5))  # the orientation at the last five checkpoints
        self.count = np.zeros(b.m, dtype=int)  # checkpoints since both fingers touch
        self.still = b.amp <= 0  # wiggling parts oscillate: never settled early

    def update(self, acc: np.ndarray, c: FloatArray, th0: FloatArray, th: FloatArray,
               travel: FloatArray, h: FloatArray, mode: np.ndarray, normal: FloatArray,
               ) -> np.ndarray:
        """After an accepted step of the pushes ``acc`` (orientation ``th0`` before it,
        state ``c``, ``th``, ``travel``, ``mode`` and contact normals (r, 2, 2) after it,
        length ``h``): the stop code of each (0 to go on, 1 settled, 2 escaped)."""
        code = np.zeros(acc.size, dtype=np.int8)
        cross = normal[:, 0, 0] * normal[:, 1, 1] - normal[:, 0, 1] * normal[:, 1, 0]
        both = np.all(mode != _OFF, axis=1) & self.still[acc] & \
            (np.abs(cross) >= NONPARALLEL)
        off = acc[~both]
        self.count[off] = 0
        self.next[off] = np.inf
        new = both & (self.count[acc] == 0)
        rows = acc[new]
        self.theta[rows, -1] = th[new]
        self.count[rows] = 1
        self.next[rows] = travel[new] + self.quarter[rows]
        passed = both & ~new & (travel >= self.next[acc])
        if passed.any():
            rows = acc[passed]
            s1 = travel[passed]
            s0 = s1 - h[passed]
            mark = self.next[rows]
            f = np.clip((mark - s0) / np.maximum(s1 - s0, 1e-300), 0.0, 1.0)
            t_mark = th0[passed] + f * (th[passed] - th0[passed])
            cp = self.theta[rows]
            cp[:, :-1] = cp[:, 1:]
            cp[:, -1] = t_mark
            self.theta[rows] = cp
            self.count[rows] += 1
            self.next[rows] = mark + self.quarter[rows]
            a1 = cp[:, 3] - cp[:, 2]
            a2 = cp[:, 4] - cp[:, 3]
            left = np.maximum(self.b.dist[rows] - s1, 0.0) / self.quarter[rows]
            decay = (a1 * a2 > 0) & (np.abs(a2) < np.abs(a1))
            with np.errstate(divide="ignore", invalid="ignore"):
                rho = np.where(decay, a2 / a1, 0.0)
                geo = np.where(decay, rho / (1.0 - rho), np.inf)
            tail = np.abs(a2) * np.minimum(geo, left)
            settled = (self.count[rows] >= 5) & (np.abs(cp[:, 4] - cp[:, 0]) < self.tol) & \
                (tail <= TAIL_FRACTION * self.tol)
            code[np.flatnonzero(passed)[settled]] = 1
        loose = np.all(mode == _OFF, axis=1)
        if loose.any():
            sub = np.flatnonzero(loose)
            code[sub[self._escaped(acc[sub], c[sub], th[sub], travel[sub])]] = 2
        return code

    def _escaped(self, rows: np.ndarray, c: FloatArray, th: FloatArray, travel: FloatArray,
                 ) -> np.ndarray:
        """Whether neither finger's path along the push meets the part any more."""
        b = self.b
        ed = b.edges
        v = c[:, None, :] + _rot(ed.start[rows] - b.com_b[rows, None, :], th[:, None])
        e = _rot(ed.vec[rows], th[:, None])  # (r, E, 2)
        f = _fingers_world(b, rows, travel)  # (r, 2, 2)
        ux, uy = b.u[rows, 0, None, None], b.u[rows, 1, None, None]
        d = v[:, None] - f[:, :, None]  # (r, 2, E, 2): vertices from each finger
        a0 = d[..., 0] * ux + d[..., 1] * uy  # along the push
        p0 = -d[..., 0] * uy + d[..., 1] * ux  # across it
        ea = (e[..., 0] * b.u[rows, 0, None] + e[..., 1] * b.u[rows, 1, None])[:, None]
        ep = (-e[..., 0] * b.u[rows, 1, None] + e[..., 1] * b.u[rows, 0, None])[:, None]
        a1, p1 = a0 + ea, p0 + ep
        rad = (b.radius_geom[rows] + ESCAPE_MARGIN * b.size[rows])[:, None, None]
        vert = np.where(a0 < 0, np.hypot(a0, p0), np.abs(p0)) > rad
        with np.errstate(divide="ignore", invalid="ignore"):
            at = a0 + (a1 - a0) * p0 / (p0 - p1)
            len2 = ea * ea + ep * ep
            t = np.where(len2 > 0, np.clip(-(a0 * ea + p0 * ep) / len2, 0.0, 1.0), 0.0)
        crossing = (p0 * p1 < 0) & (at >= 0)
        near = np.hypot(a0 + t * ea, p0 + t * ep) > rad
        return np.asarray(np.all(vert & ~crossing & near, axis=(1, 2)))
