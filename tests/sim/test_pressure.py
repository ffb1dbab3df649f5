"""The support weights against independent computations: :func:`fit_weights` against a
general constrained minimiser (scipy's SLSQP) on the same problem, and the screened draws of
:func:`tripod_pressure` against drawing the feet one triple at a time."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize

from pushplan.sim.pressure import (
    TRIPOD_CHUNK,
    _barycentric,
    _boundary_points,
    _outline,
    fit_weights,
    pressure_family,
    tripod_pressure,
)


def _objective(w: np.ndarray, w0: np.ndarray) -> float:
    return float(np.sum((w - w0) ** 2 / w0))


def _slsqp(points: np.ndarray, com: np.ndarray, w0: np.ndarray) -> np.ndarray | None:
    """min Σ (w − w0)² / w0 subject to Σ w = 1, Σ w p = com, w ≥ 0, by SLSQP (None where it
    reports no success)."""
    cons = [{"type": "eq", "fun": lambda w: np.array([w.sum() - 1.0, *(w @ points - com)])}]
    res = minimize(_objective, w0, args=(w0,), jac=lambda w, w0: 2 * (w - w0) / w0,
                   bounds=[(0.0, None)] * len(w0), constraints=cons, method="SLSQP",
                   options={"ftol": 1e-12, "maxiter": 500})
    return np.asarray(res.x) if res.success else None


@pytest.mark.parametrize("seed", range(12))
def test_fit_weights_is_the_constrained_minimum(seed: int) -> None:
    rng = np.random.default_rng(seed)
    k = int(rng.integers(5, 26))
    pts = rng.uniform(-1.0, 1.0, (k, 2))
    base = rng.uniform(0.2, 1.0, k)
    w0 = base / base.sum()
    # A CoM far off the points' mean, towards the point farthest from it, so that some
    # points lift off (weight 0).
    mean = pts.mean(axis=0)
    far = pts[np.argmax(np.hypot(*(pts - mean).T))]
    com = far + rng.uniform(0.1, 0.4) * (mean - far)
    w = fit_weights(pts, com, base)
    assert np.all(w >= 0) and abs(w.sum() - 1.0) < 1e-12
    assert np.allclose(w @ pts, com, atol=1e-12)
    # The KKT conditions of the convex problem, which prove the minimum: multipliers ν
    # with w/w0 − 1 = ν·(1, p) where w > 0 and ν·(1, p) ≤ −1 where w = 0.
    phi = np.hstack([np.ones((k, 1)), pts])
    act = w > 0
    nu = np.linalg.lstsq(phi[act], w[act] / w0[act] - 1.0, rcond=None)[0]
    assert np.allclose(phi[act] @ nu, w[act] / w0[act] - 1.0, atol=1e-9)
    assert np.all(phi[~act] @ nu <= -1.0 + 1e-9)
    assert np.count_nonzero(~act) > 0
    ref = _slsqp(pts, com, w0)
    if ref is not None:
        assert _objective(w, w0) <= _objective(ref, w0) + 1e-9
        assert np.max(np.abs(w - ref)) < 1e-4


def test_fit_weights_refuses_a_com_outside_the_points() -> None:
    from pushplan.errors import InputError

    with pytest.raises(InputError, match="pressure.com"):
        fit_weights([(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.2, 0.2)], (0.8, 0.8))


def _one_by_one(outline: np.ndarray, com: np.ndarray, seed: int) -> np.ndarray:
    """The feet drawn one triple at a time until the least weight is 0.05."""
    poly = _outline(outline)
    rng = np.random.default_rng(seed)
    for _ in range(10_000):
        tri = _boundary_points(poly, rng.uniform(0.0, 1.0, 3))
        w = _barycentric(tri, com)
        if w is not None and w.min() >= 0.05:
            return tri
    raise AssertionError("no tripod in 10,000 draws")


@pytest.mark.parametrize("com", [(50.0, 20.0), (8.0, 3.0), (95.0, 37.0)])
def test_screened_tripods_are_the_one_by_one_draws(com: tuple[float, float]) -> None:
    # A long thin part with its CoM near a corner: most draws fail, so the first accepted
    # one lies beyond the first screened chunk for some seeds.
    outline = np.array([(0.0, 0.0), (100.0, 0.0), (100.0, 40.0), (0.0, 40.0)])
    c = np.array(com)
    late = 0
    # pressure_family draws its tripods together (their first chunks screened at once).
    family = pressure_family(tuple(f"tripod-{seed}" for seed in range(40)), outline, c)
    for seed in range(40):
        got = tripod_pressure(outline, c, rng=np.random.default_rng(seed))
        want = _one_by_one(outline, c, seed)
        assert np.array_equal(np.array(got.points), want)
        assert family[seed] == got
        w = _barycentric(want, c)
        assert w is not None and np.allclose(got.weights, w / w.sum(), rtol=0, atol=1e-15)
        late += int(_draws_needed(outline, c, seed) > TRIPOD_CHUNK)
    if com == (8.0, 3.0):
        assert late > 0


def _draws_needed(outline: np.ndarray, com: np.ndarray, seed: int) -> int:
    poly = _outline(outline)
    rng = np.random.default_rng(seed)
    for n in range(1, 10_001):
        w = _barycentric(_boundary_points(poly, rng.uniform(0.0, 1.0, 3)), com)
        if w is not None and w.min() >= 0.05:
            return n
    return 10_001
