"""The compiled form of the step of the quasi-static simulator (:mod:`pushplan.sim._qs_step`,
``docs/simulator.md``, "One step" and "The compiled step").

Per push, in compiled loops (numba, nopython, cached on disk), it does what the numpy
:func:`~pushplan.sim._qs_step._solve_modes` does for the pushes of a step: the contact
geometry at the end of the step (the nearest point of the rounded outline to each finger,
:func:`pushplan.polygon.nearest_on_boundary`), the residual of the equilibrium and its
exact 7 × 7 Jacobian, Newton's method with the cap on a step, the shortcut of the last
step, the backtracking line search (the longest of the step lengths 2^-1 … 2^-12 that
lowers the merit enough) and the stop on a vanishing step, then the active set's pivots
(:func:`~pushplan.sim._qs_contact._mode_changes`) for at most ``mode_iterations`` rounds;
and the warm start of :func:`~pushplan.sim._qs_step._start_guess`, the geometry at zero
displacement of :class:`~pushplan.sim._qs_step._Step` and the gaps and normals at the start
of the step of :func:`~pushplan.sim._qs_contact._contacts`.

The numpy step stays the reference (``SimSettings(compiled=False)``); the two agree to
rounding (``tests/sim/test_qs_kernel.py``). The contact geometry and the packed data are
in :mod:`pushplan.sim._qs_kernel_geometry`.
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry import FloatArray
from ._qs_contact import _OFF, _ON, _STICK
from ._qs_kernel_geometry import (
    _EPS,
    _G_A2,
    _G_B,
    _G_E,
    _G_FXN,
    _G_FXT,
    _G_G0,
    _G_G1,
    _G_G2,
    _G_GAP,
    _G_NX,
    _G_NY,
    _G_RBX,
    _G_RBY,
    _G_T2,
    _G_UN,
    _N_GEO,
    _R_CA,
    _R_CB,
    _R_DP,
    _R_EPS2,
    _R_H,
    _R_MUC,
    _R_MUS,
    _R_SINV,
    _R_SIZE,
    _R_WIG,
    _R_Z,
    _c,
    _compiled,
    _edge_scale,
    _geometry,
    _inlined,
    pack_rows,
    start_contacts,
    step_geometry,
)
from ._qs_step import LINE_SEARCH, MERIT_TOLERANCE, NEWTON_FINAL, _Step

__all__ = ["solve_modes", "start_guess", "start_contacts", "step_geometry", "pack_rows"]

def solve_modes(st: _Step, rows: FloatArray, x: FloatArray, mode: np.ndarray,
                sigma: FloatArray, newton_iterations: int, mode_iterations: int,
                tiny: FloatArray) -> tuple[FloatArray, FloatArray]:
    """:func:`~pushplan.sim._qs_step._solve_modes` compiled, with the packed scalars
    ``rows`` of :func:`step_geometry`: ``x`` (m, 7), ``mode`` (m, 2, int8) and ``sigma``
    (m, 2) are updated in place; returns the merit of each solution and the contact normals
    at the end of the step (m, 2, 2)."""
    m = x.shape[0]
    merit = np.zeros(m)
    n_end = np.zeros((m, 2, 2))
    xc, mc, sc = _c(x), np.ascontiguousarray(mode, dtype=np.int8), _c(sigma)
    _solve_rows(rows, _c(st.jx), _c(st.jy), _c(st.pw), _c(st.prb), _c(st.e_start),
                _c(st.e_vec), _c(st.e_len2), _c(st.e_normal), _c(st.e_normal0),
                _c(st.e_normal1), xc, mc, sc, _c(tiny), newton_iterations, mode_iterations,
                merit, n_end)
    if xc is not x:
        x[...] = xc
    if mc is not mode:
        mode[...] = mc
    if sc is not sigma:
        sigma[...] = sc
    return merit, n_end


def start_guess(st: _Step, x: FloatArray, mode: np.ndarray, fresh: np.ndarray) -> None:
    """:func:`~pushplan.sim._qs_step._start_guess` compiled (``x`` in place)."""
    xc = _c(x)
    _start_rows(_c(st.nx), _c(st.ny), _c(st.a2), _c(st.b), _c(st.h), _c(st.ux), _c(st.uy),
                xc, np.ascontiguousarray(mode, dtype=np.int8),
                np.ascontiguousarray(fresh, dtype=np.bool_))
    if xc is not x:
        x[...] = xc


@_compiled
def _solve_linear(a: FloatArray, r: FloatArray, lu: FloatArray, out: FloatArray) -> None:
    """``out`` = the solution of a·out = r: Gaussian elimination with partial pivoting, the
    least-squares solution where a pivot is exactly zero (a singular system)."""
    n = r.shape[0]
    for i in range(n):
        out[i] = r[i]
        for j in range(n):
            lu[i, j] = a[i, j]
    for c in range(n):
        p = c
        best = abs(lu[c, c])
        for i in range(c + 1, n):
            v = abs(lu[i, c])
            if v > best:
                best = v
                p = i
        if lu[p, c] == 0.0:
            sol = np.linalg.lstsq(np.ascontiguousarray(a), np.ascontiguousarray(r),
                                  n * _EPS)[0]
            for i in range(n):
                out[i] = sol[i]
            return
        if p != c:
            for j in range(n):
                tmp = lu[c, j]
                lu[c, j] = lu[p, j]
                lu[p, j] = tmp
            tmp = out[c]
            out[c] = out[p]
            out[p] = tmp
        piv = lu[c, c]
        for i in range(c + 1, n):
            f = lu[i, c] / piv
            if f != 0.0:
                for j in range(c + 1, n):
                    lu[i, j] -= f * lu[c, j]
                out[i] -= f * out[c]
    for c in range(n - 1, -1, -1):
        s = out[c]
        for j in range(c + 1, n):
            s -= lu[c, j] * out[j]
        out[c] = s / lu[c, c]


@_inlined
def _slips(q0: float, q1: float, q2: float, qe0: float, qe1: float, qe2: float, zf: float,
           wig: bool, sigma: FloatArray, geo: FloatArray, sl: FloatArray, sv_out: FloatArray,
           rho_s: FloatArray, fric: FloatArray, chi_z: FloatArray) -> None:
    """Per contact, the slip over the step (``sl``), the slip velocity × h (``sv_out``),
    sqrt(sv² + z²) (``rho_s``), the friction direction (the slip sign, or the wiggle's
    smooth law) and the vertical share of the wiggle's friction (``chi_z``)."""
    for k in range(2):
        nx, ny, t2, e = geo[_G_NX, k], geo[_G_NY, k], geo[_G_T2, k], geo[_G_E, k]
        sl[k] = -ny * q0 + nx * q1 + t2 * q2 - e
        sv = -ny * qe0 + nx * qe1 + t2 * qe2 - e
        sv_out[k] = sv
        rs = math.sqrt(sv * sv + zf * zf)
        rho_s[k] = rs
        if wig:
            fric[k] = sv / rs
            chi_z[k] = zf / rs
        else:
            fric[k] = sigma[k]
            chi_z[k] = 0.0


@_inlined
def _support(x: FloatArray, qe0: float, qe1: float, qe2: float, rd: FloatArray,
             jx: FloatArray, jy: FloatArray, pw: FloatArray, prb: FloatArray, geo: FloatArray,
             chi_z: FloatArray, res: FloatArray, jac: FloatArray) -> None:
    """The support's friction wrench for the velocity × h ``qe`` into ``res[:3]`` and its
    derivative into ``jac[:3, :3]`` (the rest of both zeroed): the first three rows of
    :meth:`~pushplan.sim._qs_step._Step.residual`, with the load shift of the wiggling
    fingers' vertical friction (:meth:`~pushplan.sim._qs_step._Step.weights`)."""
    ca = rd[_R_CA]
    mus = rd[_R_MUS]
    mu = rd[_R_MUC]
    wig = rd[_R_WIG] > 0.0
    shift_a = 0.0
    shift_bx = 0.0
    shift_by = 0.0
    if wig:
        fz0 = mu * max(x[3], 0.0) * chi_z[0]
        fz1 = mu * max(x[5], 0.0) * chi_z[1]
        shift_a = -(fz0 + fz1)
        mom_x = -(fz0 * geo[_G_RBX, 0] + fz1 * geo[_G_RBX, 1])
        mom_y = -(fz0 * geo[_G_RBY, 0] + fz1 * geo[_G_RBY, 1])
        shift_bx = rd[_R_SINV] * mom_x + rd[_R_SINV + 1] * mom_y
        shift_by = rd[_R_SINV + 2] * mom_x + rd[_R_SINV + 3] * mom_y
    for i in range(7):
        res[i] = 0.0
        for j in range(7):
            jac[i, j] = 0.0
    r0 = 0.0
    r1 = 0.0
    r2 = 0.0
    j00 = 0.0
    j01 = 0.0
    j11 = 0.0
    j02 = 0.0
    j12 = 0.0
    j22 = 0.0
    eps2 = rd[_R_EPS2]
    for i in range(pw.shape[0]):
        w = pw[i]
        if w == 0.0:
            continue
        if wig:
            shift = 1.0 + shift_a + shift_bx * prb[i, 0] + shift_by * prb[i, 1]
            w = w * max(shift, 0.0)
        w = w * mus
        jxi = jx[i]
        jyi = jy[i]
        vx = qe0 + qe2 * jxi
        vy = qe1 + qe2 * jyi
        rho = math.sqrt(vx * vx + vy * vy + eps2)
        wr = w / rho
        wux = wr * vx
        wuy = wr * vy
        r0 += wux
        r1 += wuy
        r2 += wux * jxi + wuy * jyi
        ux = vx / rho
        uy = vy / rho
        wa = wr * ca
        p11 = wa * (1.0 - ux * ux)
        p12 = -wa * ux * uy
        p22 = wa * (1.0 - uy * uy)
        h02 = p11 * jxi + p12 * jyi
        h12 = p12 * jxi + p22 * jyi
        j00 += p11
        j01 += p12
        j11 += p22
        j02 += h02
        j12 += h12
        j22 += h02 * jxi + h12 * jyi
    jac[0, 0] = j00
    jac[0, 1] = j01
    jac[1, 0] = j01
    jac[1, 1] = j11
    jac[0, 2] = j02
    jac[2, 0] = j02
    jac[1, 2] = j12
    jac[2, 1] = j12
    jac[2, 2] = j22
    res[0] = r0
    res[1] = r1
    res[2] = r2


@_inlined
def _slip_row(jac: FloatArray, cp: int, k: int, geo: FloatArray, q0: float, q1: float,
              q2: float, ca: float, scale: float, h: float, size: float) -> None:
    """Row ``cp`` of the Jacobian, columns 0-2, for a sticking contact k (``q`` the
    displacement, ``ca`` = ``scale`` = 1): ∂(slip)/∂q = T + (b·q + h û·n) g + (−n_x q₂/L,
    −n_y q₂/L, 0); for a wiggling one the same of the slip velocity (``q`` the velocity × h,
    ``ca`` its derivative, ``scale`` the smooth law's)."""
    nx, ny = geo[_G_NX, k], geo[_G_NY, k]
    a2, t2 = geo[_G_A2, k], geo[_G_T2, k]
    beta = -nx * q0 - ny * q1 - a2 * q2 + h * geo[_G_UN, k]
    q2l = q2 / size
    jac[cp, 0] = scale * (-ca * ny + beta * geo[_G_G0, k] - nx * q2l)
    jac[cp, 1] = scale * (ca * nx + beta * geo[_G_G1, k] - ny * q2l)
    jac[cp, 2] = scale * (ca * t2 + beta * geo[_G_G2, k])


@_inlined
def _residual(x: FloatArray, mode: np.ndarray, sigma: FloatArray, rd: FloatArray,
              jx: FloatArray, jy: FloatArray, pw: FloatArray, prb: FloatArray,
              geo: FloatArray, res: FloatArray, jac: FloatArray, sv_out: FloatArray,
              tmp: FloatArray) -> float:
    """:meth:`~pushplan.sim._qs_step._Step.residual` (with the Jacobian) and
    :meth:`~pushplan.sim._qs_step._Step.merit` of one push at ``x`` with the geometry
    ``geo`` there; the slip velocities (× h) into ``sv_out``, with the work array ``tmp``
    (4, 2). Returns the merit."""
    ca = rd[_R_CA]
    cb = rd[_R_CB]
    size = rd[_R_SIZE]
    h = rd[_R_H]
    mus = rd[_R_MUS]
    mu = rd[_R_MUC]
    wig = rd[_R_WIG] > 0.0
    q0, q1, q2 = x[0], x[1], x[2]
    qe0 = ca * q0 - cb * rd[_R_DP]
    qe1 = ca * q1 - cb * rd[_R_DP + 1]
    qe2 = ca * q2 - cb * rd[_R_DP + 2]
    zf = rd[_R_Z] if wig else 1.0
    # Per contact: slip, slip velocity, the friction direction and the vertical share.
    sl, rho_s, fric, chi_z = tmp[0], tmp[1], tmp[2], tmp[3]
    _slips(q0, q1, q2, qe0, qe1, qe2, zf, wig, sigma, geo, sl, sv_out, rho_s, fric, chi_z)
    _support(x, qe0, qe1, qe2, rd, jx, jy, pw, prb, geo, chi_z, res, jac)
    r0 = res[0]
    r1 = res[1]
    r2 = res[2]
    # The contacts.
    merit = 0.0
    for k in range(2):
        lam = x[3 + 2 * k]
        phi = x[4 + 2 * k]
        nx, ny = geo[_G_NX, k], geo[_G_NY, k]
        a2, t2 = geo[_G_A2, k], geo[_G_T2, k]
        g0, g1, g2 = geo[_G_G0, k], geo[_G_G1, k], geo[_G_G2, k]
        r0 += lam * nx + phi * ny
        r1 += lam * ny - phi * nx
        r2 += lam * a2 - phi * t2
        md = mode[k]
        off = md == _OFF
        st = md == _STICK
        on = md == _ON
        cl = 3 + 2 * k
        cp = 4 + 2 * k
        if off:
            res[cl] = lam
            res[cp] = phi
        else:
            res[cl] = nx * q0 + ny * q1 + a2 * q2 - geo[_G_B, k]
            res[cp] = sl[k] if st else phi + mu * lam * fric[k]
        # Geometric stiffness: c ⊗ g plus two terms of row 2.
        c0 = -lam * ny + phi * nx
        c1 = lam * nx + phi * ny
        c2 = (lam * geo[_G_FXT, k] + phi * geo[_G_FXN, k]) / size
        jac[0, 0] += c0 * g0
        jac[0, 1] += c0 * g1
        jac[0, 2] += c0 * g2
        jac[1, 0] += c1 * g0
        jac[1, 1] += c1 * g1
        jac[1, 2] += c1 * g2
        jac[2, 0] += c2 * g0 + c0 / size
        jac[2, 1] += c2 * g1 + c1 / size
        jac[2, 2] += c2 * g2
        jac[0, cl] = nx
        jac[1, cl] = ny
        jac[2, cl] = a2
        jac[0, cp] = ny
        jac[1, cp] = -nx
        jac[2, cp] = -t2
        nk = 0.0 if off else 1.0
        jac[cl, 0] = nk * nx
        jac[cl, 1] = nk * ny
        jac[cl, 2] = nk * a2
        jac[cl, cl] = 1.0 - nk
        if st:
            _slip_row(jac, cp, k, geo, q0, q1, q2, 1.0, 1.0, h, size)
        elif on and wig:
            # The same for the slip velocity T·qe − e, through the wiggle's smooth law.
            _slip_row(jac, cp, k, geo, qe0, qe1, qe2, ca, mu * lam * (zf * zf / rho_s[k] ** 3),
                      h, size)
        jac[cp, cl] = mu * fric[k] if on else 0.0
        jac[cp, cp] = 0.0 if st else 1.0
        # The merit: forces by μ_s, lengths by h.
        sn = mus if off else h
        stn = h if st else mus
        a = res[cl] / sn
        b = res[cp] / stn
        merit += a * a + b * b
    res[0] = r0
    res[1] = r1
    res[2] = r2
    a0 = r0 / mus
    a1 = r1 / mus
    a2_ = r2 / mus
    return float(a0 * a0 + a1 * a1 + a2_ * a2_ + merit)


@_compiled
def _solve_rows(rows: FloatArray, jx: FloatArray, jy: FloatArray, pw: FloatArray,
                prb: FloatArray, es: FloatArray, ev: FloatArray, el: FloatArray,
                en: FloatArray, en0: FloatArray, en1: FloatArray, x: FloatArray,
                mode: np.ndarray, sigma: FloatArray, tiny: FloatArray, newton_iterations: int,
                mode_iterations: int, merit: FloatArray, n_end: FloatArray) -> None:
    """The active-set rounds of Newton solves of every push (row) of a step, in place."""
    buf = _solve_buffers()
    for r in range(x.shape[0]):
        merit[r] = _solve_push(rows[r], jx[r], jy[r], pw[r], prb[r], es[r], ev[r], el[r],
                               en[r], en0[r], en1[r], x[r], mode[r], sigma[r], tiny[r],
                               newton_iterations, mode_iterations, n_end[r], buf)


@_compiled
def _solve_buffers() -> tuple[FloatArray, ...]:
    """The work arrays of :func:`_solve_push`: the contact geometry, residual, Jacobian and
    slip velocities of the current iterate and of a trial point, the trial point, the
    Newton step, the right-hand side, the elimination's matrix, the gaps, the slips and
    the residual's work array."""
    return (np.zeros((2, _N_GEO, 2)), np.zeros((2, 7)), np.zeros((2, 7, 7)), np.zeros((2, 2)),
            np.zeros(7), np.zeros(7), np.zeros(7), np.zeros((7, 7)), np.zeros(2), np.zeros(2),
            np.zeros((4, 2)))


@_compiled
def _solve_push(rd: FloatArray, jx: FloatArray, jy: FloatArray, pw: FloatArray,
                prb: FloatArray, es: FloatArray, ev: FloatArray, el: FloatArray,
                en: FloatArray, en0: FloatArray, en1: FloatArray, xr: FloatArray,
                md: np.ndarray, sg: FloatArray, tiny: float, newton_iterations: int,
                mode_iterations: int, n_end: FloatArray, buf: tuple[FloatArray, ...],
                ) -> float:
    """The active-set rounds of Newton solves of one push's step (packed scalars ``rd``),
    ``xr``, ``md``, ``sg`` in place and the contact normals at the end of the step into
    ``n_end`` (2, 2), with the work arrays ``buf`` (:func:`_solve_buffers`). Returns the
    merit of the solution."""
    geo, res, jac, sv, xt, dx, rhs, lu, gap, slip, tmp = buf
    scale = _edge_scale(es)
    h = rd[_R_H]
    f = 0.0
    for _ in range(mode_iterations):
        f, cur = _newton(xr, md, sg, rd, jx, jy, pw, prb, es, ev, el, en, en0, en1, scale,
                         newton_iterations, geo, res, jac, sv, xt, dx, rhs, lu, gap, slip, tmp)
        for k in range(2):
            n_end[k, 0] = geo[cur, _G_NX, k]
            n_end[k, 1] = geo[cur, _G_NY, k]
        if not _mode_changes(xr, md, sg, gap, slip, rd[_R_MUC], rd[_R_WIG] > 0.0, h, tiny):
            break
    return f


@_compiled
def _newton(x: FloatArray, mode: np.ndarray, sigma: FloatArray, rd: FloatArray,
            jx: FloatArray, jy: FloatArray, pw: FloatArray, prb: FloatArray, es: FloatArray,
            ev: FloatArray, el: FloatArray, en: FloatArray, en0: FloatArray, en1: FloatArray,
            scale: float, iterations: int, geo: FloatArray, res: FloatArray, jac: FloatArray,
            sv: FloatArray, xt: FloatArray, dx: FloatArray, rhs: FloatArray, lu: FloatArray,
            gap: FloatArray, slip: FloatArray, tmp: FloatArray) -> tuple[float, int]:
    """:meth:`~pushplan.sim._qs_step._Step.newton` of one push (``x`` in place; the gaps
    and slip velocities there into ``gap`` and ``slip``). Returns the merit and which of
    the buffers ``geo``, ``res``, ``jac`` holds the solution's."""
    h = rd[_R_H]
    ca = rd[_R_CA]
    cur = 0
    _geometry(x[0], x[1], x[2], rd, es, ev, el, en, en0, en1, scale, geo[0])
    f = _residual(x, mode, sigma, rd, jx, jy, pw, prb, geo[0], res[0], jac[0], sv[0], tmp)
    for k in range(2):
        gap[k] = geo[0, _G_GAP, k]
        slip[k] = sv[0, k]
    if not f > MERIT_TOLERANCE:
        return f, cur
    for _ in range(iterations):
        for i in range(7):
            rhs[i] = -res[cur, i]
        _solve_linear(jac[cur], rhs, lu, dx)
        # Keep a Newton step within a few step lengths.
        big = max(abs(dx[0]), abs(dx[1]), abs(dx[2])) / (4.0 * h)
        if big > 1.0:
            for i in range(7):
                dx[i] *= 1.0 / big
        if f < NEWTON_FINAL and big <= 1.0:
            # The last, quadratically convergent step: gaps and slips to first order.
            for i in range(7):
                x[i] += dx[i]
            g = geo[cur]
            for k in range(2):
                gap[k] -= g[_G_NX, k] * dx[0] + g[_G_NY, k] * dx[1] + g[_G_A2, k] * dx[2]
                slip[k] += (-g[_G_NY, k] * dx[0] + g[_G_NX, k] * dx[1]
                            + g[_G_T2, k] * dx[2]) * ca
            return 0.0, cur
        # The full step, else the line search: the longest of 2^-1 … 2^-LINE_SEARCH that
        # lowers the merit enough (t = 0: none).
        t = 0.0
        tr = 1 - cur
        for j in range(LINE_SEARCH + 1):
            ts = 0.5 ** j
            for i in range(7):
                xt[i] = x[i] + ts * dx[i]
            _geometry(xt[0], xt[1], xt[2], rd, es, ev, el, en, en0, en1, scale, geo[tr])
            ft = _residual(xt, mode, sigma, rd, jx, jy, pw, prb, geo[tr], res[tr], jac[tr],
                           sv[tr], tmp)
            if ft <= (1.0 - 1e-4 * ts) * f:
                t = ts
                for i in range(7):
                    x[i] = xt[i]
                f = ft
                cur = tr
                for k in range(2):
                    gap[k] = geo[cur, _G_GAP, k]
                    slip[k] = sv[cur, k]
                break
        small = max(abs(t * dx[0]), abs(t * dx[1]), abs(t * dx[2])) < 1e-12 * h
        if not f > MERIT_TOLERANCE or small:
            break
    return f, cur


@_compiled
def _mode_changes(x: FloatArray, mode: np.ndarray, sigma: FloatArray, gap: FloatArray,
                  slip: FloatArray, mu: float, wiggle: bool, h: float, tiny: float) -> bool:
    """:func:`~pushplan.sim._qs_contact._mode_changes` of one push: the modes and slip
    signs in place; whether a mode changed."""
    changed = False
    for k in range(2):
        lam = x[3 + 2 * k]
        phi = x[4 + 2 * k]
        md = mode[k]
        lam_pos = lam if not lam < 0.0 else 0.0
        join = md == _OFF and gap[k] < -tiny
        leave = md != _OFF and lam < -1e-12
        slips = md == _STICK and abs(phi) > mu * lam_pos * (1 + 1e-9) + 1e-14
        sticks = md == _ON and mu > 0 and not wiggle and sigma[k] * slip[k] < -1e-12 * h
        new = md
        if join:
            new = (_ON if wiggle else _STICK) if mu > 0 else _ON
        if leave:
            new = _OFF
        if slips:
            new = _ON
            sigma[k] = -1.0 if phi > 0 else 1.0
        if sticks:
            new = _STICK
        if new != md:
            mode[k] = new
            changed = True
    return changed


@_compiled
def _start_rows(nx: FloatArray, ny: FloatArray, a2: FloatArray, b: FloatArray, h: FloatArray,
                ux: FloatArray, uy: FloatArray, x: FloatArray, mode: np.ndarray,
                fresh: np.ndarray) -> None:
    """The warm start of :func:`~pushplan.sim._qs_step._start_guess` for every push."""
    buf = _start_buffers()
    for r in range(x.shape[0]):
        _start_push(nx[r], ny[r], a2[r], b[r], h[r], ux[r], uy[r], x[r], mode[r], fresh[r],
                    buf)


@_compiled
def _start_buffers() -> tuple[FloatArray, ...]:
    """The work arrays of :func:`_start_push`: the active rows, their Gram matrix, the
    right-hand side, the solution, the elimination's matrix and the motion with the tool."""
    return (np.zeros((2, 3)), np.zeros((2, 2)), np.zeros(2), np.zeros(2), np.zeros((2, 2)),
            np.zeros(3))


@_compiled
def _start_push(nx: FloatArray, ny: FloatArray, a2: FloatArray, b: FloatArray, h: float,
                ux: float, uy: float, x: FloatArray, mode: np.ndarray, fresh: bool,
                buf: tuple[FloatArray, ...]) -> None:
    """The warm start of :func:`~pushplan.sim._qs_step._start_guess` for one push (the
    contact geometry ``nx`` … ``b`` (2,), ``x`` (7,) in place), with the work arrays
    ``buf`` (:func:`_start_buffers`)."""
    a, aat, rhs, y, lu, base = buf
    on0 = mode[0] != _OFF
    on1 = mode[1] != _OFF
    if not (on0 or on1):
        return
    still = max(abs(x[0]), abs(x[1]), abs(x[2])) < 1e-3 * h
    if not (still or fresh):
        return
    base[0] = h * ux
    base[1] = h * uy
    base[2] = 0.0
    for k in range(2):
        on = 1.0 if mode[k] != _OFF else 0.0
        a[k, 0] = nx[k] * on
        a[k, 1] = ny[k] * on
        a[k, 2] = a2[k] * on
        rhs[k] = b[k] * on - (a[k, 0] * base[0] + a[k, 1] * base[1] + a[k, 2] * base[2])
    for k in range(2):
        for m in range(2):
            aat[k, m] = a[k, 0] * a[m, 0] + a[k, 1] * a[m, 1] + a[k, 2] * a[m, 2]
        if mode[k] == _OFF:
            aat[k, k] += 1.0
    _solve_linear(aat, rhs, lu, y)
    for i in range(3):
        x[i] = base[i] + a[0, i] * y[0] + a[1, i] * y[1]
