"""The outcome of a batch of quasi-static pushes (:mod:`pushplan.sim.quasistatic`):
success from the final contacts, the settle distance from the recorded orientations, and
the recorded trajectories as arrays per push."""

from __future__ import annotations

import numpy as np

from ..geometry import FloatArray
from ._qs_contact import _contacts
from ._qs_model import BatchOutcome, SimSettings, _Batch, _rot


def _finish(b: _Batch, cfg: SimSettings, c: FloatArray, th: FloatArray, travel: FloatArray,
            count: np.ndarray, rec_s: FloatArray, rec_th: FloatArray,
            rec_c: FloatArray | None, rec_mode: np.ndarray | None,
            steps: np.ndarray) -> BatchOutcome:
    m = b.m
    idx = np.arange(m)
    kk = _contacts(b, idx, c, th, travel)
    gap, edge = kk.gap, kk.edge
    touch = gap <= 1e-6 * b.size[:, None] + 1e-9
    # N's edge ends at the vertex where M's edge starts (counter-clockwise), the pushed
    # corner if it is known.
    same = edge[:, 1] == (edge[:, 0] + 1) % b.nvert
    at_corner = (b.corner < 0) | (edge[:, 1] == b.corner)
    success = touch[:, 0] & touch[:, 1] & same & at_corner
    window = np.where(b.freq > 0, b.speed / np.maximum(b.freq, 1e-300), 0.0)
    settle = _settle_grouped(rec_s, rec_th, count, b.size, window, cfg.settle_tolerance)
    pose = np.concatenate([c - _rot(b.com_b, th), th[:, None]], axis=1)
    trav = [rec_s[i, : count[i]].copy() for i in range(m)]
    thl = [rec_th[i, : count[i]].copy() for i in range(m)]
    poses = modes = None
    if rec_c is not None and rec_mode is not None:
        poses = []
        for i in range(m):
            ci = rec_c[i, : count[i]]
            ti = rec_th[i, : count[i]]
            poses.append(np.concatenate([ci - _rot(np.broadcast_to(b.com_b[i], ci.shape), ti),
                                         ti[:, None]], axis=1))
        modes = [rec_mode[i, : count[i]].copy() for i in range(m)]
    return BatchOutcome(pose, c.copy(), success, settle, steps, trav, thl, poses, modes)


def _window_integral(ss: FloatArray, tv: FloatArray, cum: FloatArray, at: FloatArray,
                     ) -> FloatArray:
    """∫ θ ds from the first sample to ``at`` (m, k), trapezoids on the samples (m, n).

    Each row of ``ss`` is non-decreasing (the travel), so the sample at or before each
    ``at`` is found by bisection, row by row (memory O(m k), not O(m k n)).
    """
    m, n = ss.shape
    r = np.arange(m)[:, None]
    j = np.empty(at.shape, dtype=np.intp)
    for i in range(m):
        j[i] = np.searchsorted(ss[i], at[i], side="right") - 1
    j = np.clip(j, 0, n - 2)
    s0, s1 = ss[r, j], ss[r, j + 1]
    t0, t1 = tv[r, j], tv[r, j + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(s1 > s0, np.clip((at - s0) / (s1 - s0), 0.0, 1.0), 0.0)
    ta = t0 + f * (t1 - t0)
    return np.asarray(cum[r, j] + 0.5 * (t0 + ta) * (at - s0) * (at > s0))


def _settle_grouped(rec_s: FloatArray, rec_th: FloatArray, count: np.ndarray,
                    size: FloatArray, window: FloatArray, tol: float) -> FloatArray:
    """:func:`_settle` of the pushes grouped by their number of samples (up to 64, 128,
    256, … each group cut to its own longest): a push's settle distance depends only on its
    own samples (the records past them are padding), and one long push no longer widens
    the arrays of all."""
    m, n = rec_s.shape
    if m == 0:
        return np.zeros(0)
    group = np.ceil(np.log2(np.maximum(count, 64))).astype(int)
    out = np.empty(m)
    for g in np.unique(group):
        rows = np.flatnonzero(group == g)
        w = min(max(int(count[rows].max()), 2), n)
        out[rows] = _settle(rec_s[rows, :w], rec_th[rows, :w], count[rows], size[rows],
                            window[rows], tol)
    return out


def _settle(rec_s: FloatArray, rec_th: FloatArray, count: np.ndarray, size: FloatArray,
            window: FloatArray, tol: float) -> FloatArray:
    """The settle distance of each push (NaN if it had not settled), from the records.

    θ_end is the last orientation. The part has settled if it turns at less than ``tol``
    per part size L of travel at the end (over the last step), and the settle distance is
    the travel after which |θ − θ_end| stays within ``tol`` (interpolated linearly within
    the step where it last left that band). With wiggling, θ is first averaged over the
    last ``window`` of travel (one period) at every sample, so that the oscillation about
    the mean does not count as turning, and the end rate is taken over the last five
    periods (at most L).
    """
    m, n = rec_s.shape
    idx = np.arange(m)
    valid = np.arange(n)[None, :] < count[:, None]
    last = count - 1
    s_end = rec_s[idx, last]
    th_last = rec_th[idx, last]
    ss = np.where(valid, rec_s, s_end[:, None])
    tv = np.where(valid, rec_th, th_last[:, None])
    seg = 0.5 * (tv[:, 1:] + tv[:, :-1]) * np.diff(ss, axis=1)
    cum = np.concatenate([np.zeros((m, 1)), np.cumsum(seg, axis=1)], axis=1)
    wig = window > 0
    w = window[:, None]
    theta = rec_th.copy()
    if wig.any():
        r = np.flatnonzero(wig)
        lo = np.maximum(ss[r] - w[r], 0.0)
        span = ss[r] - lo
        integ = _window_integral(ss[r], tv[r], cum[r], ss[r]) - \
            _window_integral(ss[r], tv[r], cum[r], lo)
        with np.errstate(divide="ignore", invalid="ignore"):
            avg = np.where(span > 0, integ / span, tv[r])
        theta[r] = np.where(ss[r] >= w[r], avg, rec_th[r])
    th_end = np.where(wig, theta[idx, last], th_last)
    # Still turning: more than ``tol`` per L of travel, over the last step, or with
    # wiggling over the last five periods (at most L) of the period-averaged orientation.
    base = np.where(wig, np.minimum(5.0 * window, size), 0.0)
    s_q = np.where(wig, np.maximum(s_end - base, 0.0), rec_s[idx, np.maximum(last - 1, 0)])
    j = np.clip(np.sum(ss <= s_q[:, None], axis=1) - 1, 0, n - 2)
    s0, s1 = ss[idx, j], ss[idx, j + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.where(s1 > s0, np.clip((s_q - s0) / (s1 - s0), 0.0, 1.0), 0.0)
        th_q = theta[idx, j] + f * (theta[idx, j + 1] - theta[idx, j])
        rate = np.where(s_end > s_q, np.abs(th_end - th_q) / (s_end - s_q), 0.0)
    rotating = rate * size > tol
    dev = np.where(valid, np.abs(theta - th_end[:, None]), 0.0)
    out = dev > tol
    lastout = np.where(out.any(axis=1), n - 1 - np.argmax(out[:, ::-1], axis=1), -1)
    j = np.clip(lastout, 0, n - 2)
    s0, s1 = rec_s[idx, j], rec_s[idx, np.minimum(j + 1, n - 1)]
    d0, d1 = dev[idx, j], dev[idx, np.minimum(j + 1, n - 1)]
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.clip((d0 - tol) / (d0 - d1), 0.0, 1.0)
    settle = np.where(lastout >= 0, s0 + np.nan_to_num(frac) * (s1 - s0), 0.0)
    return np.asarray(np.where(rotating | (lastout >= last), np.nan, settle))
