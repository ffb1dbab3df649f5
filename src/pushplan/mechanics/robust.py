"""The guaranteed tier of the robust capture set (beyond Balorda & Bajd 1994, §II, eqs. 2–7).

The paper's stage-2 test (eqs. 2–7, :func:`~pushplan.mechanics.stage2.capture_region`)
accepts a start only if the first finger turns the part the right way at once and keeps
doing so. Many more starts are captured: a part that first turns the "wrong" way also
slides across the push, and its second facet can still land on the second finger. This
module proves such starts for **every** support pressure distribution whose centre of
pressure is the centre of mass T and whose support lies in the part's convex hull (so in
the disk of radius ρ, the largest CoM–outline distance, about T). The derivation is in
``docs/capture.md`` ("The guaranteed tier"); in brief:

1. *Single contact.* With one finger on its facet at the position u (from the effective
   vertex C'), the part's pose relative to the tool, up to travel along y_G, is fixed by
   (ϑ, u). For a centre of rotation (COR) c, written in the effective frame P', the contact
   kinematics give the slide per turn

       du/dϑ = (u − c_x) tan ϑ − c_y                                       (R1)

   (right finger M on the x_P facet; the left finger by mirror symmetry).
2. *Where the COR can be.* For the contact force's line L (a friction-cone edge while the
   contact slides) every distribution puts c in the parabola with focus T and directrix L,
   |c − T| <= dist(c, L) (R2), and, for |c − T| = R > ρ,

       dist(T, L) <= V* (2R − ρ) / (2 (R − ρ)² sqrt(1 − ρ²/R²))            (R3)

   with V* the largest second moment along any direction of a distribution on the hull
   with centroid T. The extreme slide rates over this convex set are closed-form (R1 is
   linear in c); a sliding mode must also slide the way its friction assumes, and with
   finger friction the contact may stick (du/dϑ = 0).
3. *The tube.* The rotation sense comes from Mason's voting rule (the two cone edges and
   the pushing line, the majority about T); it must stay the same over the whole motion, so
   ϑ is monotone and u(ϑ) obeys the differential inclusion du/dϑ ∈ [f_lo, f_hi]. Its
   solutions stay in a tube grown step by step from a box enclosure (the bounds are taken
   over each step's box, so the enclosure does not rely on Lipschitz bounds). A start is
   accepted when the whole tube reaches two-finger contact (u = λ_M(ϑ) of eq. 10, the other
   finger on its facet) before any failure: the contact leaving its facet, the other
   finger touching another edge of the real outline, or the sense becoming undetermined.
4. *Stage 3.* The entry interval of orientations, joined with the rest interval, must lie
   where the CoM is in the guaranteed class of Fig. 11 and both contacts are on their
   facets, and the rest contacts lie at least ``rest_margin`` from the facets' ends.

The eqs. 2–7 region is not a subset. Its starts were once accepted on the paper's argument
(a contact that slides away from the vertex never changes its rotation sense), but the
contact can slide towards the vertex on a support that turns the part fast (R1 with the
centre of rotation near the CoM), and drawn plans inside the region fail in the simulator
on such supports (``docs/planning.md``, "The stage-2 slide can run towards the vertex").
They are proven by the tube like every other start, or not at all.

Steps 1 and 2, the bounds over every distribution (:func:`support_second_moment`,
:func:`cor_radius_bound`, :func:`slide_rate_bounds`), are worked out in
:mod:`pushplan.mechanics.single_contact`; this module integrates the tube (step 3) and
tests the capture (steps 3 and 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..corner import Corner
from ..geometry import FloatArray
from ..part import Part
from ..polygon import point_in_polygon, segment_segment_distance
from ..tool import Tool
from .friction import friction_ambiguity
from .guarantee import Guarantee, guaranteed_class, inner_margin, two_contact_positions
from .single_contact import cor_radius_bound, slide_rate_bounds, support_second_moment
from .stage2 import capture_region, check_friction
from .stage3 import analyze_stage3

__all__ = ["guaranteed_capture", "two_finger_contact", "slide_rate_bounds", "cor_radius_bound",
           "support_second_moment", "STEP"]

#: The orientation step of the tube integration (radians).
STEP = math.radians(0.25)
#: Relative inflation of each step's tube growth (covers rounding in the box bounds).
_GROWTH_SAFETY = 1e-6
#: Moment arms (relative to the part size) below which Mason's votes count as undetermined.
_VOTE_TOL = 1e-9


@dataclass(frozen=True)
class _Side:
    """One finger striking first, written as the right finger M on the x_P facet.

    For the left finger the whole scene is mirrored about y_G (``mirrored``): x_G → −x_G,
    ϑ → π − α − ϑ, the fingers and the facets swap and the corner is mirrored.
    """

    alpha: float
    eta: float
    xi: float
    r: float
    mu: float
    reach: tuple[float, float]
    reach_other: tuple[float, float]
    finger_m: tuple[float, float]
    finger_n: tuple[float, float]
    edges: FloatArray  # (E, 2, 2) real outline edges in P' except the other facet
    polygon: FloatArray  # (n, 2) real outline in P'
    rho: float
    vstar: float
    mirrored: bool


def _mason_sense(side: _Side, th: FloatArray, u: FloatArray) -> FloatArray:
    """Mason's voting rule at (ϑ, u): +1, −1, or 0 where a vote line passes through T."""
    eta, xi, r, mu = side.eta, side.xi, side.r, side.mu
    tol = _VOTE_TOL * side.rho
    dx = u - eta
    votes = np.zeros(np.broadcast(th, u).shape)
    zero = np.zeros(votes.shape, dtype=bool)
    for v in (dx + mu * (xi - r), dx - mu * (xi - r),
              dx * np.cos(th) + (xi - r) * np.sin(th)):
        votes += np.where(np.abs(v) > tol, np.sign(v), 0.0)
        zero |= np.abs(v) <= tol
    sense = np.sign(votes)
    # With a vote undetermined the remaining two must agree.
    return np.asarray(np.where(zero & (np.abs(votes) < 2), 0.0, sense))


def _other_finger(side: _Side, th: FloatArray, u: FloatArray) -> FloatArray:
    """The other finger N in P' when M is at u: (u, 0) − R(−ϑ)(M − N), shape (..., 2)."""
    dx = side.finger_m[0] - side.finger_n[0]
    dy = side.finger_m[1] - side.finger_n[1]
    c, s = np.cos(th), np.sin(th)
    return np.stack([u - (c * dx + s * dy), -(-s * dx + c * dy) + 0.0 * u], axis=-1)


def _rate_box(side: _Side, ta: FloatArray, tb: FloatArray, s: FloatArray, u_lo: FloatArray,
              u_hi: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Bounds of du/dϑ over the step's box, from its ϑ ends and three u (ends and middle)."""
    us = np.stack([u_lo, 0.5 * (u_lo + u_hi), u_hi], axis=0)
    t2 = np.stack([ta, tb], axis=0)[:, None, :]
    f_lo, f_hi = slide_rate_bounds(t2, us[None, :, :], s[None, None, :], side.alpha,
                                   (side.eta, side.xi), side.mu, side.rho, side.vstar,
                                   finger_radius=side.r)
    return (np.min(f_lo.reshape(-1, ta.size), axis=0),
            np.max(f_hi.reshape(-1, ta.size), axis=0))


def _grow(s: FloatArray, h: float, f_lo: FloatArray, f_hi: FloatArray,
          ) -> tuple[FloatArray, FloatArray]:
    """The change of u over a step of s·h in ϑ for du/dϑ in [f_lo, f_hi], slightly widened."""
    d_lo = np.where(s > 0, h * f_lo, -h * f_hi)
    d_hi = np.where(s > 0, h * f_hi, -h * f_lo)
    return (np.asarray(d_lo - _GROWTH_SAFETY * np.abs(d_lo)),
            np.asarray(d_hi + _GROWTH_SAFETY * np.abs(d_hi)))


def _tube(side: _Side, th0: FloatArray, u0: FloatArray, sense: FloatArray,
          ) -> tuple[np.ndarray, FloatArray, FloatArray]:
    """Integrate the tube of every start; (accepted, entry_lo, entry_hi) in the side's ϑ."""
    k = th0.size
    h = STEP
    th = th0.copy()
    ulo, uhi = u0.copy(), u0.copy()
    alive = np.ones(k, dtype=bool)
    ok = np.zeros(k, dtype=bool)
    e_first = np.full(k, np.nan)
    e_last = np.full(k, np.nan)
    a = side.alpha
    fm, fn = np.array(side.finger_m), np.array(side.finger_n)
    spread = float(np.hypot(*(fm - fn)))
    rlo, rhi = side.reach
    olo, ohi = side.reach_other
    edges = side.edges
    lam0, _ = two_contact_positions(th0, a, fn, fm)
    alive &= u0 < lam0
    max_steps = int(math.ceil(1.5 * math.pi / h)) + 2
    for _ in range(max_steps):
        idx = np.flatnonzero(alive)
        if idx.size == 0:
            break
        s = sense[idx]
        ta = th[idx]
        tb = ta + s * h
        lo, hi = ulo[idx], uhi[idx]

        def rate(u_lo: FloatArray, u_hi: FloatArray) -> tuple[FloatArray, FloatArray]:
            return _rate_box(side, ta, tb, s, u_lo, u_hi)  # noqa: B023

        def grow(f_lo: FloatArray, f_hi: FloatArray) -> tuple[FloatArray, FloatArray]:
            return _grow(s, h, f_lo, f_hi)  # noqa: B023

        lam_a, ln_a = two_contact_positions(ta, a, fn, fm)
        lam_b, ln_b = two_contact_positions(tb, a, fn, fm)
        # Live states have not reached the contact curve u = λ_M(ϑ): the box's upper end
        # is clipped there (an unbounded slide only brings the contact sooner).
        lam_top = np.maximum(lam_a, lam_b)
        f_lo, f_hi = rate(lo, hi)
        box_lo, box_hi = lo, np.minimum(hi, lam_top)
        for _ in range(4):
            # A priori enclosure: widen the box by half again the predicted step, take the
            # bounds over it, and stop once the step stays inside.
            d_lo, d_hi = grow(f_lo, f_hi)
            box_lo = np.minimum(box_lo, lo + 1.5 * np.minimum(d_lo, 0.0))
            box_hi = np.minimum(np.maximum(box_hi, hi + 1.5 * np.maximum(d_hi, 0.0)), lam_top)
            g_lo, g_hi = rate(box_lo, np.maximum(box_hi, box_lo))
            f_lo, f_hi = np.minimum(f_lo, g_lo), np.maximum(f_hi, g_hi)
            d_lo, d_hi = grow(f_lo, f_hi)
            if np.all(lo + d_lo >= box_lo):
                break
        new_lo, new_hi = lo + d_lo, hi + d_hi
        fail = np.isnan(new_lo) | np.isnan(new_hi) | ~np.isfinite(new_lo)
        # The step's result must lie inside the box its bounds were taken over.
        fail |= new_lo < box_lo - 1e-12 * spread
        live_hi = np.maximum(box_hi, box_lo)
        # The contact stays on its facet, the facet stays reachable (cos ϑ > 0).
        fail |= (box_lo <= rlo) | (live_hi >= rhi)
        fail |= (np.cos(ta) <= 1e-9) | (np.cos(tb) <= 1e-9)
        # Mason's sense is monotone in u and in ϑ over the box: its corners decide.
        for t_ in (ta, tb):
            for u_ in (box_lo, live_hi):
                fail |= _mason_sense(side, t_, u_) != s
        # The other finger touches no edge of the real outline but its own facet: its
        # positions over the step lie within |M − N| h of the two end segments.
        delta = spread * h * (1 + 1e-9)
        for t_ in (ta, tb):
            p0 = _other_finger(side, t_, box_lo)
            p1 = _other_finger(side, t_, live_hi)
            if edges.size:
                dist = segment_segment_distance(p0, p1, edges[:, 0], edges[:, 1])
                fail |= np.min(dist, axis=1) <= side.r + delta
            fail |= point_in_polygon(p0, side.polygon)
        # Where the tube meets the contact curve u = λ_M(ϑ), the other finger must be on
        # its own facet.
        touch = box_hi >= np.minimum(lam_a, lam_b)
        off = ~((ln_a > olo) & (ln_a < ohi) & (ln_b > olo) & (ln_b < ohi))
        fail |= touch & off
        first = touch & np.isnan(e_first[idx])
        e_first[idx[first]] = ta[first]
        done = (new_lo >= lam_b) & ~fail
        e_last[idx[done]] = tb[done]
        ok[idx[done]] = True
        alive[idx[fail | done]] = False
        th[idx] = tb
        ulo[idx] = new_lo
        uhi[idx] = np.minimum(new_hi, lam_b)
    return ok, e_first, e_last


@dataclass(frozen=True)
class _Stage3Window:
    """The orientations where stage 3 is safe: ``(lo, hi)`` or None."""

    lo: float
    hi: float
    domain: tuple[float, float]


def _stage3_window(pc_corner: Corner, tool: Tool, mu: float, reach_m: tuple[float, float],
                   reach_n: tuple[float, float], rest_margin: float,
                   num: int = 4001) -> _Stage3Window | None:
    """The connected set of stage-3 orientations around the rest interval where the CoM is
    in the guaranteed class (Fig. 11) and both contacts are on their facets; None when the
    rest contacts come closer than ``rest_margin`` to a facet's end or there is no stable
    rest."""
    s3 = analyze_stage3(pc_corner, tool)
    if not s3.stable:
        return None
    n, m = tool.n, tool.m
    if mu > 0.0:
        amb = friction_ambiguity(pc_corner, tool, mu)
        rest = (float(amb.interval[0]), float(amb.interval[1]))
        if not (math.isfinite(rest[0]) and math.isfinite(rest[1])):
            return None
    else:
        rest = (s3.theta_f, s3.theta_f)
    lo_d, hi_d = s3.domain

    def good(th: FloatArray, margin: float) -> np.ndarray:
        lm, ln = two_contact_positions(th, pc_corner.alpha, n, m)
        return np.asarray((inner_margin(th, pc_corner, n, m) > 0.0)
                          & (lm > reach_m[0] + margin) & (lm < reach_m[1] - margin)
                          & (ln > reach_n[0] + margin) & (ln < reach_n[1] - margin)
                          & (th > lo_d) & (th < hi_d))

    rest_th = np.linspace(rest[0], rest[1], 201)
    if not np.all(good(rest_th, rest_margin)):
        return None
    th = np.linspace(lo_d, hi_d, num)
    g = good(th, 0.0)
    i0 = int(np.searchsorted(th, rest[0]))
    i1 = int(np.searchsorted(th, rest[1]))
    # Walk out from the rest interval to the first bad sample on each side; the window
    # ends one sample inside.
    bad_lo = np.flatnonzero(~g[:i0])
    bad_hi = np.flatnonzero(~g[i1:])
    lo = th[bad_lo[-1] + 1] if bad_lo.size else th[0]
    hi = th[i1 + bad_hi[0] - 1] if bad_hi.size else th[-1]
    lo = max(float(lo), lo_d + 1e-9)
    hi = min(float(hi), hi_d - 1e-9)
    lo, hi = min(lo, rest[0]), max(hi, rest[1])
    if guaranteed_class(pc_corner, n, m, (lo, hi)).status is not Guarantee.GUARANTEED:
        return None
    return _Stage3Window(lo, hi, (lo_d, hi_d))


def _first_contacts(poly_g: FloatArray, r: float, finger: FloatArray) -> tuple[FloatArray,
                                                                                FloatArray]:
    """Travel of ``finger`` (x, y) up to each feature of the outline dilated by r.

    poly_g : (k, n, 2) the real outline in G for k starts. Returns (travel to each edge's
    outward offset segment (k, n), travel to each vertex circle (k, n)), inf where missed.
    """
    a = poly_g
    b = np.roll(poly_g, -1, axis=1)
    e = b - a
    ln = np.hypot(e[..., 0], e[..., 1])
    out = np.stack([e[..., 1], -e[..., 0]], axis=-1) / ln[..., None]
    a2, b2 = a + r * out, b + r * out
    x = float(finger[0])
    lo_x, hi_x = np.minimum(a2[..., 0], b2[..., 0]), np.maximum(a2[..., 0], b2[..., 0])
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (x - a2[..., 0]) / (b2[..., 0] - a2[..., 0])
        y = a2[..., 1] + t * (b2[..., 1] - a2[..., 1])
    seg = np.where((lo_x <= x) & (x <= hi_x) & (hi_x > lo_x), y - finger[1], np.inf)
    if r > 0.0:
        dx = x - a[..., 0]
        inside = np.abs(dx) <= r
        yc = a[..., 1] - np.sqrt(np.maximum(r * r - dx * dx, 0.0))
        circ = np.where(inside, yc - finger[1], np.inf)
    else:
        circ = np.full(seg.shape, np.inf)
    return np.asarray(seg), np.asarray(circ)


def _stage2(part: Part, corner_index: int, tool: Tool, mu: float, cx: FloatArray,
            th: FloatArray) -> tuple[np.ndarray, np.ndarray, FloatArray, FloatArray]:
    """The stage-2 proof for flat arrays of starts.

    Returns (tube, analytic, entry_lo, entry_hi): the tube reaches two-finger contact; the
    start lies in the eqs. 2-7 region (first contact on the corner's facet either way, for
    reporting: it proves nothing); the orientations at which the tube enters stage 3 (NaN
    where it does not).
    """
    r = float(tool.finger_radius)
    pc = part.corner(corner_index, r)
    corner = pc.corner
    a = pc.alpha
    n, m = tool.n, tool.m
    k = cx.size
    # The real outline in P (vertex i at the origin, counter-clockwise) and in P'.
    poly_p = pc.frame.inverse_apply(part.vertices)
    poly_p = np.roll(poly_p, -pc.index, axis=0)
    off = np.array([-r / math.tan(a / 2), -r])
    poly_e = poly_p - off
    nv = len(poly_p)
    rho = part.radius()
    vstar = support_second_moment(part.vertices, np.asarray(part.com, dtype=float))
    # Where each finger first meets the dilated outline (edge 0: M facet, edge n-1: N).
    c, s = np.cos(th), np.sin(th)
    rot = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (k, 2, 2)
    shift = np.stack([cx, np.zeros_like(cx)], -1)
    poly_g = np.einsum("kab,nb->kna", rot, poly_p) + shift[:, None]
    seg_m, circ_m = _first_contacts(poly_g, r, m)
    seg_n, circ_n = _first_contacts(poly_g, r, n)
    every = np.concatenate([seg_m, circ_m, seg_n, circ_n], axis=1)
    order = np.argsort(every, axis=1)
    best = order[:, 0]
    t_best = np.take_along_axis(every, order[:, :1], axis=1)[:, 0]
    t_next = np.take_along_axis(every, order[:, 1:2], axis=1)[:, 0]
    clear = np.isfinite(t_best) & (t_next > t_best + 1e-9 * rho)
    # C' in G and the first contact's position on its offset facet.
    ce = shift + np.einsum("kab,b->ka", rot, off)
    with np.errstate(divide="ignore", invalid="ignore"):
        u_m = (m[0] - ce[:, 0]) / c
        u_n = (n[0] - ce[:, 0]) / np.cos(th + a)
    analytic = capture_region(pc, tool, mu).contains(ce[:, 0], th)
    sides = _sides(poly_e, pc.reach_m, pc.reach_n, corner, r, mu, m, n, rho, vstar)
    tube = np.zeros(k, dtype=bool)
    an = np.zeros(k, dtype=bool)
    entry_lo = np.full(k, np.nan)
    entry_hi = np.full(k, np.nan)
    for side, first, u0 in ((sides[0], clear & (best == 0), u_m),
                            (sides[1], clear & (best == 3 * nv - 1), u_n)):
        idx = np.flatnonzero(first & (u0 > side.reach[0]) & (u0 < side.reach[1]))
        if idx.size == 0:
            continue
        an[idx] = analytic[idx]
        th_s = np.pi - a - th[idx] if side.mirrored else th[idx]
        sense = _mason_sense(side, th_s, u0[idx])
        go = sense != 0
        j = idx[go]
        ok, e1, e2 = _tube(side, th_s[go], u0[j], sense[go])
        if side.mirrored:
            e1, e2 = np.pi - a - e1, np.pi - a - e2
        tube[j] = ok
        entry_lo[j] = np.where(ok, np.fmin(e1, e2), np.nan)
        entry_hi[j] = np.where(ok, np.fmax(e1, e2), np.nan)
        # Eqs. 2-7 starts get no pass: the paper's premise that their contact slides away
        # from the vertex does not hold for every support (docs/planning.md, "The stage-2
        # slide can run towards the vertex"), so they are proven by the tube or not at all.
    return tube, an, entry_lo, entry_hi


def two_finger_contact(part: Part, corner_index: int, tool: Tool, mu_contact: float,
                       vertex_x: ArrayLike, theta: ArrayLike) -> np.ndarray:
    """Whether each start provably reaches two-finger contact on the corner's facets.

    The stage-2 half of :func:`guaranteed_capture`: the first finger strikes its facet of
    the corner, and the tube of all single-contact motions (R1-R3, Mason's rule) reaches
    u = λ(ϑ) of eq. (10) with the other finger on its facet before any failure. Stage 3 is
    not examined. A start of the eqs. (2)-(7) region is not accepted on the paper's
    argument (its premise, a contact sliding away from the vertex, fails for some supports:
    docs/planning.md).

    Parameters
    ----------
    part, corner_index, tool, mu_contact, vertex_x, theta : as :func:`guaranteed_capture`.

    Returns
    -------
    ndarray of bool
    """
    mu = check_friction("mu_contact", mu_contact)
    cx, th = np.broadcast_arrays(np.asarray(vertex_x, dtype=float),
                                 np.asarray(theta, dtype=float))
    tube, _, _, _ = _stage2(part, corner_index, tool, mu, cx.ravel(), th.ravel())
    return np.asarray(tube).reshape(cx.shape)


def guaranteed_capture(part: Part, corner_index: int, tool: Tool, mu_contact: float,
                       vertex_x: ArrayLike, theta: ArrayLike, *,
                       rest_margin: float = 1.0) -> np.ndarray:
    """Whether each start is proven captured for every support pressure with CoP at the CoM.

    A start (C_x, ϑ0) — C_x the x_G coordinate of the part's real vertex C, ϑ0 the angle
    from x_G to x_P — is accepted when it provably reaches two-finger contact on the
    corner's facets (:func:`two_finger_contact`: the eqs. 2-7 region, or the tube of all
    single-contact motions) and stage 3, from every entry orientation to rest, keeps the CoM
    in the guaranteed class of Fig. 11 with both contacts on their facets, the rest
    contacts at least ``rest_margin`` from the facets' ends. The support may be any
    pressure distribution in the part's convex hull whose centroid is the CoM.

    Parameters
    ----------
    part : Part
    corner_index : int
        The vertex index in the outline as given (``part.corner(i, r)``).
    tool : Tool
        Already rotated by γ; its finger radius r is used.
    mu_contact : float
        Finger friction μ_c.
    vertex_x, theta : array_like
        Broadcast together; radians.
    rest_margin : float
        The least distance of the rest contacts from the facets' ends (part length unit).

    Returns
    -------
    ndarray of bool
        The broadcast shape of ``vertex_x`` and ``theta``.

    Notes
    -----
    Cost: about a millisecond per start (the tube's steps run for all starts at once).
    """
    mu = check_friction("mu_contact", mu_contact)
    cx, th = np.broadcast_arrays(np.asarray(vertex_x, dtype=float),
                                 np.asarray(theta, dtype=float))
    shape = cx.shape
    r = float(tool.finger_radius)
    pc = part.corner(corner_index, r)
    window = _stage3_window(pc.corner, tool, mu, pc.reach_m, pc.reach_n, rest_margin)
    if window is None or cx.size == 0:
        return np.zeros(shape, dtype=bool)
    tube, _, e_lo, e_hi = _stage2(part, corner_index, tool, mu, cx.ravel(), th.ravel())
    # The window's ends lie within 1e-9 of the domain's where nothing else bounds them.
    inside = (e_lo >= window.lo - 2e-9) & (e_hi <= window.hi + 2e-9)
    return np.asarray(tube & inside).reshape(shape)


def _sides(poly_e: FloatArray, reach_m: tuple[float, float], reach_n: tuple[float, float],
           corner: Corner, r: float, mu: float, m: FloatArray, n: FloatArray, rho: float,
           vstar: float) -> tuple[_Side, _Side]:
    """The M-first side and the mirrored N-first side."""
    a = corner.alpha
    nv = len(poly_e)
    e0 = np.stack([poly_e, np.roll(poly_e, -1, axis=0)], axis=1)  # edge i: v_i -> v_i+1
    # M first: the other facet (N) is edge n−1.
    side_m = _Side(a, corner.eta, corner.xi, r, mu, reach_m, reach_n,
                   (float(m[0]), float(m[1])), (float(n[0]), float(n[1])),
                   np.delete(e0, nv - 1, axis=0), poly_e, rho, vstar, False)
    ref = np.array([[math.cos(a), math.sin(a)], [math.sin(a), -math.cos(a)]])
    poly_r = poly_e @ ref.T
    er = np.stack([poly_r, np.roll(poly_r, -1, axis=0)], axis=1)
    mc = corner.mirrored()
    side_n = _Side(a, mc.eta, mc.xi, r, mu, reach_n, reach_m,
                   (-float(n[0]), float(n[1])), (-float(m[0]), float(m[1])),
                   np.delete(er, 0, axis=0), poly_r, rho, vstar, True)
    return side_m, side_n
