"""Batch final orientation ϑ_f against one SciPy minimisation per case.

Prints, measured in this one process: cases per second of ``pushplan.final_orientation`` on
one core, the same for the per-case baseline (``scipy.optimize.minimize_scalar`` bounded
Brent on eq. 13 over the domain), their ratio, the largest disagreement where both find a
minimum, and the peak memory of the batch call.

Run: ``python benchmarks/bench_final_orientation.py [--cases N] [--baseline-cases K]``.
"""

from __future__ import annotations

import argparse
import math
import os
import time
import tracemalloc

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy.optimize import minimize_scalar  # noqa: E402

from pushplan import com_height, final_orientation, orientation_domain  # noqa: E402


def random_cases(n: int, seed: int = 7) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    alpha = np.radians(rng.uniform(30, 150, n))
    phi = alpha * rng.uniform(0.05, 0.95, n)
    rho = rng.uniform(5, 100, n)
    com = np.stack([rho * np.cos(phi), rho * np.sin(phi)], -1)
    spread = rng.uniform(30, 150, n)
    g = np.radians(rng.uniform(-40, 40, n))
    half = np.stack([np.cos(g), np.sin(g)], -1) * (spread / 2)[:, None]
    return alpha, com, -half, half


def _eq13_extended(t, alpha, com, n, m):
    """Eq. (13) in extended precision (numpy longdouble), so that Brent's method can
    locate the minimum to ~1e-10 rad instead of the ~1e-8 that double-precision function
    values allow (|f(x) − f(x*)| ≈ f''·δ²/2 must exceed the rounding of f)."""
    L = np.longdouble
    t, al = L(t), L(alpha)
    dx, dy = L(m[0]) - L(n[0]), L(m[1]) - L(n[1])
    k = (dy * np.cos(t) - dx * np.sin(t)) / np.sin(al)
    return L(com[0]) * np.sin(t) + L(com[1]) * np.cos(t) + k * np.sin(t + al) + L(n[1])


def _per_case(alpha, com, n, m, objective, locate) -> np.ndarray:
    """One minimisation per case: ``locate(f, lo, hi)`` on ``f = objective(ϑ, case)`` over
    the domain of eqs. (14)-(15); keep the result where it is an interior minimum."""
    out = np.full(alpha.shape, np.nan)
    for i in range(alpha.size):
        lo, hi = (float(v) for v in orientation_domain(alpha[i], n[i], m[i]))
        if not hi > lo:
            continue

        def f(t, i=i):
            return objective(t, alpha[i], com[i], n[i], m[i])

        r = locate(f, lo, hi)
        if r is None:
            continue
        x = float(r.x)
        if x - lo > 1e-7 and hi - x > 1e-7 and r.fun < min(f(lo), f(hi)):
            out[i] = x
    return out


def _bracketed_brent(f, lo, hi):
    """Brent's method bracketed by a 17-point grid (or, where the grid's lowest point is a
    domain end, by points closer to that end); None if no bracket is found."""
    g = np.linspace(lo, hi, 17)
    j = int(np.argmin([f(x) for x in g]))
    bracket = None
    if 0 < j < 16:
        bracket = (g[j - 1], g[j], g[j + 1])
    else:
        end, step = (lo, 1.0) if j == 0 else (hi, -1.0)
        for h in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6):
            x0, x1 = end + step * h, end + step * 2 * h
            if f(x0) < f(end) and f(x0) < f(x1):
                bracket = (end, x0, x1) if step > 0 else (x1, x0, end)
                break
    if bracket is None:
        return None
    return minimize_scalar(f, bracket=bracket, method="brent", options={"xtol": 1e-12})


def scipy_precise_per_case(alpha, com, n, m) -> np.ndarray:
    """The accuracy reference: one ``minimize_scalar`` Brent call per case on eq. (13) in
    extended precision."""
    return _per_case(alpha, com, n, m, _eq13_extended, _bracketed_brent)


def scipy_per_case(alpha, com, n, m) -> np.ndarray:
    """The speed baseline: one bounded Brent minimisation of eq. (13) per case."""
    return _per_case(
        alpha, com, n, m, lambda t, *case: float(com_height(t, *case)),
        lambda f, lo, hi: minimize_scalar(f, bounds=(lo, hi), method="bounded",
                                          options={"xatol": 1e-12, "maxiter": 500}))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cases", type=int, default=1_000_000)
    ap.add_argument("--baseline-cases", type=int, default=3000)
    args = ap.parse_args()

    alpha, com, n, m = random_cases(args.cases)
    final_orientation(alpha[:1000], com[:1000], n[:1000], m[:1000])  # warm-up
    best = math.inf
    for _ in range(3):
        t0 = time.perf_counter()
        theta = final_orientation(alpha, com, n, m)
        best = min(best, time.perf_counter() - t0)
    batch_rate = args.cases / best

    k = args.baseline_cases
    t0 = time.perf_counter()
    ref = scipy_per_case(alpha[:k], com[:k], n[:k], m[:k])
    base_rate = k / (time.perf_counter() - t0)

    both = np.isfinite(ref) & np.isfinite(theta[:k])
    err_fast = float(np.max(np.abs(ref[both] - theta[:k][both]))) if both.any() else math.nan
    t0 = time.perf_counter()
    precise = scipy_precise_per_case(alpha[:k], com[:k], n[:k], m[:k])
    precise_rate = k / (time.perf_counter() - t0)
    both = np.isfinite(precise) & np.isfinite(theta[:k])
    err = float(np.max(np.abs(precise[both] - theta[:k][both]))) if both.any() else math.nan
    only = int(np.sum(np.isfinite(precise) ^ np.isfinite(theta[:k])))

    tracemalloc.start()
    final_orientation(alpha[:100_000], com[:100_000], n[:100_000], m[:100_000])
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()

    print(f"batch final_orientation: {args.cases} cases in {best:.3f} s "
          f"= {batch_rate:,.0f} cases/s (one core)")
    print(f"scipy minimize_scalar per case: {base_rate:,.0f} cases/s ({k} cases)")
    print(f"speed ratio batch/scipy: {batch_rate / base_rate:,.0f}x")
    print(f"extended-precision scipy Brent per case: {precise_rate:,.0f} cases/s "
          f"(ratio {batch_rate / precise_rate:,.0f}x)")
    print(f"max |Δϑ_f| against the extended-precision Brent where both find a minimum: "
          f"{err:.2e} rad over {int(both.sum())} cases; cases where only one finds a minimum: "
          f"{only}")
    print(f"max |Δϑ_f| against the plain bounded Brent (limited by its sqrt(eps) relative "
          f"stopping tolerance): {err_fast:.2e} rad")
    print(f"stable fraction: {np.mean(np.isfinite(theta)):.3f}")
    print(f"peak traced memory for 100,000 cases: {peak / 1e6:.1f} MB "
          f"({peak / 100_000:.0f} bytes per case)")


if __name__ == "__main__":
    main()
