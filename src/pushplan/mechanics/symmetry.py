"""The symmetry measure d and the best tool rotation γ (Balorda & Bajd 1994, §II-B, eq. 16).

d = |ᴳT_y(ϑ_h) − ᴳT_y(ϑ_l)| measures how unequally the part resists a perturbation towards
either end of the stage-3 domain (Fig. 9). Turning the tool by γ about the origin of G keeps
the finger distance and trades the tool's width M_x − N_x for its height M_y − N_y (Fig. 10);
the best γ makes d = 0 (eq. 16).

Rotations whose domain has collapsed give d → 0 trivially (both ends of a vanishing domain
have the same height) and are not answers: the search keeps only rotations whose domain is
at least ``min_domain`` wide.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._serialize import SCHEMA_VERSION, from_dict, to_dict
from ..corner import Corner
from ..geometry import FloatArray, rotate
from ..roots import illinois
from ..tool import Tool
from .stage3 import (
    Stage3Result,
    Stage3Status,
    _final_orientation_details,
    analyze_stage3,
    analyze_stage3_many,
    com_height,
    final_orientation,
    orientation_domain,
)

__all__ = [
    "RotationStatus",
    "ToolRotationResult",
    "signed_symmetry",
    "stability_margin",
    "best_tool_rotation",
    "best_tool_rotations",
]

#: Default smallest domain width (radians) a candidate rotation must keep.
MIN_DOMAIN = math.radians(5.0)


class RotationStatus(enum.StrEnum):
    """How the γ search ended."""

    #: A rotation with d = 0 and a stable interior minimum was found.
    BALANCED = "balanced"
    #: No rotation gives d = 0 with a stable minimum; the γ with the smallest d is given.
    UNBALANCED = "unbalanced"
    #: The rotation with the largest stability margin (``criterion="margin"``).
    MAX_MARGIN = "max-margin"
    #: No rotation keeps a domain of the required width.
    NONE = "none"


def signed_symmetry(gamma: ArrayLike, alpha: ArrayLike, com: ArrayLike, finger_n: ArrayLike,
                    finger_m: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """ᴳT_y(ϑ_h) − ᴳT_y(ϑ_l) (eq. 16 before the absolute value) and the domain width.

    Parameters
    ----------
    gamma : array_like, shape (k,)
        Tool rotations (radians), applied to both fingers about the origin of G.
    alpha, com : the corner(s); they broadcast against ``gamma`` (shapes (...), (..., 2)).
    finger_n, finger_m : array_like, shape (2,)
        The fingers at γ = 0.

    Returns
    -------
    signed_d, width : ndarray, shape (k,)
    """
    g = np.asarray(gamma, dtype=float)
    n = rotate(np.broadcast_to(np.asarray(finger_n, dtype=float), g.shape + (2,)), g)
    m = rotate(np.broadcast_to(np.asarray(finger_m, dtype=float), g.shape + (2,)), g)
    lo, hi = orientation_domain(alpha, n, m)
    t = np.asarray(com, dtype=float)
    f_hi = com_height(hi, alpha, t, n, m)
    f_lo = com_height(lo, alpha, t, n, m)
    return np.asarray(f_hi - f_lo), np.asarray(hi - lo)


def stability_margin(gamma: ArrayLike, alpha: float, com: ArrayLike, finger_n: ArrayLike,
                     finger_m: ArrayLike) -> FloatArray:
    """The stability margin min(ᴳT_y(ϑ_l), ᴳT_y(ϑ_h)) − ᴳT_y(ϑ_f) for each rotation γ.

    The height of the lower of the two barriers the part must climb to leave its rest
    orientation (§II-B: "the largest resistance to perturbations"); NaN where there is no
    stable interior minimum. Arguments as in :func:`signed_symmetry`; shape (k,).
    """
    g = np.asarray(gamma, dtype=float)
    n = rotate(np.broadcast_to(np.asarray(finger_n, dtype=float), g.shape + (2,)), g)
    m = rotate(np.broadcast_to(np.asarray(finger_m, dtype=float), g.shape + (2,)), g)
    det = _final_orientation_details(alpha, np.asarray(com, dtype=float), n, m)
    return np.asarray(np.minimum(det["f_lo"], det["f_hi"]) - det["f_min"])


@dataclass(frozen=True)
class ToolRotationResult:
    """The best tool rotation γ for a fixed finger distance (eq. 16).

    Attributes
    ----------
    status : RotationStatus
    gamma : float
        The chosen γ (radians, counter-clockwise positive).
    symmetry : float
        d at that γ.
    theta_f : float
        ϑ_f at that γ (NaN if there is no stable minimum).
    stage3 : Stage3Result
        The full stage-3 result at that γ.
    candidates : tuple of float
        Every γ in the search range with d = 0 and a domain at least ``min_domain`` wide.
    min_domain : float
        The smallest accepted domain width (radians).
    criterion : str
        ``"symmetry"`` (eq. 16, d = 0) or ``"margin"`` (the largest stability margin).
    """

    status: RotationStatus
    gamma: float
    symmetry: float
    theta_f: float
    stage3: Stage3Result
    candidates: tuple[float, ...]
    min_domain: float
    criterion: str = "symmetry"
    schema_version: int = SCHEMA_VERSION

    def to_dict(self) -> dict[str, Any]:
        return to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> ToolRotationResult:
        return from_dict(cls, data)


def best_tool_rotation(corner: Corner, tool: Tool, *, min_domain: float = MIN_DOMAIN,
                       gamma_range: tuple[float, float] = (-math.pi / 2, math.pi / 2),
                       samples: int = 1801, criterion: str = "symmetry") -> ToolRotationResult:
    """The tool rotation γ that minimises d (eq. 16) at the tool's finger distance.

    With ``criterion="margin"`` it instead maximises the stability margin (the lower of the
    two barriers, :func:`stability_margin`), the quantity eq. (16) stands for in §II-B; the
    two coincide where both barriers vary smoothly with γ (Table I, α = 60° and 90°) and
    differ where a domain end switches rows of eqs. (14)–(15) (see ``docs/table1.md``).

    The signed d(γ) is sampled on ``samples`` rotations in ``gamma_range``; every sign
    change inside a run of rotations with a domain at least ``min_domain`` wide is refined by
    a bracketing root finder (:func:`best_tool_rotations`). Among the roots with a stable
    ϑ_f, the one with the deepest minimum (the largest stability margin) wins; if there is
    none, the sampled rotation with the smallest d and a stable ϑ_f is returned with the
    status UNBALANCED.

    Parameters
    ----------
    corner : Corner
    tool : Tool
        Its fingers at γ = 0 (``tool.rotation`` is ignored and replaced).

    Returns
    -------
    ToolRotationResult

    Examples
    --------
    >>> r = best_tool_rotation(Corner(math.radians(90), (39.6, 30.2)),
    ...                        Tool((-28.5, -2.5), (29.4, -2.5)))
    >>> r.status.value, round(math.degrees(r.gamma), 1)  # Table I, row 5: 14.8
    ('balanced', 15.3)
    """
    if criterion not in ("symmetry", "margin"):
        raise ValueError(f"criterion: expected 'symmetry' or 'margin', got {criterion!r}")
    base = tool.with_rotation(0.0)
    if criterion == "margin":
        g = np.linspace(gamma_range[0], gamma_range[1], samples)
        sd, width = signed_symmetry(g, corner.alpha, corner.com, base.n, base.m)
        valid = np.isfinite(sd) & (width >= min_domain)
        return _max_margin(corner, base, g, valid, min_domain)

    return best_tool_rotations([corner], base, min_domain=min_domain,
                               gamma_range=gamma_range, samples=samples)[0]


def _max_margin(corner: Corner, base: Tool, g: FloatArray, valid: NDArray[np.bool_],
                min_domain: float) -> ToolRotationResult:
    """The γ with the largest stability margin: grid argmax, then a bounded Brent polish."""
    from scipy.optimize import minimize_scalar

    n0, m0 = base.n, base.m
    margin = stability_margin(g, corner.alpha, corner.com, n0, m0)
    ok = valid & np.isfinite(margin)
    if not np.any(ok):
        zero = analyze_stage3(corner, base)
        return ToolRotationResult(RotationStatus.NONE, math.nan, math.nan, math.nan, zero, (),
                                  min_domain, "margin")
    i = int(np.argmax(np.where(ok, margin, -np.inf)))
    lo, hi = g[max(i - 1, 0)], g[min(i + 1, g.size - 1)]

    def neg(x: float) -> float:
        v = float(stability_margin(np.array([x]), corner.alpha, corner.com, n0, m0)[0])
        return -v if math.isfinite(v) else math.inf

    gamma = float(g[i])
    if hi > lo:
        res = minimize_scalar(neg, bounds=(lo, hi), method="bounded",
                              options={"xatol": 1e-10})
        if -float(res.fun) >= float(margin[i]):
            gamma = float(res.x)
    s = analyze_stage3(corner, base.with_rotation(gamma))
    return ToolRotationResult(RotationStatus.MAX_MARGIN, gamma, s.symmetry, s.theta_f, s, (),
                              min_domain, "margin")


def best_tool_rotations(corners: Sequence[Corner], tool: Tool, *,
                        min_domain: float = MIN_DOMAIN,
                        gamma_range: tuple[float, float] = (-math.pi / 2, math.pi / 2),
                        samples: int = 1801) -> list[ToolRotationResult]:
    """The best tool rotation γ (eq. 16) for several corners at once.

    Samples the signed d(γ) on ``samples`` rotations in ``gamma_range``, refines every sign
    change inside a run of domains at least ``min_domain`` wide by a vectorised Illinois
    (regula falsi) iteration, keeps the stable root with the deepest minimum, else the
    stable sample with the smallest d (status UNBALANCED). Vectorised over the corners, and
    numpy only (planning needs no scipy import).

    Returns
    -------
    list of ToolRotationResult
    """
    if not corners:
        return []
    base = tool.with_rotation(0.0)
    n0, m0 = base.n, base.m
    alpha = np.array([c.alpha for c in corners])
    com = np.array([c.com for c in corners])
    g = np.linspace(gamma_range[0], gamma_range[1], samples)
    sd, width = signed_symmetry(g[None, :], alpha[:, None], com[:, None, :], n0, m0)
    valid = np.isfinite(sd) & (width >= min_domain)
    pair = valid[:, :-1] & valid[:, 1:] & (sd[:, :-1] * sd[:, 1:] <= 0)
    ci, gi = np.nonzero(pair)
    a = g[gi].copy()
    b = g[gi + 1].copy()
    fa = sd[ci, gi].copy()
    fb = sd[ci, gi + 1].copy()
    exact = fa == 0
    roots = np.where(exact, a, np.nan)
    keep = ~exact & (fb != 0)
    if np.any(keep):
        ci_k = ci[keep]

        def d_of(x: FloatArray) -> FloatArray:
            return signed_symmetry(x, alpha[ci_k], com[ci_k], n0, m0)[0]

        roots[keep] = illinois(d_of, a[keep], b[keep], fa[keep], fb[keep], xtol=1e-14,
                               maxiter=60).root
    # Stage 3 at every root of every corner, in one vectorised evaluation.
    fin = np.isfinite(roots)
    rf, cf = [float(r) for r in roots[fin]], ci[fin]
    at_roots = analyze_stage3_many([corners[k] for k in cf], [base.with_rotation(r) for r in rf])
    out: list[ToolRotationResult] = []
    for k, corner in enumerate(corners):
        mine = np.flatnonzero(cf == k)
        rk = [rf[i] for i in mine]
        results = [(rf[i], at_roots[i]) for i in mine]
        stable = [(r, s) for r, s in results if s.status is Stage3Status.STABLE]
        if stable:
            gamma, res = max(stable, key=lambda rs: rs[1].depth)
            out.append(ToolRotationResult(RotationStatus.BALANCED, gamma, res.symmetry,
                                          res.theta_f, res, tuple(rk), min_domain))
            continue
        nk = rotate(np.broadcast_to(n0, g.shape + (2,)), g)
        mk = rotate(np.broadcast_to(m0, g.shape + (2,)), g)
        tf = final_orientation(corner.alpha, corner.com, nk, mk)
        ok = valid[k] & np.isfinite(tf)
        if not np.any(ok):
            zero = analyze_stage3(corner, base)
            out.append(ToolRotationResult(RotationStatus.NONE, math.nan, math.nan, math.nan,
                                          zero, tuple(rk), min_domain))
            continue
        i = int(np.argmin(np.where(ok, np.abs(sd[k]), np.inf)))
        res = analyze_stage3(corner, base.with_rotation(float(g[i])))
        out.append(ToolRotationResult(RotationStatus.UNBALANCED, float(g[i]), res.symmetry,
                                      res.theta_f, res, tuple(rk), min_domain))
    return out
