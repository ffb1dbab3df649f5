"""The closed-form roots of stage 3's quartic (Balorda & Bajd 1994, §II-A, eq. 13).

ᴳT_y(ϑ) of eq. (13) is a degree-2 trigonometric polynomial with the coefficients
``(a1, b1, a2, b2, c)`` of :func:`~pushplan.mechanics.stage3.trig_coefficients`, so the zeros
of dᴳT_y/dϑ, its stationary orientations, are the real roots of a quartic: in
u = tan((ϑ − ϑ_c)/2) about a centre ϑ_c (a real quartic, solved by Ferrari's method in real
arithmetic, :func:`real_quartic_roots`), or in z = e^{iϑ} (the complex quartic
A2 z⁴ + A1 z³ + conj(A1) z + conj(A2) = 0 of ``docs/theory.md``, an independent check by
its companion matrix). This module holds that root machinery: the half-angle quartic and
its roots, cos ϑ and sin ϑ of each root, ᴳT_y and its derivatives there without trig calls,
and the Newton polish; :mod:`pushplan.mechanics.stage3` picks the stable minimum among the
roots (eqs. 13–15).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..geometry import FloatArray

__all__ = ["real_quartic_roots", "stationary_orientations"]


def real_quartic_roots(c4: ArrayLike, c3: ArrayLike, c2: ArrayLike, c1: ArrayLike,
                       c0: ArrayLike) -> FloatArray:
    """The real roots of c4 u⁴ + c3 u³ + c2 u² + c1 u + c0 by Ferrari's method, vectorised.

    Real arithmetic throughout: the depressed quartic y⁴ + P y² + Q y + R (u = y − c3/(4c4))
    is split into two real quadratics with the largest real root m ≥ 0 of the resolvent
    cubic m³ + P m² + (P²/4 − R) m − Q²/8 = 0 (Cardano, or the trigonometric form when it
    has three real roots). Complex roots come back as NaN. Shapes broadcast; the result has
    shape (..., 4). ``c4`` must not vanish (callers pass the reciprocal polynomial if it
    is the smaller end coefficient).
    """
    lead = np.asarray(c4, dtype=float)
    inv = 1.0 / lead
    b = np.asarray(c3, dtype=float) * inv
    c = np.asarray(c2, dtype=float) * inv
    d = np.asarray(c1, dtype=float) * inv
    e = np.asarray(c0, dtype=float) * inv
    sh = b * 0.25
    sh2 = sh * sh
    big_p = c - 6 * sh2
    big_q = d - 2 * c * sh + 8 * sh2 * sh
    big_r = e - d * sh + c * sh2 - 3 * sh2 * sh2
    pp = big_p * big_p
    p = -pp / 12 - big_r
    q = -pp * big_p / 108 + big_p * big_r / 3 - big_q * big_q / 8
    p3 = p / 3
    disc = 0.25 * q * q + p3 * p3 * p3
    with np.errstate(invalid="ignore", divide="ignore"):
        one = disc > 0
        # One real root (disc > 0): Cardano without cancellation; three real roots
        # (disc <= 0, p < 0): the largest, trigonometric form.
        big_a = -np.sign(q) * np.cbrt(0.5 * np.abs(q) + np.sqrt(np.where(one, disc, 0.0)))
        v1 = big_a - p3 / big_a
        rp = np.sqrt(np.where(one, 0.0, -p3))
        arg = np.clip(-q / (2 * rp * rp * rp), -1.0, 1.0)
        v3 = 2 * rp * np.cos(np.arccos(arg) / 3)
        v = np.where(one, np.where(big_a != 0, v1, 0.0), np.where(rp > 0, v3, 0.0))
        m = np.maximum(v - big_p / 3, 0.0)
        w = np.sqrt(2 * m)
        qw = 2 * big_q / w
        base = -2 * big_p - 2 * m
        d1 = np.sqrt(base - qw)
        d2 = np.sqrt(base + qw)
        zero_m = w == 0
        if np.any(zero_m):
            # Biquadratic where m = 0 (then Q = 0): y² = (−P ± √(P² − 4R)) / 2.
            bq = np.sqrt(pp - 4 * big_r)
            y2a = np.sqrt((-big_p + bq) / 2)
            y2b = np.sqrt((-big_p - bq) / 2)
            w = np.where(zero_m, 0.0, w)
            d1 = np.where(zero_m, 2 * y2a, d1)
            d2 = np.where(zero_m, 2 * y2b, d2)
    out = np.empty(np.shape(w) + (4,))
    out[..., 0] = (w + d1) * 0.5 - sh
    out[..., 1] = (w - d1) * 0.5 - sh
    out[..., 2] = (d2 - w) * 0.5 - sh
    out[..., 3] = (-w - d2) * 0.5 - sh
    return out


#: The stationary points are searched with u = tan((ϑ − ϑ_c)/2) about one of these centres,
#: inside or next to [0, π/2] in which every stage-3 domain lies (eqs. 14–15); per case the
#: centre is the one where the quartic's end coefficients are largest (see below).
_CENTRES = (math.pi / 4, math.pi / 4 + 0.35)


def _quartic_in_u(k: FloatArray, centre: float) -> tuple[FloatArray, ...]:
    """Coefficients (q4, …, q0) of (1 + u²)² dᴳT_y/dϑ in u = tan((ϑ − centre)/2).

    In φ = ϑ − centre the derivative is A cos φ + B sin φ + C cos 2φ + D sin 2φ, giving
    (C − A) u⁴ + (2B − 4D) u³ − 6C u² + (2B + 4D) u + (A + C). The end coefficients are
    the derivative at ϑ = centre + π (q4) and at ϑ = centre (q0).
    """
    a1, b1, a2, b2 = (k[..., i] for i in range(4))
    cc, sc = math.cos(centre), math.sin(centre)
    c2c, s2c = math.cos(2 * centre), math.sin(2 * centre)
    big_a = a1 * cc - b1 * sc
    big_b = -a1 * sc - b1 * cc
    big_c = 2 * (a2 * c2c - b2 * s2c)
    big_d = -2 * (a2 * s2c + b2 * c2c)
    return (big_c - big_a, 2 * big_b - 4 * big_d, -6 * big_c, 2 * big_b + 4 * big_d,
            big_a + big_c)


def _half_angle_roots(k: FloatArray) -> tuple[FloatArray, FloatArray]:
    """u = tan((ϑ − ϑ_c)/2) at the zeros of dᴳT_y/dϑ (Ferrari), and the centre ϑ_c per case.

    Returns u of shape (..., 4) (NaN where a root is complex) and ϑ_c of shape (...). The
    quartic is solved for u where |q4| >= |q0| and for 1/u otherwise, so the leading
    coefficient is the larger end one; the centre is chosen per case so that this end
    coefficient is not small (both ends vanish only if ϑ_c and ϑ_c + π are both stationary,
    which cannot hold for two centres 0.35 rad apart unless the derivative vanishes).
    """
    qa = _quartic_in_u(k, _CENTRES[0])
    qb = _quartic_in_u(k, _CENTRES[1])
    size_a = np.maximum(np.abs(qa[0]), np.abs(qa[4]))
    size_b = np.maximum(np.abs(qb[0]), np.abs(qb[4]))
    use_b = size_b > size_a
    q = [np.where(use_b, y, x) for x, y in zip(qa, qb, strict=True)]
    centre = np.where(use_b, _CENTRES[1], _CENTRES[0])
    direct = np.abs(q[0]) >= np.abs(q[4])
    roots = real_quartic_roots(np.where(direct, q[0], q[4]), np.where(direct, q[1], q[3]), q[2],
                               np.where(direct, q[3], q[1]), np.where(direct, q[4], q[0]))
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(direct[..., None], roots, 1.0 / roots)
    return np.asarray(u), np.asarray(centre)


def _cos_sin_from_u(u: FloatArray, centre: FloatArray) -> tuple[FloatArray, FloatArray]:
    """cos ϑ and sin ϑ for ϑ = centre + 2 arctan(u), rationally (u = ±inf: centre + π)."""
    cc, sc = np.cos(centre), np.sin(centre)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        big = np.abs(u) > 1e150
        u2 = u * u
        den = 1.0 / (1.0 + u2)
        cphi = np.where(big, -1.0, (1.0 - u2) * den)
        sphi = np.where(big, 0.0, 2 * u * den)
    return cphi * cc - sphi * sc, sphi * cc + cphi * sc


def _unit_roots(k: FloatArray) -> tuple[FloatArray, FloatArray]:
    """cos ϑ and sin ϑ of the zeros of dᴳT_y/dϑ, from Ferrari's roots; shape (..., 4)."""
    u, centre = _half_angle_roots(k)
    return _cos_sin_from_u(u, centre[..., None])


def _rotate_back(c: FloatArray, s: FloatArray, delta: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(cos, sin) of ϑ − δ for |δ| <= 0.05 by Taylor series accurate to 1e-15."""
    d2 = delta * delta
    cd = 1 - d2 / 2 * (1 - d2 / 12 * (1 - d2 / 30))
    sd = delta * (1 - d2 / 6 * (1 - d2 / 20 * (1 - d2 / 42)))
    return c * cd + s * sd, s * cd - c * sd


def _values_on_roots(k: FloatArray, c: FloatArray, s: FloatArray, *, per_root: bool = True,
                     ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """ᴳT_y, its first and second derivatives from cos ϑ and sin ϑ (no trig calls).

    ``k`` has shape (..., 5); ``c``, ``s`` shape (..., 4) if ``per_root`` else (...).
    """
    kk = k[..., None, :] if per_root else k
    a1, b1, a2, b2, c0 = (kk[..., i] for i in range(5))
    c2 = c * c - s * s
    s2 = 2 * s * c
    f = a1 * s + b1 * c + a2 * s2 + b2 * c2 + c0
    f1 = a1 * c - b1 * s + 2 * a2 * c2 - 2 * b2 * s2
    f2 = -a1 * s - b1 * c - 4 * a2 * s2 - 4 * b2 * c2
    return f, f1, f2


def stationary_orientations(coefficients: ArrayLike, *, method: str = "ferrari") -> FloatArray:
    """The real zeros of dᴳT_y/dϑ in [−π, π), the closed form of the stationary points.

    Parameters
    ----------
    coefficients : array_like, shape (..., 5)
        From :func:`~pushplan.mechanics.stage3.trig_coefficients`.
    method : {"ferrari", "eig"}
        ``"ferrari"``: Ferrari's formula for the real quartic in u = tan((ϑ − π/4)/2), in
        real arithmetic (fast); ``"eig"``: the eigenvalues of the companion matrix of the
        complex quartic A2 z⁴ + A1 z³ + conj(A1) z + conj(A2) in z = e^{iϑ} (an independent
        check; see ``docs/theory.md``).

    Returns
    -------
    ndarray, shape (..., 4)
        Stationary orientations, NaN where a root is not real. Each is polished by two
        Newton steps on dᴳT_y/dϑ.
    """
    k = np.asarray(coefficients, dtype=float)
    if method == "ferrari":
        c, s = _unit_roots(k)
    elif method == "eig":
        a1, b1, a2, b2 = (k[..., i] for i in range(4))
        big_a1 = a1 + 1j * b1
        big_a2 = 2 * (a2 + 1j * b2)
        comp = np.zeros(k.shape[:-1] + (4, 4), dtype=complex)
        comp[..., 1, 0] = 1.0
        comp[..., 2, 1] = 1.0
        comp[..., 3, 2] = 1.0
        comp[..., 0, 3] = -np.conj(big_a2) / big_a2
        comp[..., 1, 3] = -np.conj(big_a1) / big_a2
        comp[..., 3, 3] = -big_a1 / big_a2
        z = np.linalg.eigvals(comp)
        on_circle = np.abs(np.abs(z) - 1.0) < 1e-4
        z = np.where(on_circle, z / np.abs(z), np.nan)
        c, s = z.real, z.imag
    else:
        raise ValueError(f"method: expected 'ferrari' or 'eig', got {method!r}")
    c, s = _polish(k, c, s)
    return np.asarray(np.arctan2(s, c))


def _polish(k: FloatArray, c: FloatArray, s: FloatArray, *, per_root: bool = True,
            ) -> tuple[FloatArray, FloatArray]:
    """Two Newton steps on dᴳT_y/dϑ = 0, done on (cos ϑ, sin ϑ)."""
    for _ in range(2):
        _, f1, f2 = _values_on_roots(k, c, s, per_root=per_root)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.clip(np.where(f2 != 0, f1 / f2, 0.0), -0.05, 0.05)
        c, s = _rotate_back(c, s, step)
    return c, s
