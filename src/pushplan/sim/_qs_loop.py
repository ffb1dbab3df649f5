"""The compiled loop of the quasi-static simulator (``docs/simulator.md``, "The compiled
step"): each push of a batch from its start to its end in one compiled function (numba,
nopython, cached on disk), the pushes in parallel (``numba.prange``; one after another in a
worker process of a pool).

Per push it does what the batch's bookkeeping of :mod:`pushplan.sim._qs_batch` does for
it between steps — the step's length and its control (:func:`~pushplan.sim._qs_batch.
_step_length`, :func:`~pushplan.sim._qs_batch._next_length`), the step's data and warm
start (:func:`~pushplan.sim._qs_batch._begin_step`), accepting it or repeating it shorter,
the stall count, the early stop (:class:`~pushplan.sim._qs_stop._EarlyStop`) and the
records of travel, orientation, CoM and contact modes — and solves each step with the
kernels of the compiled step (:mod:`pushplan.sim._qs_kernel`,
:mod:`pushplan.sim._qs_kernel_geometry`). A push's result depends on nothing but its own
data: not on the other pushes of the batch, their order or the number of threads.

It covers pushes without wiggle; :func:`~pushplan.sim._qs_batch._run` keeps the batch's
own loop for a batch with a wiggled push. The early stop's tests are in
:mod:`pushplan.sim._qs_loop_stop`.
"""

from __future__ import annotations

import math
import multiprocessing

import numpy as np
from numba import njit, prange, set_parallel_chunksize

from ..geometry import FloatArray
from ._qs_contact import _OFF, _ON, _STICK
from ._qs_kernel import _solve_buffers, _solve_push, _start_buffers, _start_push
from ._qs_kernel_geometry import (
    _G_A2,
    _G_B,
    _G_NX,
    _G_NY,
    _N_GEO,
    _N_ROW,
    _R_C,
    _R_CA,
    _R_CB,
    _R_COM,
    _R_DP,
    _R_EPS2,
    _R_FW,
    _R_H,
    _R_MUC,
    _R_MUS,
    _R_RG,
    _R_SINV,
    _R_SIZE,
    _R_TH,
    _R_UX,
    _R_UY,
    _R_WIG,
    _R_Z,
    _c,
    _compiled,
    _contact_push,
    _edge_scale,
    _geometry,
)
from ._qs_loop_stop import (
    _N_S,
    _P_C0,
    _P_COM,
    _P_DIST,
    _P_MUC,
    _P_MUS,
    _P_RG,
    _P_SINV,
    _P_SIZE,
    _P_TH0,
    _P_UX,
    _P_UY,
    _S_C,
    _S_H,
    _S_HLAST,
    _S_HMAX,
    _S_HMIN,
    _S_HPREV,
    _S_NEXT,
    _S_RETRY,
    _S_SMOOTH,
    _S_STALLED,
    _S_STEPS,
    _S_STOPPED,
    _S_TH,
    _S_TINY,
    _S_TRAVEL,
    _fingers,
    _settled_or_escaped,
    pack_pushes,
)
from ._qs_model import FAILED_MERIT, SimSettings, _Batch

#: What :func:`run_pushes` returns: the final CoM, orientation and travel, the number of
#: samples, the records of travel, orientation, CoM and modes, the steps and stop codes.
_Result = tuple[FloatArray, FloatArray, FloatArray, np.ndarray, FloatArray, FloatArray,
                FloatArray, np.ndarray, np.ndarray, np.ndarray]

# The settings, packed (``pack_settings``).
_K_APPROACH, _K_MAX_STEP, _K_MIN_STEP, _K_ROT, _K_RATE, _K_GROWTH, _K_TOL = range(7)
_K_SMOOTH, _K_SECOND, _K_NEWTON, _K_MODES, _K_MAX_STEPS, _K_MAX_STALLED = range(7, 13)
_K_EARLY = 13
_N_K = 14


def pack_settings(cfg: SimSettings, stop_early: bool) -> FloatArray:
    """The numerical settings (a :class:`~pushplan.sim._qs_model.SimSettings`) and the
    early stop as one array for :func:`run_pushes`."""
    out = np.zeros(_N_K)
    for col, name in ((_K_APPROACH, "approach_step"), (_K_MAX_STEP, "max_step"),
                      (_K_MIN_STEP, "min_step"), (_K_ROT, "max_rotation_step"),
                      (_K_RATE, "rate_change"), (_K_GROWTH, "growth"),
                      (_K_TOL, "settle_tolerance"), (_K_SMOOTH, "smoothing"),
                      (_K_SECOND, "second_order"), (_K_NEWTON, "newton_iterations"),
                      (_K_MODES, "mode_iterations"), (_K_MAX_STEPS, "max_steps"),
                      (_K_MAX_STALLED, "max_stalled_steps")):
        out[col] = float(getattr(cfg, name))
    out[_K_EARLY] = float(stop_early)
    return out


@_compiled
def _step_length(sc: FloatArray, es: FloatArray, ev: FloatArray, el: FloatArray,
                 en: FloatArray, en0: FloatArray, en1: FloatArray, kf: FloatArray,
                 s: FloatArray, mode: np.ndarray, fw: FloatArray, gap: FloatArray,
                 n_start: FloatArray) -> float:
    """:func:`~pushplan.sim._qs_batch._step_length` of the push with the scalars ``sc``
    and the edges ``es`` … ``en1``: the contact normals at the start of the step into
    ``n_start`` (2, 2); returns the step's length."""
    _fingers(sc, s[_S_TRAVEL], fw)
    _contact_push(fw.reshape((2, 2)), s[_S_C], s[_S_C + 1], s[_S_TH], sc[_P_COM],
                  sc[_P_COM + 1], sc[_P_RG], es, ev, el, en, en0, en1, gap, n_start)
    rest = sc[_P_DIST] - s[_S_TRAVEL]
    if mode[0] == _OFF and mode[1] == _OFF and s[_S_RETRY] == 0.0:
        reach = max(min(gap[0], gap[1]), 0.0)
        hh = min(max(reach, kf[_K_APPROACH] * sc[_P_SIZE]), s[_S_HMAX])
    else:
        hh = s[_S_H]
    hh = min(hh, rest)
    return max(hh, min(s[_S_HMIN], rest))


@_compiled
def _step_data(sc: FloatArray, pr: FloatArray, kf: FloatArray, s: FloatArray,
               x: FloatArray, hh: float, rd: FloatArray, jx: FloatArray,
               jy: FloatArray) -> None:
    """The data of the step of length ``hh`` of the push with the scalars ``sc`` and the
    pressure points ``pr`` as :class:`~pushplan.sim._qs_step._Step` gathers it, packed as
    by :func:`~pushplan.sim._qs_kernel_geometry.pack_rows` into ``rd`` (28,), with the
    pressure points' lever arms ``jx``, ``jy`` (K,)."""
    size = sc[_P_SIZE]
    th = s[_S_TH]
    h_last = s[_S_HLAST]
    # The second-order (BDF2) step where the modes stay and the last step exists.
    omega = 0.0
    if h_last > 0 and s[_S_SMOOTH] != 0.0 and kf[_K_SECOND] != 0.0:
        omega = min(hh / max(h_last, 1e-300), 2.0)
    rd[_R_CA] = (1.0 + 2.0 * omega) / (1.0 + omega)
    rd[_R_CB] = omega * omega / (1.0 + omega)
    rd[_R_SIZE] = size
    rd[_R_TH] = th
    rd[_R_H] = hh
    rd[_R_MUS] = sc[_P_MUS]
    rd[_R_MUC] = sc[_P_MUC]
    rd[_R_WIG] = 0.0
    rd[_R_Z] = 0.0
    eps = kf[_K_SMOOTH] * hh
    rd[_R_EPS2] = eps * eps
    rd[_R_UX] = sc[_P_UX]
    rd[_R_UY] = sc[_P_UY]
    rd[_R_RG] = sc[_P_RG]
    for i in range(3):
        rd[_R_DP + i] = x[i] * h_last
    rd[_R_C] = s[_S_C]
    rd[_R_C + 1] = s[_S_C + 1]
    _fingers(sc, s[_S_TRAVEL] + hh, rd[_R_FW:_R_FW + 4])
    rd[_R_COM] = sc[_P_COM]
    rd[_R_COM + 1] = sc[_P_COM + 1]
    for i in range(4):
        rd[_R_SINV + i] = sc[_P_SINV + i]
    cs = math.cos(th)
    sn = math.sin(th)
    for i in range(pr.shape[0]):
        px = cs * pr[i, 0] - sn * pr[i, 1]
        py = sn * pr[i, 0] + cs * pr[i, 1]
        jx[i] = -py / size
        jy[i] = px / size


@_compiled
def _warm_start(sc: FloatArray, s: FloatArray, x: FloatArray, xp: FloatArray,
                mode: np.ndarray, sigma: FloatArray, hh: float, geo: FloatArray,
                md: np.ndarray, sg: FloatArray, xx: FloatArray,
                buf: tuple[FloatArray, ...]) -> None:
    """The contact modes the step of the push with the scalars ``sc`` starts with (a
    contact that it would close joins in), its slip signs and its warm start
    (:func:`~pushplan.sim._qs_batch._begin_step`, :func:`~pushplan.sim._qs_step.
    _start_guess`), from the geometry ``geo`` (15, 2) at zero displacement, into ``md``,
    ``sg`` (2,) and ``xx`` (7,)."""
    same = True
    for k in range(2):
        m = mode[k]
        if m == _OFF and geo[_G_B, k] < s[_S_TINY]:
            m = _STICK if sc[_P_MUC] > 0 else _ON
        md[k] = m
        sg[k] = sigma[k]
        same = same and m == mode[k]
    sm = s[_S_SMOOTH] != 0.0 and same
    lever = 0.0
    if sm:
        lever = (s[_S_HLAST] + hh) / (s[_S_HLAST] + s[_S_HPREV])
        if not math.isfinite(lever):
            lever = 0.0
    for i in range(7):
        xx[i] = x[i] + lever * (x[i] - xp[i])
    for i in range(3):
        xx[i] *= hh
    _start_push(geo[_G_NX], geo[_G_NY], geo[_G_A2], geo[_G_B], hh, sc[_P_UX], sc[_P_UY], xx,
                md, not sm, buf)


@_compiled
def _turn(xx: FloatArray, size: float, n_start: FloatArray, n_end: FloatArray,
          before: np.ndarray, after: np.ndarray) -> float:
    """:func:`~pushplan.sim._qs_batch._turn` of one push: the part's turn over the step or
    the turn of a contact normal that stays in contact, whichever is larger."""
    turn: float = abs(xx[2] / size)
    for k in range(2):
        if before[k] != _OFF and after[k] != _OFF:
            cross = n_start[k, 0] * n_end[k, 1] - n_start[k, 1] * n_end[k, 0]
            dot = n_start[k, 0] * n_end[k, 0] + n_start[k, 1] * n_end[k, 1]
            turn = max(turn, abs(math.atan2(cross, dot)))
    return turn


@_compiled
def _next_length(kf: FloatArray, s: FloatArray, x: FloatArray, xp: FloatArray, ok: bool,
                 hh: float, turn: float, failed: bool) -> None:
    """:func:`~pushplan.sim._qs_batch._next_length` of one push (after the step was
    accepted, ``ok``, or not): steered to the rotation step and to the largest change of
    the turning rate."""
    growth = kf[_K_GROWTH]
    ratio = turn / kf[_K_ROT]
    factor = 0.8 / ratio if ratio > 0 else growth
    rel = 0.0
    if ok and s[_S_HPREV] > 0 and s[_S_SMOOTH] != 0.0:
        # Rates below the settle tolerance per part size no longer matter.
        floor = 0.1 * kf[_K_TOL]
        r_new = x[2]
        hp = s[_S_HPREV]
        rel = abs(r_new - xp[2]) / max(abs(r_new), floor) * 2.0 * hh / (hh + hp)
    f_err = 0.9 * kf[_K_RATE] / rel if rel > 0 else growth
    factor = min(factor, f_err)
    factor = 0.25 if failed else min(max(factor, 0.1), growth)
    s[_S_H] = min(max(hh * factor, s[_S_HMIN]), s[_S_HMAX])


@_compiled
def _accept(s: FloatArray, x: FloatArray, xp: FloatArray, mode: np.ndarray,
            sigma: FloatArray, xx: FloatArray, md: np.ndarray, sg: FloatArray, hh: float,
            size: float) -> None:
    """:func:`~pushplan.sim._qs_batch._accept` of one push: move it on by its step."""
    s[_S_C] += xx[0]
    s[_S_C + 1] += xx[1]
    s[_S_TH] += xx[2] / size
    s[_S_TRAVEL] += hh
    s[_S_SMOOTH] = 1.0 if (mode[0] == md[0] and mode[1] == md[1]) else 0.0
    for k in range(2):
        mode[k] = md[k]
        sigma[k] = sg[k]
    for i in range(7):
        xp[i] = x[i]
        x[i] = xx[i] / hh if i < 3 else xx[i]
    s[_S_HPREV] = s[_S_HLAST]
    s[_S_HLAST] = hh


@_compiled
def _record(s: FloatArray, mode: np.ndarray, r: int, count: np.ndarray, rec_s: FloatArray,
            rec_th: FloatArray, rec_c: FloatArray, rec_mode: np.ndarray) -> bool:
    """One sample more of push row ``r``: its travel, orientation, CoM and contact modes;
    False where its records are full."""
    k = count[r]
    if k >= rec_s.shape[1]:
        return False
    rec_s[r, k] = s[_S_TRAVEL]
    rec_th[r, k] = s[_S_TH]
    rec_c[r, k, 0] = s[_S_C]
    rec_c[r, k, 1] = s[_S_C + 1]
    rec_mode[r, k, 0] = mode[0]
    rec_mode[r, k, 1] = mode[1]
    count[r] = k + 1
    return True


@_compiled
def _work(k: int) -> tuple[FloatArray, ...]:
    """The work arrays of :func:`_advance` for K pressure points: the fingers, the gaps
    and normals at the start of the step, the packed step data, the lever arms, the
    geometry at zero displacement, the slip signs, the warm start and solution, and the
    normals at the end of the step."""
    return (np.zeros(4), np.zeros(2), np.zeros((2, 2)), np.zeros(_N_ROW), np.zeros(k),
            np.zeros(k), np.zeros((_N_GEO, 2)), np.zeros(2), np.zeros(7), np.zeros((2, 2)))


@_compiled
def _advance(sc: FloatArray, pr: FloatArray, pw: FloatArray, es: FloatArray, ev: FloatArray,
             el: FloatArray, en: FloatArray, en0: FloatArray, en1: FloatArray, kf: FloatArray,
             s: FloatArray, x: FloatArray, xp: FloatArray, mode: np.ndarray,
             sigma: FloatArray, cp: FloatArray, md: np.ndarray, ws: tuple[FloatArray, ...],
             solve_buf: tuple[FloatArray, ...], start_buf: tuple[FloatArray, ...]) -> bool:
    """One step of the push with the scalars ``sc`` (:func:`~pushplan.sim._qs_batch.
    _advance`): its length, its solution, accepting it or repeating it shorter, the next
    step's length, the stall count and the early stop, with the work arrays ``md`` (its
    modes), ``ws`` (:func:`_work`) and those of the solve and the warm start. Returns
    whether the step was accepted."""
    fw, gap, n_start, rd, jx, jy, geo, sg, xx, n_end = ws
    hh = _step_length(sc, es, ev, el, en, en0, en1, kf, s, mode, fw, gap, n_start)
    _step_data(sc, pr, kf, s, x, hh, rd, jx, jy)
    _geometry(0.0, 0.0, 0.0, rd, es, ev, el, en, en0, en1, _edge_scale(es), geo)
    _warm_start(sc, s, x, xp, mode, sigma, hh, geo, md, sg, xx, start_buf)
    merit = _solve_push(rd, jx, jy, pw, pr, es, ev, el, en, en0, en1, xx, md, sg,
                        s[_S_TINY], int(kf[_K_NEWTON]), int(kf[_K_MODES]), n_end, solve_buf)
    early = kf[_K_EARLY] != 0.0
    h_min = s[_S_HMIN]
    if early and md[0] == _OFF and md[1] == _OFF and merit > FAILED_MERIT and \
            hh <= h_min * 1.0001:
        # No finger in contact: the exact solution where Newton's method stalled on the
        # kink of D at zero velocity (:func:`~pushplan.sim._qs_batch._rest_without_contact`).
        ratio = rd[_R_CB] / rd[_R_CA]
        for i in range(7):
            xx[i] = ratio * rd[_R_DP + i] if i < 3 else 0.0
        merit = 0.0
    size = sc[_P_SIZE]
    turn = _turn(xx, size, n_start, n_end, mode, md)
    # Steps that turn too far, or whose equilibrium was not found, are repeated shorter.
    failed = merit > FAILED_MERIT
    reject = (turn > 2 * kf[_K_ROT] or failed) and hh > h_min * 1.0001
    th_before = s[_S_TH]
    if not reject:
        _accept(s, x, xp, mode, sigma, xx, md, sg, hh, size)
    _next_length(kf, s, x, xp, not reject, hh, turn, failed)
    s[_S_RETRY] = 1.0 if reject else 0.0
    if reject:
        return False
    s[_S_STEPS] += 1.0
    # The stall count (:func:`~pushplan.sim._qs_batch._count_stalled`), then the early stop.
    s[_S_STALLED] = s[_S_STALLED] + 1.0 if hh <= h_min * 1.0001 else 0.0
    if s[_S_STALLED] >= kf[_K_MAX_STALLED] and s[_S_STOPPED] == 0.0:
        s[_S_STOPPED] = 4.0
    if early:
        code = _settled_or_escaped(sc, es, ev, kf[_K_TOL], s, th_before, hh, mode, n_end, cp)
        if code > 0:
            s[_S_STOPPED] = code
    return True


@_compiled
def _push(p: int, r: int, sc: FloatArray, pr: FloatArray, pw: FloatArray, es: FloatArray,
          ev: FloatArray, el: FloatArray, en: FloatArray, en0: FloatArray, en1: FloatArray,
          kf: FloatArray, state: FloatArray, count: np.ndarray, rec_s: FloatArray,
          rec_th: FloatArray, rec_c: FloatArray, rec_mode: np.ndarray) -> bool:
    """Push ``p`` from its start until it has travelled its push distance, stopped early
    or reached the step limit (:func:`~pushplan.sim._qs_batch._run`), then carried on to
    the push distance where it stopped early (:func:`~pushplan.sim._qs_batch._carry_on`):
    its final state into row ``r`` of ``state`` and its samples into row ``r`` of the
    records. Returns False where the records were too short for its samples."""
    s = state[r]
    sp = sc[p]
    size = sp[_P_SIZE]
    # The push's own pressure points: the batch pads every support to its largest with
    # points of weight zero, which the support's sum skips (so the result is the same).
    k = pw.shape[1]
    while k > 1 and pw[p, k - 1] == 0.0:
        k -= 1
    pr_p = pr[p, :k]
    pw_p = pw[p, :k]
    s[:] = 0.0
    s[_S_C] = sp[_P_C0]
    s[_S_C + 1] = sp[_P_C0 + 1]
    s[_S_TH] = sp[_P_TH0]
    s[_S_H] = kf[_K_APPROACH] * size
    s[_S_NEXT] = np.inf
    s[_S_TINY] = 1e-9 * size
    s[_S_HMIN] = kf[_K_MIN_STEP] * size
    s[_S_HMAX] = kf[_K_MAX_STEP] * size
    # The last two steps' solutions per unit of travel, the modes, the slip signs, the
    # orientation at the early stop's last five checkpoints, and the work arrays.
    x = np.zeros(7)
    xp = np.zeros(7)
    mode = np.zeros(2, dtype=np.int8)
    sigma = np.ones(2)
    cp = np.zeros(5)
    md = np.zeros(2, dtype=np.int8)
    ws = _work(k)
    solve_buf = _solve_buffers()
    start_buf = _start_buffers()
    count[r] = 0
    _record(s, mode, r, count, rec_s, rec_th, rec_c, rec_mode)
    dist = sp[_P_DIST]
    attempts = 0
    while s[_S_TRAVEL] < dist - s[_S_TINY] and s[_S_STOPPED] == 0.0:
        attempts += 1
        if attempts > kf[_K_MAX_STEPS]:
            s[_S_STOPPED] = 3.0
            break
        if _advance(sp, pr_p, pw_p, es[p], ev[p], el[p], en[p], en0[p], en1[p], kf, s, x,
                    xp, mode, sigma, cp, md, ws, solve_buf, start_buf) and \
                not _record(s, mode, r, count, rec_s, rec_th, rec_c, rec_mode):
            return False
    code = s[_S_STOPPED]
    if kf[_K_EARLY] != 0.0 and (code == 1.0 or code == 2.0):
        # A settled part moves on with the tool, an escaped one stays.
        if code == 1.0:
            rest = dist - s[_S_TRAVEL]
            s[_S_C] += rest * sp[_P_UX]
            s[_S_C + 1] += rest * sp[_P_UY]
        s[_S_TRAVEL] = dist
        return _record(s, mode, r, count, rec_s, rec_th, rec_c, rec_mode)
    return True


@njit(cache=True, parallel=True, error_model="numpy")
def _loop(idx: np.ndarray, sc: FloatArray, pr: FloatArray, pw: FloatArray, es: FloatArray,
          ev: FloatArray, el: FloatArray, en: FloatArray, en0: FloatArray, en1: FloatArray,
          kf: FloatArray, state: FloatArray, count: np.ndarray, rec_s: FloatArray,
          rec_th: FloatArray, rec_c: FloatArray, rec_mode: np.ndarray, full: np.ndarray,
          ) -> None:
    """:func:`_push` of the pushes ``idx`` into the rows 0, 1, … (in parallel); ``full``
    marks those whose records were too short."""
    for r in prange(idx.shape[0]):
        full[r] = not _push(idx[r], r, sc, pr, pw, es, ev, el, en, en0, en1, kf, state,
                            count, rec_s, rec_th, rec_c, rec_mode)


@_compiled
def _loop_serial(idx: np.ndarray, sc: FloatArray, pr: FloatArray, pw: FloatArray,
                 es: FloatArray, ev: FloatArray, el: FloatArray, en: FloatArray,
                 en0: FloatArray, en1: FloatArray, kf: FloatArray, state: FloatArray,
                 count: np.ndarray, rec_s: FloatArray, rec_th: FloatArray, rec_c: FloatArray,
                 rec_mode: np.ndarray, full: np.ndarray) -> None:
    """:func:`_loop` one push after another (in a worker process of a pool)."""
    for r in range(idx.shape[0]):
        full[r] = not _push(idx[r], r, sc, pr, pw, es, ev, el, en, en0, en1, kf, state,
                            count, rec_s, rec_th, rec_c, rec_mode)


def _run_rows(b: _Batch, sc: FloatArray, kf: FloatArray, idx: np.ndarray, cap: int,
              ) -> tuple[FloatArray, np.ndarray, FloatArray, FloatArray, FloatArray,
                         np.ndarray, np.ndarray]:
    """:func:`_loop` of the pushes ``idx`` of ``b`` with records of ``cap`` samples: the
    final states, the counts of samples, the records and which pushes overflowed them."""
    n = idx.size
    state = np.zeros((n, _N_S))
    count = np.zeros(n, dtype=np.int64)
    rec_s = np.full((n, cap), np.nan)
    rec_th = np.full((n, cap), np.nan)
    rec_c = np.full((n, cap, 2), np.nan)
    rec_mode = np.zeros((n, cap, 2), dtype=np.int8)
    full = np.zeros(n, dtype=np.bool_)
    ed = b.edges
    data = (idx, sc, _c(b.pr), _c(b.pw), _c(ed.start), _c(ed.vec), _c(ed.length2),
            _c(ed.normal), _c(ed.normal0), _c(ed.normal1), kf, state, count, rec_s, rec_th,
            rec_c, rec_mode, full)
    if multiprocessing.parent_process() is not None:
        # A worker of a process pool: the pool's processes share the cores already (and
        # numba's threads, started there, would leave the lock of their start behind).
        _loop_serial(*data)
        return state, count, rec_s, rec_th, rec_c, rec_mode, full
    # One push at a time to each thread as it comes free: pushes differ in length.
    old = set_parallel_chunksize(1)
    try:
        _loop(*data)
    finally:
        set_parallel_chunksize(old)
    return state, count, rec_s, rec_th, rec_c, rec_mode, full


def run_pushes(b: _Batch, cfg: SimSettings, stop_early: bool) -> _Result:
    """Every push of ``b`` from start to end in the compiled loop (no push may wiggle).

    Returns the final CoM (M, 2), orientation, travel, the number of samples of each push,
    its records of travel, orientation, CoM and contact modes (M, n), the accepted steps
    and the stop codes, as the batch's own loop leaves them for
    :func:`~pushplan.sim._qs_outcome._finish`. The records start at 256 samples; a push
    with more is run again with room for ``cfg.max_steps`` + 2 (its result is the same).
    """
    sc = pack_pushes(b)
    kf = pack_settings(cfg, stop_early)
    idx = np.arange(b.m)
    cap = min(cfg.max_steps + 2, 256)
    state, count, rec_s, rec_th, rec_c, rec_mode, full = _run_rows(b, sc, kf, idx, cap)
    width = max(int(count.max()), 2)
    out = _pad(width, rec_s, rec_th, rec_c, rec_mode)
    if full.any():
        again = idx[full]
        more = _run_rows(b, sc, kf, again, cfg.max_steps + 2)
        width = max(width, int(more[1].max()))
        out = _pad(width, *out)
        state[again], count[again] = more[0], more[1]
        for arr, part in zip(out, _pad(width, *more[2:6]), strict=True):
            arr[again] = part
    rs, rt, rc, rm = out
    return (np.ascontiguousarray(state[:, _S_C:_S_C + 2]), state[:, _S_TH].copy(),
            state[:, _S_TRAVEL].copy(), count, rs, rt, rc, rm,
            state[:, _S_STEPS].astype(int), state[:, _S_STOPPED].astype(np.int8))


def _pad(width: int, rec_s: FloatArray, rec_th: FloatArray, rec_c: FloatArray,
         rec_mode: np.ndarray) -> tuple[FloatArray, FloatArray, FloatArray, np.ndarray]:
    """The records cut or padded (NaN, mode 0) to ``width`` samples."""
    n, cap = rec_s.shape
    if cap >= width:
        return rec_s[:, :width], rec_th[:, :width], rec_c[:, :width], rec_mode[:, :width]
    extra = width - cap
    return (np.concatenate([rec_s, np.full((n, extra), np.nan)], axis=1),
            np.concatenate([rec_th, np.full((n, extra), np.nan)], axis=1),
            np.concatenate([rec_c, np.full((n, extra, 2), np.nan)], axis=1),
            np.concatenate([rec_mode, np.zeros((n, extra, 2), np.int8)], axis=1))
