"""Independent models for the tests: stage 3 by plain geometry, random valid cases."""

from __future__ import annotations

import math

import numpy as np


def independent_com_height(theta: np.ndarray, alpha: float, com: np.ndarray, n: np.ndarray,
                           m: np.ndarray) -> np.ndarray:
    """ᴳT_y(ϑ) computed without eqs. (10)–(13): intersect the two facet lines geometrically.

    The M facet passes through M with direction (cos ϑ, sin ϑ), the N facet through N with
    direction (cos(ϑ+α), sin(ϑ+α)); the vertex C is their intersection, found by solving the
    2×2 system C + s·u_M = M, C + t·u_N = N. The CoM is C + R(ϑ)·T.
    """
    th = np.asarray(theta, dtype=float)
    um = np.stack([np.cos(th), np.sin(th)], -1)
    un = np.stack([np.cos(th + alpha), np.sin(th + alpha)], -1)
    # s*um - t*un = M - N  ->  solve for s, t.
    d = np.asarray(m, float) - np.asarray(n, float)
    det = -um[..., 0] * un[..., 1] + um[..., 1] * un[..., 0]
    s = (-d[0] * un[..., 1] + d[1] * un[..., 0]) / det
    c = np.asarray(m, float) - s[..., None] * um
    ty = c[..., 1] + com[0] * np.sin(th) + com[1] * np.cos(th)
    return ty


def brute_force_minimum(alpha: float, com: np.ndarray, n: np.ndarray, m: np.ndarray,
                        lo: float, hi: float, grid: int = 20001, iterations: int = 200,
                        ) -> tuple[float, float]:
    """The global minimum of ᴳT_y on [lo, hi] by a dense grid and a ternary refinement."""
    th = np.linspace(lo, hi, grid)
    f = independent_com_height(th, alpha, com, n, m)
    i = int(np.argmin(f))
    a, b = th[max(i - 1, 0)], th[min(i + 1, grid - 1)]
    for _ in range(iterations):
        x1 = a + (b - a) / 3
        x2 = b - (b - a) / 3
        f1 = independent_com_height(np.array(x1), alpha, com, n, m)
        f2 = independent_com_height(np.array(x2), alpha, com, n, m)
        if f1 < f2:
            b = x2
        else:
            a = x1
    x = 0.5 * (a + b)
    return float(x), float(independent_com_height(np.array(x), alpha, com, n, m))


def random_case(rng: np.random.Generator) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """A random valid corner (α, T) and tool (N, M) with M to the right of N."""
    alpha = math.radians(rng.uniform(15.0, 165.0))
    phi = alpha * rng.uniform(0.03, 0.97)
    rho = rng.uniform(2.0, 120.0)
    com = rho * np.array([math.cos(phi), math.sin(phi)])
    spread = rng.uniform(10.0, 160.0)
    gamma = math.radians(rng.uniform(-50.0, 50.0))
    shift = rng.uniform(-50.0, 50.0, size=2)
    n = spread / 2 * np.array([-math.cos(gamma), -math.sin(gamma)]) + shift
    m = spread / 2 * np.array([math.cos(gamma), math.sin(gamma)]) + shift
    return alpha, com, n, m


def table1_scene(row, gamma_deg: float):
    """Table I's tool turned by γ, and the domain of eqs. (14)–(15) written out again.

    Returns ``(alpha, com, n, m, lo, hi)``.
    """
    from pushplan.reference import TABLE_I_FINGER_M, TABLE_I_FINGER_N

    alpha = math.radians(row.alpha_deg)
    com = np.array([row.eta_mm, row.xi_mm])
    g = math.radians(gamma_deg)
    r = np.array([[math.cos(g), -math.sin(g)], [math.sin(g), math.cos(g)]])
    n, m = r @ np.array(TABLE_I_FINGER_N), r @ np.array(TABLE_I_FINGER_M)
    beta = math.atan2(m[1] - n[1], m[0] - n[0])
    lo = max(beta, math.pi / 2 - alpha, 0.0)
    hi = min(math.pi - alpha + beta, math.pi - alpha, math.pi / 2)
    return alpha, com, n, m, lo, hi
