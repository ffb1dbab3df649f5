"""pushplan.roots.illinois against known roots (cos x = x, x³ − 2x − 5 = 0, Wallis's
equation; the zeros kπ of sin), scipy's brentq and a brute-force scan."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from pushplan.roots import illinois

#: cos x = x (the Dottie number).
DOTTIE = 0.7390851332151607
#: Wallis's cubic x³ − 2x − 5 = 0, the real root.
WALLIS = 2.0945514815423265


def test_known_roots() -> None:
    r = illinois(lambda x: np.cos(x) - x, [0.0], [1.0])
    assert r.root[0] == pytest.approx(DOTTIE, abs=1e-14)
    r = illinois(lambda x: x**3 - 2 * x - 5, [2.0], [3.0])
    assert r.root[0] == pytest.approx(WALLIS, abs=1e-14)
    # The sign change is kept: f(root) and f(other) differ in sign, or f(root) is 0.
    assert r.f_root[0] * r.f_other[0] <= 0


def test_many_brackets_at_once_find_the_zeros_of_sin() -> None:
    k = np.arange(1, 40)
    a = (k * math.pi - 0.4) / 40
    b = (k * math.pi + 1.1) / 40  # uneven brackets: plain regula falsi would stall at one end
    calls = []

    def f(x: np.ndarray) -> np.ndarray:
        calls.append(x.shape)
        return np.sin(40 * x)

    r = illinois(f, a, b, xtol=1e-14, maxiter=60)
    assert np.max(np.abs(r.root - k * math.pi / 40)) <= 1e-14
    assert all(s == (39,) for s in calls)  # every call gets every bracket
    assert len(calls) <= 2 + 20  # superlinear: far fewer steps than bisection's ~50


def test_against_brentq_and_a_brute_force_scan() -> None:
    rng = np.random.default_rng(4)
    coef = rng.normal(size=(200, 4))

    def poly(x: np.ndarray) -> np.ndarray:
        return ((coef[:, 0] * x + coef[:, 1]) * x + coef[:, 2]) * x + coef[:, 3]

    grid = np.linspace(-3.0, 3.0, 6001)
    vals = ((coef[:, :1] * grid + coef[:, 1:2]) * grid + coef[:, 2:3]) * grid + coef[:, 3:]
    has = np.any(np.diff(np.sign(vals), axis=1) != 0, axis=1)
    first = np.argmax(np.diff(np.sign(vals), axis=1) != 0, axis=1)
    a, b = grid[first], grid[first + 1]
    r = illinois(poly, a, b)
    for i in np.flatnonzero(has):
        c = coef[i]
        ref = brentq(lambda x, c=c: ((c[0] * x + c[1]) * x + c[2]) * x + c[3], a[i], b[i],
                     xtol=1e-15)
        assert r.root[i] == pytest.approx(ref, abs=1e-12)
        assert a[i] <= r.root[i] <= b[i]  # the brute-force scan's bracket


def test_exact_zero_at_an_end_is_the_root() -> None:
    r = illinois(lambda x: x - 1.0, [1.0, 0.0], [3.0, 1.0])
    assert r.root.tolist() == [1.0, 1.0]
    assert r.f_root.tolist() == [0.0, 0.0]


def test_a_jump_is_located_like_a_root() -> None:
    # Not continuous: the bracket still closes on the jump at x = 0.3.
    r = illinois(lambda x: np.where(x < 0.3, -1.0, 2.0), [0.0], [1.0], xtol=1e-12,
                 maxiter=200)
    assert abs(r.root[0] - 0.3) <= 1e-11
