"""The bookkeeping of a batch of quasi-static pushes (:mod:`pushplan.sim.quasistatic`):
the state of M pushes between steps, which pushes are still active, each push's step
length and its control, accepting or repeating a step, the records, and the early stop.

Every step advances all unfinished pushes with numpy operations over the pushes (no Python
loop per push inside a step); each push keeps its own step size, modes and warm start.
:func:`_run` hands a batch to the compiled loop (:mod:`pushplan.sim._qs_loop`, which does
the same per push in compiled code) where it covers it: the compiled step and no wiggled
push. This loop stays for the numpy step and for batches with a wiggled push
(``docs/simulator.md``, "The compiled step").
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..geometry import FloatArray
from ._qs_contact import _OFF, _contacts, _joining
from ._qs_model import FAILED_MERIT, BatchOutcome, SimSettings, _Batch
from ._qs_outcome import _finish
from ._qs_step import _solve_modes, _start_guess, _Step, _wiggle_z
from ._qs_stop import _EarlyStop
from .scene import PushScene


class _Records:
    """The samples of M pushes (travel, orientation and, with ``record``, CoM and contact
    modes), one row per push, grown as needed."""

    def __init__(self, m: int, record: bool, cap: int = 64) -> None:
        self.s = np.full((m, cap), np.nan)
        self.th = np.full((m, cap), np.nan)
        self.c = np.full((m, cap, 2), np.nan) if record else None
        self.mode = np.zeros((m, cap, 2), dtype=np.int8) if record else None
        self.count = np.zeros(m, dtype=int)

    def append(self, rows: np.ndarray, travel: FloatArray, th: FloatArray, c: FloatArray,
               mode: np.ndarray) -> None:
        """One sample more for each of ``rows`` (the state arrays are over all pushes)."""
        cap = self.s.shape[1]
        if np.max(self.count[rows]) >= cap:
            m = self.s.shape[0]
            self.s = np.concatenate([self.s, np.full((m, cap), np.nan)], axis=1)
            self.th = np.concatenate([self.th, np.full((m, cap), np.nan)], axis=1)
            if self.c is not None and self.mode is not None:
                self.c = np.concatenate([self.c, np.full((m, cap, 2), np.nan)], axis=1)
                self.mode = np.concatenate([self.mode, np.zeros((m, cap, 2), np.int8)],
                                           axis=1)
        k = self.count[rows]
        self.s[rows, k] = travel[rows]
        self.th[rows, k] = th[rows]
        if self.c is not None and self.mode is not None:
            self.c[rows, k] = c[rows]
            self.mode[rows, k] = mode[rows]
        self.count[rows] += 1


class _State:
    """The state of M pushes between steps (arrays over all pushes): the part's CoM and
    orientation, the tool's travel, the next step's length, the contact modes and slip
    signs, the last two steps' solutions and lengths, the records and the stop codes."""

    def __init__(self, b: _Batch, cfg: SimSettings, record: bool) -> None:
        m = b.m
        self.c = b.c0.copy()
        self.th = b.theta0.copy()
        self.travel = np.zeros(m)
        self.h = cfg.approach_step * b.size
        self.mode = np.zeros((m, 2), dtype=np.int8)
        self.sigma = np.ones((m, 2))
        # The last step's solution per unit of travel (forces as they are).
        self.x = np.zeros((m, 7))
        self.x_prev = np.zeros((m, 7))
        self.h_last = np.zeros(m)
        self.h_prev = np.zeros(m)
        self.smooth = np.zeros(m, dtype=bool)  # the last two steps had the same contact modes
        self.steps = np.zeros(m, dtype=int)
        self.rec = _Records(m, record)
        self.rec.append(np.arange(m), self.travel, self.th, self.c, self.mode)
        self.tiny = 1e-9 * b.size
        self.h_max = cfg.max_step * b.size
        self.h_min = cfg.min_step * b.size
        self.wig_h = np.where(b.amp > 0, b.speed / (cfg.wiggle_steps_per_cycle *
                                                    np.maximum(b.freq, 1e-300)), np.inf)
        self.retry = np.zeros(m, dtype=bool)
        self.stalled = np.zeros(m, dtype=int)  # accepted steps in a row at the shortest length
        self.stopped = np.zeros(m, dtype=np.int8)


def _run(scenes: Sequence[PushScene], cfg: SimSettings, record: bool, stop_early: bool,
         loop: bool | None = None, batch: _Batch | None = None) -> BatchOutcome:
    """The body of :func:`~pushplan.sim.quasistatic.simulate_batch`: step the active pushes
    until each has travelled its push distance, stopped early or reached the step limit.

    With the compiled step and no wiggled push, the compiled loop runs each push from
    start to end (:func:`~pushplan.sim._qs_loop.run_pushes`; ``docs/simulator.md``, "The
    compiled step"); else this batch loop steps all active pushes together. ``loop``
    forces the choice (False: this loop, with the compiled step if ``cfg.compiled``);
    ``batch`` is the scenes' data where the caller has gathered them already.
    """
    if len(scenes) == 0:
        e = np.zeros((0,))
        return BatchOutcome(np.zeros((0, 3)), np.zeros((0, 2)), np.zeros(0, bool), e,
                            np.zeros(0, int), [], [], [] if record else None,
                            [] if record else None, np.zeros(0, dtype=np.int8))
    b = _Batch(scenes, cfg) if batch is None else batch
    if loop is None:
        loop = _loop_covers(b, cfg)
    if loop:
        from ._qs_loop import run_pushes  # numba, imported on the first compiled push

        c, th, travel, count, rs, rt, rc, rm, steps, stopped = run_pushes(b, cfg, stop_early)
        out = _finish(b, cfg, c, th, travel, count, rs, rt, rc if record else None,
                      rm if record else None, steps)
        out.stopped = stopped
        return out
    s = _State(b, cfg, record)
    early = _EarlyStop(b, cfg) if stop_early else None
    active = np.flatnonzero(s.travel < b.dist - s.tiny)
    guard = 0
    while active.size:
        guard += 1
        if guard > cfg.max_steps:
            s.stopped[active] = 3
            break
        _advance(b, cfg, s, active, early)
        active = np.flatnonzero((s.travel < b.dist - s.tiny) & (s.stopped == 0))
    if early is not None:
        _carry_on(b, s)
    rec = s.rec
    out = _finish(b, cfg, s.c, s.th, s.travel, rec.count, rec.s, rec.th, rec.c, rec.mode,
                  s.steps)
    out.stopped = s.stopped
    return out


def _loop_covers(b: _Batch, cfg: SimSettings) -> bool:
    """Whether the compiled loop runs the batch ``b``: with the compiled step, and where
    no push wiggles (a wiggled push is stepped by this batch loop)."""
    return cfg.compiled and not bool(np.any(b.amp > 0))


def _advance(b: _Batch, cfg: SimSettings, s: _State, idx: np.ndarray,
             early: _EarlyStop | None) -> None:
    """One step of the pushes ``idx``: its length, its solution, accepting it or repeating
    it shorter, the next step's length, the records and the early stop."""
    n_start, hh = _step_length(b, cfg, s, idx)
    st, md, sg, xx, dprev, rows = _begin_step(b, cfg, s, idx, hh)
    if rows is not None:
        from ._qs_kernel import solve_modes  # numba, imported on the first compiled step

        merit, n_end = solve_modes(st, rows, xx, md, sg, cfg.newton_iterations,
                                   cfg.mode_iterations, s.tiny[idx])
    else:
        merit, n_end = _solve_modes(st, xx, md, sg, n_start, cfg, s.tiny[idx])
    if early is not None:
        _rest_without_contact(st, xx, md, merit, hh, s.h_min[idx], dprev)
    q = xx[:, :3]
    dth = q[:, 2] / b.size[idx]
    turn = _turn(dth, n_start, n_end, s.mode[idx], md)
    lim = cfg.max_rotation_step
    # Steps that turn too far, or whose equilibrium was not found, are repeated shorter.
    failed = merit > FAILED_MERIT
    reject = ((turn > 2 * lim) | failed) & (hh > s.h_min[idx] * 1.0001)
    ok = ~reject
    acc = idx[ok]
    th_before = s.th[acc]
    _accept(s, acc, ok, q, dth, hh, xx, md, sg)
    _next_length(cfg, s, idx, acc, ok, hh, turn, failed)
    s.retry[idx] = reject
    # Record the accepted steps.
    if acc.size:
        s.steps[acc] += 1
        s.rec.append(acc, s.travel, s.th, s.c, s.mode)
        _count_stalled(cfg, s, acc, hh[ok])
    if early is not None and acc.size:
        code = early.update(acc, s.c[acc], th_before, s.th[acc], s.travel[acc], hh[ok],
                            s.mode[acc], n_end[ok])
        stop = acc[code > 0]
        s.stopped[stop] = code[code > 0]


def _count_stalled(cfg: SimSettings, s: _State, acc: np.ndarray, hh: FloatArray) -> None:
    """Count the accepted steps of ``acc`` (lengths ``hh``) taken in a row at the shortest
    length; a push with ``max_stalled_steps`` of them stops as stalled (code 4)."""
    at_min = hh <= s.h_min[acc] * 1.0001
    s.stalled[acc] = np.where(at_min, s.stalled[acc] + 1, 0)
    stuck = acc[(s.stalled[acc] >= cfg.max_stalled_steps) & (s.stopped[acc] == 0)]
    s.stopped[stuck] = 4


def _step_length(b: _Batch, cfg: SimSettings, s: _State, idx: np.ndarray,
                 ) -> tuple[FloatArray, FloatArray]:
    """The contact normals at the start of the step and the step's length: without
    contact (stage 1) as far as the nearest gap, else the controlled length; at most a
    wiggle's step and the rest of the push distance."""
    if cfg.compiled:
        from ._qs_kernel import start_contacts

        gap, n_start = start_contacts(b, idx, s.c[idx], s.th[idx], s.travel[idx])
    else:
        now = _contacts(b, idx, s.c[idx], s.th[idx], s.travel[idx])
        gap, n_start = now.gap, now.n
    free = np.all(s.mode[idx] == _OFF, axis=1)
    reach = np.maximum(np.min(gap, axis=1), 0.0)
    hh = np.where(free & ~s.retry[idx],
                  np.clip(reach, cfg.approach_step * b.size[idx], s.h_max[idx]), s.h[idx])
    hh = np.minimum(np.minimum(hh, s.wig_h[idx]), b.dist[idx] - s.travel[idx])
    hh = np.maximum(hh, np.minimum(s.h_min[idx], b.dist[idx] - s.travel[idx]))
    return n_start, hh


def _begin_step(b: _Batch, cfg: SimSettings, s: _State, idx: np.ndarray, hh: FloatArray,
                ) -> tuple[_Step, np.ndarray, FloatArray, FloatArray, FloatArray,
                           FloatArray | None]:
    """The step of length ``hh`` for the pushes ``idx``: its data, the contact modes it
    starts with (contacts that it would close join in), the slip signs, the warm start,
    the last step's displacement, and for the compiled step its packed data
    (:func:`~pushplan.sim._qs_kernel.step_geometry`; None for the numpy step)."""
    t0 = s.travel[idx] / b.speed[idx]
    z = _wiggle_z(b, idx, t0, hh, cfg.wiggle_steps_per_cycle)
    # The second-order (BDF2) step where the modes stay and the last step exists.
    keep = (s.h_last[idx] > 0) & s.smooth[idx] & cfg.second_order
    omega = np.where(keep, hh / np.maximum(s.h_last[idx], 1e-300), 0.0)
    omega = np.minimum(omega, 2.0)
    dprev = s.x[idx, :3] * s.h_last[idx, None]
    st = _Step(b, idx, s.c[idx], s.th[idx], s.travel[idx], hh, z, cfg, dprev, omega,
               geometry=not cfg.compiled)
    rows = None
    if cfg.compiled:
        from ._qs_kernel import step_geometry

        rows = step_geometry(st)
    md = s.mode[idx].copy()
    sg = s.sigma[idx].copy()
    # Contacts that the step would close join in; the warm start is the last step's
    # solution scaled to this step.
    close = (md == _OFF) & (st.b < s.tiny[idx, None])
    new_mode = _joining(b.mu_c[idx, None], b.amp[idx, None] > 0)
    md = np.where(close, new_mode, md).astype(np.int8)
    # Warm start: the last two steps' solutions extrapolated to this step's midpoint.
    sm = s.smooth[idx] & np.all(md == s.mode[idx], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        lever = np.where(sm, (s.h_last[idx] + hh) / (s.h_last[idx] + s.h_prev[idx]), 0.0)
    xx = s.x[idx] + np.nan_to_num(lever)[:, None] * (s.x[idx] - s.x_prev[idx])
    xx[:, :3] *= hh[:, None]
    if cfg.compiled:
        from ._qs_kernel import start_guess

        start_guess(st, xx, md, ~sm)
    else:
        _start_guess(st, xx, md, ~sm)
    return st, md, sg, xx, dprev, rows


def _rest_without_contact(st: _Step, xx: FloatArray, md: np.ndarray, merit: FloatArray,
                          hh: FloatArray, h_min: FloatArray, dprev: FloatArray) -> None:
    """No finger in contact: no force, so the part's velocity is zero. Where Newton's
    method stalled on the kink of D at zero velocity at the shortest step (which would be
    taken all the same), take that exact solution instead (in place)."""
    loose = np.all(md == _OFF, axis=1) & (merit > FAILED_MERIT) & \
        (hh <= h_min * 1.0001)
    if loose.any():
        xx[loose] = 0.0
        xx[loose, :3] = (st.cb / st.ca)[loose, None] * dprev[loose]
        merit[loose] = 0.0


def _turn(dth: FloatArray, n_start: FloatArray, n_end: FloatArray, before: np.ndarray,
          after: np.ndarray) -> FloatArray:
    """How far the step turns: the part's turn ``dth`` or the turn of a contact normal
    that stays in contact (large only at a rounded vertex), whichever is larger."""
    cross = n_start[..., 0] * n_end[..., 1] - n_start[..., 1] * n_end[..., 0]
    dot = np.sum(n_start * n_end, axis=-1)
    was_on = (before != _OFF) & (after != _OFF)
    swing = np.where(was_on, np.abs(np.arctan2(cross, dot)), 0.0).max(axis=1)
    return np.asarray(np.maximum(np.abs(dth), swing))


def _accept(s: _State, acc: np.ndarray, ok: np.ndarray, q: FloatArray, dth: FloatArray,
            hh: FloatArray, xx: FloatArray, md: np.ndarray, sg: FloatArray) -> None:
    """Move the pushes ``acc`` (the rows ``ok`` of the step) on by their step."""
    s.c[acc] += q[ok, :2]
    s.th[acc] += dth[ok]
    s.travel[acc] += hh[ok]
    s.smooth[acc] = np.all(s.mode[acc] == md[ok], axis=1)
    s.mode[acc] = md[ok]
    s.sigma[acc] = sg[ok]
    xs = xx[ok].copy()
    xs[:, :3] /= hh[ok, None]
    s.x_prev[acc] = s.x[acc]
    s.x[acc] = xs
    s.h_prev[acc] = s.h_last[acc]
    s.h_last[acc] = hh[ok]


def _next_length(cfg: SimSettings, s: _State, idx: np.ndarray, acc: np.ndarray,
                 ok: np.ndarray, hh: FloatArray, turn: FloatArray, failed: np.ndarray,
                 ) -> None:
    """The next step's length of the pushes ``idx`` (after :func:`_accept`): steered to
    the rotation step, and to the largest change of the turning rate."""
    lim = cfg.max_rotation_step
    ratio = turn / lim
    with np.errstate(divide="ignore"):
        factor = np.where(ratio > 0, 0.8 / ratio, cfg.growth)
    # Error control: the turning rate may change by at most ``rate_change`` between
    # steps (relative, per step: k h for an exponential approach e^(−k s)), which bounds
    # the lag of the first-order step in the approach to rest. (x[:, 2] is L dθ/ds.)
    r_new = np.zeros(idx.size)
    r_old = np.zeros(idx.size)
    r_new[ok] = s.x[acc, 2]
    r_old[ok] = s.x_prev[acc, 2]
    hp = np.zeros(idx.size)
    hp[ok] = s.h_prev[acc]
    both = ok & (hp > 0)
    both[ok] &= s.smooth[acc]
    with np.errstate(divide="ignore", invalid="ignore"):
        # Rates below the settle tolerance per part size no longer matter.
        floor = 0.1 * cfg.settle_tolerance
        rel = np.where(both, np.abs(r_new - r_old) / np.maximum(np.abs(r_new), floor)
                       * 2.0 * hh / (hh + hp), 0.0)
        f_err = np.where(rel > 0, 0.9 * cfg.rate_change / rel, cfg.growth)
    factor = np.minimum(factor, f_err)
    factor = np.where(failed, 0.25, np.clip(factor, 0.1, cfg.growth))
    s.h[idx] = np.clip(hh * factor, s.h_min[idx], s.h_max[idx])


def _carry_on(b: _Batch, s: _State) -> None:
    """Carry the stopped pushes on to the push distance: a settled part moves with the
    tool, an escaped one stays; the records end with that pose."""
    done = np.flatnonzero((s.stopped == 1) | (s.stopped == 2))
    if done.size:
        rest = b.dist[done] - s.travel[done]
        moved = np.where(s.stopped[done] == 1, rest, 0.0)
        s.c[done] += moved[:, None] * b.u[done]
        s.travel[done] = b.dist[done]
        s.rec.append(done, s.travel, s.th, s.c, s.mode)
