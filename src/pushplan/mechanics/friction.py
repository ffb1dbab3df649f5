"""Finger friction: the ambiguity of the rest orientation (Balorda & Bajd 1994, §II-C, eq. 17).

With frictionless fingers the part held in stage 3 comes to rest only at ϑ_f, where the CoM
lies on the line through the ICR along the pushing direction (r = 0, Figs. 6–7). With a
contact friction μ_c each contact force may lie anywhere inside its friction cone, so a
support friction of a pure translation along y_G (a force −μ_s m g ŷ_G through the CoM, for
any pressure distribution whose centroid is the CoM) can be balanced over a whole range of
orientations: the part can rest wherever the CoM lies between the lines u and v (Fig. 11).

Derivation (``docs/friction.md``). In the tool frame G, at orientation ϑ, the fingers touch
the facets at N and M with inward unit normals

    n_M = (−sin ϑ, cos ϑ),    n_N = (sin(ϑ + α), −cos(ϑ + α)),

and tangents t = (−n_y, n_x). A contact force inside the cone |F·t| <= μ_c F·n is a
non-negative combination of the cone's edges e± = n ± μ_c t. Rest (the part translating
with the tool) needs F_M + F_N = ŷ (in units of μ_s m g) and zero moment about the CoM T:

    M × F_M + N × F_N = T × (F_M + F_N) = T_x.

The feasible forces form a polytope; the moment M × F_M + N × F_N is linear on it, so its
range [u, v] is reached at the polytope's vertices: one edge of each cone, or ŷ inside one
cone with the other force zero. u and v are the lines x = u and x = v of G, parallel to the
push through the crossings of the cone edges. The part can rest at ϑ exactly when
u(ϑ) <= ᴳT_x(ϑ) <= v(ϑ); for μ_c = 0 both lines pass through the ICR and the condition is
ᴳT_x = ICR_x, i.e. dᴳT_y/dϑ = 0 (eq. 13).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _display
from .._serialize import SCHEMA_VERSION, from_dict, to_dict
from ..corner import Corner
from ..errors import InputError
from ..geometry import FloatArray, check_finite, cross2
from ..roots import illinois
from ..tool import Tool
from .stage3 import Stage3Status, analyze_stage3, com_path, orientation_domain

__all__ = [
    "AmbiguityStatus",
    "FrictionAmbiguity",
    "contact_normals",
    "rest_lines",
    "rest_margin",
    "friction_ambiguity",
]

BoolArray = NDArray[np.bool_]

#: Grid spacing (radians) of the scan for the rest set before the ends are refined.
SCAN_STEP = math.radians(0.05)


class AmbiguityStatus(enum.StrEnum):
    """Outcome of the friction analysis."""

    #: The frictionless ϑ_f exists; ``interval`` is the rest interval around it.
    OK = "ok"
    #: Stage 3 has no stable frictionless minimum (see ``stage3_status``); the rest set is
    #: still given where it exists, but there is no interval around ϑ_f.
    NO_FRICTIONLESS_REST = "no-frictionless-rest"


def contact_normals(theta: ArrayLike, alpha: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Inward unit normals of the M and N facets in G at orientation ϑ, each (..., 2).

    n_M = (−sin ϑ, cos ϑ) is y_P; n_N = (sin(ϑ+α), −cos(ϑ+α)) points from the N facet
    into the part.
    """
    th = np.asarray(theta, dtype=float)
    a = np.asarray(alpha, dtype=float)
    n_m = np.stack(np.broadcast_arrays(-np.sin(th), np.cos(th)), axis=-1)
    n_n = np.stack(np.broadcast_arrays(np.sin(th + a), -np.cos(th + a)), axis=-1)
    return n_m, n_n


def _tangent(n: FloatArray) -> FloatArray:
    return np.stack([-n[..., 1], n[..., 0]], axis=-1)


def rest_lines(theta: ArrayLike, alpha: ArrayLike, finger_n: ArrayLike, finger_m: ArrayLike,
               mu_contact: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The lines u and v of Fig. 11: the range of x_G where the CoM may lie at rest.

    For each ϑ, the smallest and largest moment ``M × F_M + N × F_N`` over contact forces
    inside both friction cones with ``F_M + F_N = ŷ_G`` (see the module docstring). The
    part can rest at ϑ iff ``u <= ᴳT_x(ϑ) <= v``. Broadcasts; NaN where ŷ_G cannot be made
    from the two cones at all.

    Parameters
    ----------
    theta, alpha : array_like, shape (...)
        Orientation ϑ and vertex angle α, radians.
    finger_n, finger_m : array_like, shape (..., 2)
        Point fingers N and M in G (the contact points in stage 3).
    mu_contact : array_like, shape (...)
        Contact friction μ_c >= 0.

    Returns
    -------
    u, v : ndarray, shape (...)
        x_G of the lines u (left) and v (right).
    """
    mu = np.asarray(mu_contact, dtype=float)
    n_m, n_n = contact_normals(theta, alpha)
    shape = np.broadcast_shapes(n_m.shape[:-1], mu.shape, np.shape(finger_n)[:-1],
                                np.shape(finger_m)[:-1])
    n_m = np.broadcast_to(n_m, shape + (2,))
    n_n = np.broadcast_to(n_n, shape + (2,))
    pm = np.broadcast_to(np.asarray(finger_m, dtype=float), shape + (2,))
    pn = np.broadcast_to(np.asarray(finger_n, dtype=float), shape + (2,))
    mu = np.broadcast_to(mu, shape)[..., None]
    t_m, t_n = _tangent(n_m), _tangent(n_n)
    em = np.stack([n_m + mu * t_m, n_m - mu * t_m], axis=-2)  # (..., 2 edges, 2)
    en = np.stack([n_n + mu * t_n, n_n - mu * t_n], axis=-2)
    y = np.array([0.0, 1.0])
    lo = np.full(shape, np.inf)
    hi = np.full(shape, -np.inf)

    def consider(moment: FloatArray, ok: BoolArray) -> None:
        nonlocal lo, hi
        lo = np.where(ok, np.minimum(lo, moment), lo)
        hi = np.where(ok, np.maximum(hi, moment), hi)

    tol = 1e-12
    # Vertices with one edge of each cone: a e_M + b e_N = ŷ, a, b >= 0 (Cramer's rule).
    for i in range(2):
        for j in range(2):
            d1, d2 = em[..., i, :], en[..., j, :]
            det = cross2(d1, d2)
            with np.errstate(divide="ignore", invalid="ignore"):
                a = cross2(y, d2) / det
                b = cross2(d1, y) / det
                moment = a * cross2(pm, d1) + b * cross2(pn, d2)
            ok = (np.abs(det) > tol) & (a >= -tol) & (b >= -tol)
            consider(moment, ok)
    # Vertices with one force zero: ŷ inside the other cone (then F = ŷ at that finger).
    for p, e in ((pm, em), (pn, en)):
        e1, e2 = e[..., 0, :], e[..., 1, :]
        det = cross2(e1, e2)
        with np.errstate(divide="ignore", invalid="ignore"):
            a = cross2(y, e2) / det
            b = cross2(e1, y) / det
        ok = (np.abs(det) > tol) & (a >= -tol) & (b >= -tol)
        consider(cross2(p, np.broadcast_to(y, p.shape)), ok)
    empty = ~np.isfinite(lo)
    return np.where(empty, np.nan, lo), np.where(empty, np.nan, hi)


def rest_margin(theta: ArrayLike, alpha: ArrayLike, com: ArrayLike, finger_n: ArrayLike,
                finger_m: ArrayLike, mu_contact: ArrayLike) -> FloatArray:
    """How far inside the band between u and v the CoM lies: ``min(T_x − u, v − T_x)``.

    Non-negative exactly where the part can rest at ϑ (eq. 17, Fig. 11); NaN where no rest
    is possible at all. Shape (...).
    """
    u, v = rest_lines(theta, alpha, finger_n, finger_m, mu_contact)
    tx = com_path(theta, alpha, com, finger_n, finger_m)[..., 0]
    return np.asarray(np.minimum(tx - u, v - tx))


@dataclass(frozen=True)
class FrictionAmbiguity:
    """Where the part can come to rest in stage 3 with finger friction (eq. 17, Fig. 11).

    Attributes
    ----------
    status : AmbiguityStatus
    theta_f : float
        The frictionless final orientation ϑ_f (radians; NaN without a stable minimum).
    interval : tuple of float
        (ϑ_lo, ϑ_hi), the connected set of rest orientations that contains ϑ_f, radians.
        A part turning towards ϑ_f stops at the end it reaches first.
    width : float
        ϑ_hi − ϑ_lo (radians).
    rest_set : tuple of (float, float)
        Every interval of the domain where rest is possible (``interval`` among them).
    clipped : tuple of bool
        Whether ``interval`` ends at the low / high end of the domain (ϑ_l, ϑ_h) rather than
        where the CoM crosses u or v.
    domain : tuple of float
        (ϑ_l, ϑ_h), eqs. (14)–(15).
    mu_contact : float
    alpha, com_part, finger_n, finger_m, gamma : the corner and the tool (fingers after γ).
    stage3_status : Stage3Status
        The frictionless stage-3 status.
    """

    status: AmbiguityStatus
    theta_f: float
    interval: tuple[float, float]
    width: float
    rest_set: tuple[tuple[float, float], ...]
    clipped: tuple[bool, bool]
    domain: tuple[float, float]
    mu_contact: float
    alpha: float
    com_part: tuple[float, float]
    finger_n: tuple[float, float]
    finger_m: tuple[float, float]
    gamma: float
    stage3_status: Stage3Status
    schema_version: int = SCHEMA_VERSION

    def contains(self, theta: ArrayLike, tol: float = 0.0) -> FloatArray:
        """Whether ϑ lies in ``interval`` widened by ``tol`` on both sides (bool array)."""
        th = np.asarray(theta, dtype=float)
        lo, hi = self.interval
        return np.asarray((th >= lo - tol) & (th <= hi + tol))

    def lines(self, theta: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The lines u and v (x_G) at the orientations ``theta``."""
        return rest_lines(theta, self.alpha, self.finger_n, self.finger_m, self.mu_contact)

    def to_dict(self) -> dict[str, Any]:
        return to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> FrictionAmbiguity:
        return from_dict(cls, data)

    def plot(self, theta: float | None = None) -> Any:
        """Draw Fig. 11 for this result (needs the ``plot`` extra); returns the Figure."""
        return _display.plot(self, theta=theta)


def _components(ok: BoolArray) -> list[tuple[int, int]]:
    """Index ranges [i, j] of the runs of True in ``ok``."""
    edges = np.diff(np.concatenate([[False], ok, [False]]).astype(np.int8))
    starts = np.flatnonzero(edges == 1)
    stops = np.flatnonzero(edges == -1) - 1
    return [(int(i), int(j)) for i, j in zip(starts, stops, strict=True)]


def _refine_rest_ends(brackets: FloatArray, alpha: float, com: tuple[float, float],
                 finger_n: tuple[float, float], finger_m: tuple[float, float],
                 mu: float) -> FloatArray:
    """The last rest orientation of each bracket (ϑ_in, ϑ_out), shape (k, 2), where
    :func:`rest_margin` changes sign, to 1e-13 rad: all brackets at once.

    The Illinois variant of regula falsi (:func:`pushplan.roots.illinois`; the margin is
    smooth within a scan step) refines every bracket to 1e-13 rad and keeps its end with a
    margin >= 0. A bracket whose inner end has no positive margin, or whose outer end is not
    clearly outside, is its inner end.
    """
    if brackets.size == 0:
        return np.empty(0)
    unique, back = np.unique(brackets, axis=0, return_inverse=True)
    inside, outside = unique[:, 0].copy(), unique[:, 1].copy()
    k = len(inside)
    f = rest_margin(unique.T.ravel(), alpha, com, finger_n, finger_m, mu)
    f_in, f_out = f[:k], f[k:]
    live = (f_in > 0.0) & (f_out < 0.0)
    if live.any():

        def margin(x: FloatArray) -> FloatArray:
            return rest_margin(x, alpha, com, finger_n, finger_m, mu)

        r = illinois(margin, inside[live], outside[live], f_in[live], f_out[live], xtol=1e-13,
                     maxiter=100)
        inside[live] = np.where(r.f_root >= 0.0, r.root, r.other)
    return inside[back.ravel()]


def friction_ambiguity(corner: Corner, tool: Tool, mu_contact: float, *,
                       scan_step: float = SCAN_STEP) -> FrictionAmbiguity:
    """The interval of rest orientations with finger friction μ_c (eq. 17, Fig. 11).

    The rest condition u(ϑ) <= ᴳT_x(ϑ) <= v(ϑ) (:func:`rest_margin` >= 0) is scanned over
    the stage-3 domain (ϑ_l, ϑ_h) with the step ``scan_step``, and each end of each run of
    rest orientations is refined by the Illinois method on the margin.

    Parameters
    ----------
    corner : Corner
    tool : Tool
        Its rotation γ is applied; the finger radius is not (pass the corner offset by the
        radius, as for :func:`~pushplan.mechanics.stage3.analyze_stage3`).
    mu_contact : float
        Contact friction μ_c >= 0 between the fingers and the part.

    Returns
    -------
    FrictionAmbiguity

    Examples
    --------
    >>> r = friction_ambiguity(Corner(math.radians(90), (39.6, 30.2)),
    ...                        Tool((-28.5, -2.5), (29.4, -2.5), math.radians(14.8)), 0.3)
    >>> bool(r.interval[0] < r.theta_f < r.interval[1])
    True
    """
    mu = check_finite("mu_contact", mu_contact)
    if mu < 0:
        raise InputError("mu_contact", mu_contact, "a contact friction >= 0")
    s3 = analyze_stage3(corner, tool)
    n = s3.finger_n
    m = s3.finger_m
    a = corner.alpha
    t = corner.com
    base: dict[str, Any] = {"mu_contact": mu, "alpha": a, "com_part": t, "finger_n": n,
                            "finger_m": m, "gamma": tool.rotation,
                            "stage3_status": s3.status}
    lo_d, hi_d = (float(x) for x in orientation_domain(a, n, m))
    nan2 = (math.nan, math.nan)
    if not (math.isfinite(lo_d) and hi_d > lo_d):
        return FrictionAmbiguity(AmbiguityStatus.NO_FRICTIONLESS_REST, math.nan, nan2,
                                 math.nan, (), (False, False), (lo_d, hi_d), **base)

    count = max(int(math.ceil((hi_d - lo_d) / scan_step)), 8) + 1
    grid = np.linspace(lo_d, hi_d, count)
    g = rest_margin(grid, a, t, n, m, mu)
    ok = np.nan_to_num(g, nan=-1.0) >= 0.0
    theta_f = s3.theta_f if s3.status is Stage3Status.STABLE else math.nan

    # Every end to refine is a bracket (a rest orientation, one outside) of the scan: the
    # ends of each run of rest orientations, and the first orientation on each side of ϑ_f
    # where rest stops being possible (ϑ_f itself admits rest: the frictionless forces lie
    # inside the cones). All brackets are refined at once.
    brackets: list[tuple[float, float]] = []

    def bracket(x_in: float, x_out: float) -> int:
        brackets.append((x_in, x_out))
        return len(brackets) - 1

    runs = [((None if i == 0 else bracket(float(grid[i]), float(grid[i - 1]))),
             (None if j == count - 1 else bracket(float(grid[j]), float(grid[j + 1]))))
            for i, j in _components(ok)]

    def end(step: int) -> int | None | bool:
        # Walk the grid away from ϑ_f until rest stops being possible (no loop): the bracket
        # of that end, or True where rest holds up to the end of the domain.
        side = grid < theta_f if step < 0 else grid > theta_f
        beyond = grid[side][::-1] if step < 0 else grid[side]
        bad = np.flatnonzero(~(ok[side][::-1] if step < 0 else ok[side]))
        if bad.size == 0:
            return True
        k = int(bad[0])
        return bracket(theta_f if k == 0 else float(beyond[k - 1]), float(beyond[k]))

    ends = (end(-1), end(+1)) if math.isfinite(theta_f) and mu > 0.0 else (None, None)
    refined = _refine_rest_ends(np.array(brackets).reshape(-1, 2), a, t, n, m, mu)
    rest = [(lo_d if i is None else float(refined[i]), hi_d if j is None else float(refined[j]))
            for i, j in runs]
    if not math.isfinite(theta_f):
        return FrictionAmbiguity(AmbiguityStatus.NO_FRICTIONLESS_REST, math.nan, nan2,
                                 math.nan, tuple(rest), (False, False), (lo_d, hi_d), **base)

    def at(e: int | None | bool, limit: float) -> tuple[float, bool]:
        if e is None:  # μ_c = 0: rest only at ϑ_f
            return theta_f, False
        if e is True:
            return limit, True
        return float(refined[e]), False

    (lo_i, clip_lo), (hi_i, clip_hi) = at(ends[0], lo_d), at(ends[1], hi_d)
    rest = [r for r in rest if r[1] < lo_i or r[0] > hi_i] + [(lo_i, hi_i)]
    rest.sort()
    return FrictionAmbiguity(AmbiguityStatus.OK, theta_f, (lo_i, hi_i), hi_i - lo_i,
                             tuple(rest), (clip_lo, clip_hi), (lo_d, hi_d), **base)
