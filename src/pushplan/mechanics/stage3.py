"""Stage 3: the part held by both fingers (Balorda & Bajd 1994, §II-A, eqs. 10–15).

With both fingers on the two facets of the corner, the part has one degree of freedom, its
orientation ϑ (the angle from x_G to x_P). The vertex C(ϑ) follows from eqs. (10)–(11),
the CoM path ᴳT(ϑ) from eq. (12), its height ᴳT_y(ϑ) from eq. (13), and the part comes to
rest at the minimum ϑ_f of ᴳT_y over the domain (ϑ_l, ϑ_h) of eqs. (14)–(15).

Closed form (derived in ``docs/theory.md``): with D = M − N,

    ᴳT_y(ϑ) = a1 sin ϑ + b1 cos ϑ + a2 sin 2ϑ + b2 cos 2ϑ + c,
    a1 = η_T,  b1 = ξ_T,
    a2 = (D_y cos α − D_x sin α) / (2 sin α),
    b2 = (D_y sin α + D_x cos α) / (2 sin α),
    c  = (D_y sin α − D_x cos α) / (2 sin α) + N_y,

so dT_y/dϑ = Re(A1 z + A2 z²) with z = e^{iϑ}, A1 = a1 + i b1, A2 = 2(a2 + i b2), and its
zeros are the unit-circle roots of the quartic A2 z⁴ + A1 z³ + conj(A1) z + conj(A2) = 0.
|A2| = |D| / sin α, so the quartic never loses its degree while M ≠ N. The quartic's roots
(:func:`real_quartic_roots`, :func:`stationary_orientations`) are worked out in
:mod:`pushplan.mechanics.quartic`; this module holds the kinematics, the domain, the
final orientation ϑ_f among the roots and the stage-3 result.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _display
from .._serialize import SCHEMA_VERSION, from_dict, to_dict
from ..corner import Corner
from ..geometry import FloatArray, rotate, unit
from ..tool import Tool
from .quartic import (
    _cos_sin_from_u,
    _half_angle_roots,
    _polish,
    _values_on_roots,
    real_quartic_roots,
    stationary_orientations,
)

__all__ = [
    "Stage3Status",
    "DomainEnd",
    "Stage3Result",
    "vertex_position",
    "com_path",
    "com_height",
    "orientation_domain",
    "trig_coefficients",
    "real_quartic_roots",
    "stationary_orientations",
    "final_orientation",
    "analyze_stage3",
    "analyze_stage3_many",
    "stable_final_orientations",
    "push_direction",
]

#: Domains narrower than this (radians) count as empty.
EMPTY_DOMAIN_WIDTH = 1e-9
#: A stationary point closer than this (radians) to a domain end is not interior.
INTERIOR_TOLERANCE = 1e-9


class Stage3Status(enum.StrEnum):
    """Outcome of stage 3."""

    #: A stable interior minimum of ᴳT_y: the part comes to rest at ϑ_f.
    STABLE = "stable"
    #: No interior minimum (Fig. 9): the part rotates to an end of the domain and falls out.
    NO_MINIMUM = "no-minimum"
    #: The domain (ϑ_l, ϑ_h) of eqs. (14)–(15) is empty: no two-finger contact exists.
    EMPTY_DOMAIN = "empty-domain"
    #: M = N (single-point push), M not to the right of N, or parallel contact normals.
    DEGENERATE_TOOL = "degenerate-tool"


class DomainEnd(enum.StrEnum):
    """An end of the stage-3 domain."""

    LOW = "low"  #: ϑ_l
    HIGH = "high"  #: ϑ_h


def _split(finger_n: ArrayLike, finger_m: ArrayLike) -> tuple[FloatArray, FloatArray]:
    n = np.asarray(finger_n, dtype=float)
    d = np.asarray(finger_m, dtype=float) - n
    return n, d


def vertex_position(theta: ArrayLike, alpha: ArrayLike, finger_n: ArrayLike,
                    finger_m: ArrayLike) -> FloatArray:
    """The vertex C(ϑ) in G while both fingers touch the facets, eqs. (10)–(11).

    Parameters
    ----------
    theta, alpha : array_like, shape (...)
        Part orientation ϑ and vertex angle α, radians.
    finger_n, finger_m : array_like, shape (..., 2)
        Fingers N and M in G.

    Returns
    -------
    ndarray, shape (..., 2)
    """
    th = np.asarray(theta, dtype=float)
    a = np.asarray(alpha, dtype=float)
    n, d = _split(finger_n, finger_m)
    k = (d[..., 1] * np.cos(th) - d[..., 0] * np.sin(th)) / np.sin(a)
    return np.asarray(k[..., None] * unit(th + a) + n)


def com_path(theta: ArrayLike, alpha: ArrayLike, com: ArrayLike, finger_n: ArrayLike,
             finger_m: ArrayLike) -> FloatArray:
    """The CoM ᴳT(ϑ) in G, eq. (12): ``Trans(C(ϑ)) Rot(k, ϑ) ᴾT``, shape (..., 2)."""
    c = vertex_position(theta, alpha, finger_n, finger_m)
    return np.asarray(c + rotate(com, theta))


def com_height(theta: ArrayLike, alpha: ArrayLike, com: ArrayLike, finger_n: ArrayLike,
               finger_m: ArrayLike) -> FloatArray:
    """ᴳT_y(ϑ), eq. (13): ``η_T sin ϑ + ξ_T cos ϑ + C_y(ϑ)``, shape (...)."""
    th = np.asarray(theta, dtype=float)
    t = np.asarray(com, dtype=float)
    cy = vertex_position(th, alpha, finger_n, finger_m)[..., 1]
    return np.asarray(t[..., 0] * np.sin(th) + t[..., 1] * np.cos(th) + cy)


def orientation_domain(alpha: ArrayLike, finger_n: ArrayLike, finger_m: ArrayLike,
                       ) -> tuple[FloatArray, FloatArray]:
    """The stage-3 domain (ϑ_l, ϑ_h), eqs. (14)–(15).

    ``arctan((M_y − N_y)/(M_x − N_x))`` is taken for M to the right of N (M_x > N_x);
    elsewhere both ends are NaN. Where ϑ_l >= ϑ_h the domain is empty.

    Returns
    -------
    lo, hi : ndarray, shape (...)
    """
    a = np.asarray(alpha, dtype=float)
    _, d = _split(finger_n, finger_m)
    with np.errstate(divide="ignore", invalid="ignore"):
        beta = np.where(d[..., 0] > 0, np.arctan(d[..., 1] / d[..., 0]), np.nan)
    lo = np.maximum(np.maximum(beta, np.pi / 2 - a), 0.0)
    hi = np.minimum(np.minimum(np.pi - a + beta, np.pi - a), np.pi / 2)
    return np.asarray(lo), np.asarray(hi)


def trig_coefficients(alpha: ArrayLike, com: ArrayLike, finger_n: ArrayLike,
                      finger_m: ArrayLike) -> FloatArray:
    """Coefficients ``(a1, b1, a2, b2, c)`` of ᴳT_y as a trigonometric polynomial.

    ᴳT_y(ϑ) = a1 sin ϑ + b1 cos ϑ + a2 sin 2ϑ + b2 cos 2ϑ + c (eq. 13 expanded; see the
    module docstring). Returns shape (..., 5).
    """
    a = np.asarray(alpha, dtype=float)
    t = np.asarray(com, dtype=float)
    n, d = _split(finger_n, finger_m)
    dx, dy = d[..., 0], d[..., 1]
    sa, ca = np.sin(a), np.cos(a)
    a2 = (dy * ca - dx * sa) / (2 * sa)
    b2 = (dy * sa + dx * ca) / (2 * sa)
    c = (dy * sa - dx * ca) / (2 * sa) + n[..., 1]
    a1 = np.broadcast_to(t[..., 0], a2.shape)
    b1 = np.broadcast_to(t[..., 1], a2.shape)
    return np.stack(np.broadcast_arrays(a1, b1, a2, b2, c), axis=-1)


def _derivatives(theta: FloatArray, k: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """ᴳT_y and its first two derivatives from the coefficients ``k`` (..., 5)."""
    a1, b1, a2, b2, c = (k[..., i] for i in range(5))
    s1, c1 = np.sin(theta), np.cos(theta)
    s2, c2 = np.sin(2 * theta), np.cos(2 * theta)
    f = a1 * s1 + b1 * c1 + a2 * s2 + b2 * c2 + c
    f1 = a1 * c1 - b1 * s1 + 2 * a2 * c2 - 2 * b2 * s2
    f2 = -a1 * s1 - b1 * c1 - 4 * a2 * s2 - 4 * b2 * c2
    return f, f1, f2


#: Cases per vectorised block: small enough for the temporaries to stay in cache (large
#: numpy temporaries are fresh memory, page-faulted on every operation).
_BLOCK = 16384


def _final_orientation_details(alpha: ArrayLike, com: ArrayLike, finger_n: ArrayLike,
                               finger_m: ArrayLike) -> dict[str, FloatArray]:
    """ϑ_f and the domain-end heights for every case, without a Python loop per case.

    Broadcasts the inputs, then works through blocks of ``_BLOCK`` cases.
    """
    a = np.asarray(alpha, dtype=float)
    t = np.asarray(com, dtype=float)
    n = np.asarray(finger_n, dtype=float)
    m = np.asarray(finger_m, dtype=float)
    shape = np.broadcast_shapes(a.shape, t.shape[:-1], n.shape[:-1], m.shape[:-1])
    size = math.prod(shape)
    if size <= _BLOCK:
        return _details_block(a, t, n, m)
    a = np.broadcast_to(a, shape).reshape(-1)
    t = np.broadcast_to(t, shape + (2,)).reshape(-1, 2)
    n = np.broadcast_to(n, shape + (2,)).reshape(-1, 2)
    m = np.broadcast_to(m, shape + (2,)).reshape(-1, 2)
    parts = [_details_block(a[i:i + _BLOCK], t[i:i + _BLOCK], n[i:i + _BLOCK], m[i:i + _BLOCK])
             for i in range(0, size, _BLOCK)]
    out = {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}
    return {key: (v.reshape(shape + v.shape[1:]) if v.ndim else v) for key, v in out.items()}


def _details_block(a: FloatArray, com: FloatArray, finger_n: FloatArray, finger_m: FloatArray,
                   ) -> dict[str, FloatArray]:
    """:func:`_final_orientation_details` for one block of cases.

    Only the roots that fall inside their case's domain (compared as u = tan((ϑ − ϑ_c)/2),
    which is monotonic on the domain) are polished and evaluated.
    """
    k = trig_coefficients(a, com, finger_n, finger_m)
    lo, hi = orientation_domain(a, finger_n, finger_m)
    shape = k.shape[:-1]
    # Column-major, so that each coefficient k[:, i] is contiguous for the vector maths.
    kf = np.asfortranarray(k.reshape(-1, 5))
    lof, hif = lo.reshape(-1), hi.reshape(-1)
    u, centre = _half_angle_roots(kf)
    with np.errstate(invalid="ignore"):
        # u is increasing in ϑ on (centre − π, centre + π), which holds the domain.
        u_lo = np.tan((lof - centre) / 2)[:, None]
        u_hi = np.tan((hif - centre) / 2)[:, None]
        inside = (u > u_lo - 1e-9) & (u < u_hi + 1e-9)
    case, which = np.nonzero(inside)
    kc = np.asfortranarray(kf[case])
    c, s = _cos_sin_from_u(u[case, which], centre[case])
    c, s = _polish(kc, c, s, per_root=False)
    f, _, f2 = _values_on_roots(kc, c, s, per_root=False)
    theta = np.arctan2(s, c)
    with np.errstate(invalid="ignore"):
        ok = ((theta > lof[case] + INTERIOR_TOLERANCE) & (theta < hif[case] - INTERIOR_TOLERANCE)
              & (f2 > 0))
    f_min = np.full(lof.shape, np.inf)
    np.minimum.at(f_min, case[ok], f[ok])
    theta_f = np.full(lof.shape, np.nan)
    winner = ok & (f == f_min[case])
    theta_f[case[winner]] = theta[winner]
    f_lo = _derivatives(lof, kf)[0]
    f_hi = _derivatives(hif, kf)[0]
    # An interior minimum must lie below both ends (ᴳT_y has at most one minimum there).
    with np.errstate(invalid="ignore"):
        has = np.isfinite(f_min) & (f_min < np.minimum(f_lo, f_hi))
    theta_f = np.where(has, theta_f, np.nan)
    f_min = np.where(has, f_min, np.nan)
    return {"theta_f": theta_f.reshape(shape), "lo": lo, "hi": hi,
            "f_lo": f_lo.reshape(shape), "f_hi": f_hi.reshape(shape),
            "f_min": f_min.reshape(shape), "coefficients": k}


def final_orientation(alpha: ArrayLike, com: ArrayLike, finger_n: ArrayLike,
                      finger_m: ArrayLike) -> FloatArray:
    """The final orientation ϑ_f, the minimum of ᴳT_y over (ϑ_l, ϑ_h), in closed form.

    Broadcasts like a numpy ufunc, with no Python loop per case (eqs. 13–15).

    Parameters
    ----------
    alpha : array_like, shape (...)
        Vertex angle α, radians.
    com : array_like, shape (..., 2)
        Centre of mass (η_T, ξ_T) in the part frame P.
    finger_n, finger_m : array_like, shape (..., 2)
        Fingers N and M in G (after any tool rotation).

    Returns
    -------
    ndarray, shape (...)
        ϑ_f in radians; NaN where there is no stable interior minimum.

    Examples
    --------
    >>> th = final_orientation(np.radians(90), [39.6, 30.2], [-28.5, -2.5], [29.4, -2.5])
    >>> round(float(np.degrees(th)), 2)
    39.24
    """
    return _final_orientation_details(alpha, com, finger_n, finger_m)["theta_f"]


def push_direction(theta_f: ArrayLike, target: ArrayLike = 0.0) -> FloatArray:
    """The push direction ψ = ω − ϑ_f + π/2 for a desired final orientation ω (§III).

    ψ is the world angle of y_G; the part then rests with x_P at the world angle ω.
    """
    return np.asarray(np.asarray(target, dtype=float) - np.asarray(theta_f, dtype=float)
                      + np.pi / 2)


@dataclass(frozen=True)
class Stage3Result:
    """The outcome of stage 3 for one corner and one tool (eqs. 10–16).

    Attributes
    ----------
    status : Stage3Status
    theta_f : float
        Final orientation ϑ_f (radians); NaN unless ``status`` is STABLE.
    domain : tuple of float
        (ϑ_l, ϑ_h), eqs. (14)–(15); NaN for a degenerate tool.
    vertex, com : tuple of float
        Vertex C and CoM ᴳT in G at rest (NaN unless STABLE).
    depth : float
        Stability margin: how much ᴳT_y rises from ϑ_f to the lower of its two domain ends.
    symmetry : float
        The symmetry measure d = |ᴳT_y(ϑ_h) − ᴳT_y(ϑ_l)|, eq. (16).
    falls_at : DomainEnd or None
        For NO_MINIMUM, the end the part rotates to (the lower end of ᴳT_y).
    alpha, com_part : the corner; finger_n, finger_m : the fingers in G after γ; gamma : γ.
    method : str
        ``"closed"`` (the quartic) or ``"brent"`` (Brent's method, as in the paper).
    """

    status: Stage3Status
    theta_f: float
    domain: tuple[float, float]
    vertex: tuple[float, float]
    com: tuple[float, float]
    depth: float
    symmetry: float
    falls_at: DomainEnd | None
    alpha: float
    com_part: tuple[float, float]
    finger_n: tuple[float, float]
    finger_m: tuple[float, float]
    gamma: float
    method: str = "closed"
    schema_version: int = SCHEMA_VERSION

    @property
    def stable(self) -> bool:
        return self.status is Stage3Status.STABLE

    def to_dict(self) -> dict[str, Any]:
        return to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Stage3Result:
        return from_dict(cls, data)

    def plot(self, ax: Any = None) -> Any:
        """Draw Fig. 8 for this result (needs the ``plot`` extra); returns the Axes."""
        return _display.plot(self, ax=ax)

    def _repr_png_(self) -> bytes | None:
        """Fig. 8 (a) and (b) for Jupyter (None without the ``plot`` extra)."""
        return _display.repr_png(self)


def _brent_minimum(k: FloatArray, lo: float, hi: float) -> float:
    from scipy.optimize import minimize_scalar

    def f(x: float) -> float:
        return float(_derivatives(np.asarray(x), k)[0])

    res = minimize_scalar(f, bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-12, "maxiter": 500})
    x = float(res.x)
    # The bounded variant stops at a relative tolerance of about 1.5e-8; where the minimum
    # is bracketed inside the domain, polish it with the unbounded Brent iteration.
    h = 1e-4
    if lo < x - h and x + h < hi and f(x - h) > f(x) < f(x + h):
        ref = minimize_scalar(f, bracket=(x - h, x, x + h), method="brent",
                              options={"xtol": 1e-14, "maxiter": 500})
        if lo < float(ref.x) < hi:
            x = float(ref.x)
    return x


def analyze_stage3(corner: Corner, tool: Tool, *, method: str = "closed") -> Stage3Result:
    """Stage 3 for one corner and tool: ϑ_f, its status, the rest pose and margins.

    Parameters
    ----------
    corner : Corner
    tool : Tool
        Its rotation γ is applied; the finger radius is not (see the part model).
    method : {"closed", "brent"}
        ``"closed"``: the stationary points from the quartic; ``"brent"``: Brent's
        minimisation of eq. (13) over the domain, as in the paper (§II-A).

    Returns
    -------
    Stage3Result

    Examples
    --------
    >>> r = analyze_stage3(Corner(math.radians(90), (39.6, 30.2)),
    ...                    Tool((-28.5, -2.5), (29.4, -2.5)))
    >>> r.status.value, round(math.degrees(r.theta_f), 2)
    ('stable', 39.24)
    """
    if method not in ("closed", "brent"):
        raise ValueError(f"method: expected 'closed' or 'brent', got {method!r}")
    return analyze_stage3_many([corner], [tool], method=method)[0]


def analyze_stage3_many(corners: Sequence[Corner], tools: Sequence[Tool], *,
                        method: str = "closed") -> list[Stage3Result]:
    """:func:`analyze_stage3` for each pair ``(corners[i], tools[i])``, the closed form of
    all of them in one vectorised evaluation (the planner's tool-rotation search)."""
    if len(corners) != len(tools):
        raise ValueError("corners and tools: expected sequences of the same length")
    if not corners:
        return []
    ns = np.array([tool.n for tool in tools])
    ms = np.array([tool.m for tool in tools])
    alphas = np.array([c.alpha for c in corners])
    coms = np.array([c.com for c in corners], dtype=float)
    d = ms - ns
    ok = ~((np.hypot(d[:, 0], d[:, 1]) <= 1e-12 * np.maximum(1.0, np.hypot(*coms.T)))
           | (d[:, 0] <= 0) | (np.sin(alphas) < 1e-9))
    det = _final_orientation_details(alphas[ok], coms[ok], ns[ok], ms[ok]) if ok.any() else {}
    row = np.cumsum(ok) - 1
    return [_stage3_result(corner, tool, ns[i], ms[i],
                           {k: v[row[i]] for k, v in det.items()} if ok[i] else None, method)
            for i, (corner, tool) in enumerate(zip(corners, tools, strict=True))]


def stable_final_orientations(corner: Corner, finger_n: ArrayLike, finger_m: ArrayLike,
                              ) -> FloatArray:
    """ϑ_f of ``corner`` for many tools at once, NaN where :func:`analyze_stage3` would not
    call the rest stable (a degenerate tool, an empty domain or no interior minimum):
    :func:`analyze_stage3_many`'s verdicts without building a result per tool (eqs. 13–15).

    ``finger_n``, ``finger_m`` have shape (K, 2): the fingers in G after each rotation.
    """
    ns = np.atleast_2d(np.asarray(finger_n, dtype=float))
    ms = np.atleast_2d(np.asarray(finger_m, dtype=float))
    com = np.asarray(corner.com, dtype=float)
    d = ms - ns
    ok = ~((np.hypot(d[:, 0], d[:, 1]) <= 1e-12 * max(1.0, float(np.hypot(*com))))
           | (d[:, 0] <= 0) | (math.sin(corner.alpha) < 1e-9))
    out = np.full(len(ns), math.nan)
    if ok.any():
        det = _final_orientation_details(corner.alpha, com, ns[ok], ms[ok])
        wide = np.asarray(det["hi"] - det["lo"]) > EMPTY_DOMAIN_WIDTH
        out[ok] = np.where(wide, det["theta_f"], math.nan)
    return out


def _stage3_result(corner: Corner, tool: Tool, n: FloatArray, m: FloatArray,
                   det: dict[str, FloatArray] | None, method: str) -> Stage3Result:
    """The Stage3Result of one case from its closed-form details (eqs. 13–15); ``det`` is
    None for a degenerate tool (fingers together or in the wrong order, or α = 0 or π)."""
    a = corner.alpha
    t = np.asarray(corner.com)
    nan2 = (math.nan, math.nan)
    base: dict[str, Any] = {
        "alpha": a, "com_part": corner.com, "finger_n": (float(n[0]), float(n[1])),
        "finger_m": (float(m[0]), float(m[1])), "gamma": tool.rotation, "method": method,
    }
    if det is None:
        return Stage3Result(Stage3Status.DEGENERATE_TOOL, math.nan, nan2, nan2, nan2, math.nan,
                            math.nan, None, **base)
    lo, hi = float(det["lo"]), float(det["hi"])
    if not hi - lo > EMPTY_DOMAIN_WIDTH:
        return Stage3Result(Stage3Status.EMPTY_DOMAIN, math.nan, (lo, hi), nan2, nan2, math.nan,
                            math.nan, None, **base)
    f_lo, f_hi = float(det["f_lo"]), float(det["f_hi"])
    k = det["coefficients"]
    symmetry = abs(f_hi - f_lo)
    if method == "closed":
        theta_f = float(det["theta_f"])
        interior = math.isfinite(theta_f)
    else:
        x = _brent_minimum(k, lo, hi)
        fx = float(_derivatives(np.asarray(x), k)[0])
        interior = (x - lo > 1e-7 and hi - x > 1e-7 and fx < min(f_lo, f_hi))
        theta_f = x if interior else math.nan
    if not interior:
        end = DomainEnd.LOW if f_lo <= f_hi else DomainEnd.HIGH
        return Stage3Result(Stage3Status.NO_MINIMUM, math.nan, (lo, hi), nan2, nan2, 0.0,
                            symmetry, end, **base)
    vtx = vertex_position(theta_f, a, n, m)
    com = com_path(theta_f, a, t, n, m)
    f_min = float(_derivatives(np.asarray(theta_f), k)[0])
    return Stage3Result(
        Stage3Status.STABLE, theta_f, (lo, hi), (float(vtx[0]), float(vtx[1])),
        (float(com[0]), float(com[1])), min(f_lo, f_hi) - f_min, symmetry, None, **base,
    )
