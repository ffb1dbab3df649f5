"""Roots of scalar functions in brackets, many brackets at once (numpy only).

:func:`illinois` is the Illinois variant of regula falsi (Dowell & Jarratt 1971): a secant
step inside the bracket [a, b] where f changes sign, and the value kept at an end that
survives twice in a row is halved, so that both ends move and the bracket closes
superlinearly (order about 1.44) where plain regula falsi would stall at one end. Vectorised:
``f`` gets every bracket's trial point at once, so a batch costs one call per iteration.

Examples
--------
>>> import numpy as np
>>> r = illinois(lambda x: np.cos(x) - x, np.array([0.0]), np.array([1.0]))
>>> round(float(r.root[0]), 15)
0.739085133215161
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from .geometry import FloatArray

__all__ = ["Bracket", "illinois"]


class Bracket(NamedTuple):
    """The final brackets of :func:`illinois`, each array of the brackets' shape.

    ``root`` is the last iterate (within ``xtol`` of the sign change once converged) and
    ``other`` the bracket's other end: f(root) and f(other) have opposite signs, or f(root)
    is 0.
    """

    root: FloatArray
    f_root: FloatArray
    other: FloatArray
    f_other: FloatArray


def illinois(f: Callable[[FloatArray], ArrayLike], a: ArrayLike, b: ArrayLike,
             fa: ArrayLike | None = None, fb: ArrayLike | None = None, *,
             xtol: float = 1e-14, maxiter: int = 60) -> Bracket:
    """Refine brackets [a, b] of sign changes of ``f`` by the Illinois method.

    Parameters
    ----------
    f : callable
        Vectorised: maps trial points, shape (k,), to values, shape (k,) (all brackets'
        points every call, converged ones included).
    a, b : array_like, shape (k,)
        The brackets' ends; f(a) and f(b) must not have the same sign.
    fa, fb : array_like, shape (k,), optional
        f at the ends, if known (else evaluated).
    xtol : float
        A bracket is done when its width is below ``xtol`` (absolute: keep it above the
        spacing of floats at the root) or f(root) is 0.
    maxiter : int
        At most this many iterations.

    Returns
    -------
    Bracket
        The last iterate of each bracket and its other end, with their values. A bracket
        with f = 0 at an end returns that end.

    Notes
    -----
    A trial point that is not finite or lies outside the bracket (rounding where the two
    values are nearly equal) is replaced by the bracket's midpoint.
    """
    a_k = np.array(a, dtype=float, ndmin=1)
    b_k = np.array(b, dtype=float, ndmin=1)
    fa_k = np.array(f(a_k) if fa is None else fa, dtype=float, ndmin=1)
    fb_k = np.array(f(b_k) if fb is None else fb, dtype=float, ndmin=1)
    # An end where f is 0 is the root: make it b (the returned root) and stop there.
    swap = (fa_k == 0) & (fb_k != 0)
    a_k, b_k = np.where(swap, b_k, a_k), np.where(swap, a_k, b_k)
    fa_k, fb_k = np.where(swap, fb_k, fa_k), np.where(swap, fa_k, fb_k)
    done = fb_k == 0
    for _ in range(maxiter):
        if np.all(done):
            break
        with np.errstate(divide="ignore", invalid="ignore"):
            x = b_k - fb_k * (b_k - a_k) / (fb_k - fa_k)
        bad = ~(np.isfinite(x) & (x >= np.minimum(a_k, b_k)) & (x <= np.maximum(a_k, b_k)))
        x = np.where(bad, 0.5 * (a_k + b_k), x)
        fx = np.asarray(f(x), dtype=float)
        flip = fx * fb_k < 0  # the root lies between b and x: b becomes the other end
        a_k = np.where(done, a_k, np.where(flip, b_k, a_k))
        fa_k = np.where(done, fa_k, np.where(flip, fb_k, 0.5 * fa_k))  # Illinois
        b_k = np.where(done, b_k, x)
        fb_k = np.where(done, fb_k, fx)
        done |= (np.abs(b_k - a_k) < xtol) | (fb_k == 0)
    return Bracket(b_k, fb_k, a_k, fa_k)
