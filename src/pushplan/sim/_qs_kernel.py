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
rounding (``tests/sim/test_qs_kernel.py``). The data are those gathered by
:class:`~pushplan.sim._qs_step._Step`: the per-push scalars packed into one (m, 28) array
(the columns ``_R_*``), the pressure points (m, K) and the edges (m, E) as they are.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, TypeVar, cast

import numpy as np
from numba import njit

from ..geometry import FloatArray
from ._qs_contact import _OFF, _ON, _STICK
from ._qs_model import _Batch, _fingers_world
from ._qs_step import LINE_SEARCH, MERIT_TOLERANCE, NEWTON_FINAL, _Step

_F = TypeVar("_F", bound=Callable[..., Any])


def _compiled(fn: _F) -> _F:
    """``fn`` compiled in nopython mode, the machine code cached beside the module."""
    return cast(_F, njit(cache=True)(fn))


# The columns of the packed per-push scalars.
_R_CA, _R_CB, _R_SIZE, _R_TH, _R_H, _R_MUS, _R_MUC, _R_WIG, _R_Z, _R_EPS2 = range(10)
_R_UX, _R_UY, _R_RG, _R_DP, _R_C, _R_FW, _R_COM, _R_SINV = 10, 11, 12, 13, 16, 18, 22, 24
_N_ROW = 28

# The rows of the contact geometry of one push, (15, 2): per contact k (axis 1) the
# normal, A₂ and T₂, (f − c) × n and (f − c) × t, the gap at the end of the step, the
# contact point (body frame, from the CoM), b, û·n, the tool's slip term e, and g.
_G_NX, _G_NY, _G_A2, _G_T2, _G_FXN, _G_FXT, _G_GAP, _G_RBX, _G_RBY = range(9)
_G_B, _G_UN, _G_E, _G_G0, _G_G1, _G_G2 = range(9, 15)
_N_GEO = 15

#: The machine epsilon: ``rcond`` of the least-squares fallback is numpy's default, n ε.
_EPS = 2.220446049250313e-16


def pack_rows(st: _Step) -> FloatArray:
    """The per-push scalars of the step ``st`` as one contiguous (m, 28) array."""
    m = st.size.shape[0]
    out = np.empty((m, _N_ROW))
    for col, arr in ((_R_CA, st.ca), (_R_CB, st.cb), (_R_SIZE, st.size), (_R_TH, st.th),
                     (_R_H, st.h), (_R_MUS, st.mu_s), (_R_MUC, st.mu_c), (_R_WIG, st.wiggle),
                     (_R_Z, st.z), (_R_EPS2, st.eps2), (_R_UX, st.ux), (_R_UY, st.uy),
                     (_R_RG, st.rgeom)):
        out[:, col] = arr
    out[:, _R_DP:_R_DP + 3] = st.dprev
    out[:, _R_C:_R_C + 2] = st.c
    out[:, _R_FW:_R_FW + 4] = st.fw.reshape(m, 4)
    out[:, _R_COM:_R_COM + 2] = st.com_b
    out[:, _R_SINV:_R_SINV + 4] = st.s_inv.reshape(m, 4)
    return out


def _c(a: np.ndarray) -> FloatArray:
    return np.ascontiguousarray(a, dtype=float)


def step_geometry(st: _Step) -> FloatArray:
    """:meth:`~pushplan.sim._qs_step._Step.geometry` at zero displacement compiled (the
    attributes of ``st`` set as by it); returns the packed scalars (:func:`pack_rows`) for
    :func:`solve_modes`."""
    rows = pack_rows(st)
    geo = np.empty((rows.shape[0], _N_GEO, 2))
    _geometry_rows(rows, _c(st.e_start), _c(st.e_vec), _c(st.e_len2), _c(st.e_normal),
                   _c(st.e_normal0), _c(st.e_normal1), geo)
    st.nx, st.ny = geo[:, _G_NX], geo[:, _G_NY]
    st.a2, st.t2 = geo[:, _G_A2], geo[:, _G_T2]
    st.fxn, st.fxt = geo[:, _G_FXN], geo[:, _G_FXT]
    st.gap_end = geo[:, _G_GAP]
    st.rbx, st.rby = geo[:, _G_RBX], geo[:, _G_RBY]
    st.b, st.un, st.e = geo[:, _G_B], geo[:, _G_UN], geo[:, _G_E]
    st.g0, st.g1, st.g2 = geo[:, _G_G0], geo[:, _G_G1], geo[:, _G_G2]
    return rows


def start_contacts(b: _Batch, idx: np.ndarray, c: FloatArray, th: FloatArray,
                   travel: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The gaps (m, 2) and world normals (m, 2, 2) of
    :func:`~pushplan.sim._qs_contact._contacts` compiled."""
    fw = _fingers_world(b, idx, travel)
    ed = b.edges
    m = idx.size
    gap = np.empty((m, 2))
    nrm = np.empty((m, 2, 2))
    _contact_rows(_c(fw), _c(c), _c(th), _c(b.com_b[idx]), _c(b.radius_geom[idx]),
                  _c(ed.start[idx]), _c(ed.vec[idx]), _c(ed.length2[idx]), _c(ed.normal[idx]),
                  _c(ed.normal0[idx]), _c(ed.normal1[idx]), gap, nrm)
    return gap, nrm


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


@_compiled
def _nearest(px: float, py: float, start: FloatArray, vec: FloatArray, len2: FloatArray,
             normal: FloatArray, normal0: FloatArray, normal1: FloatArray, scale: float,
             ) -> tuple[float, float, float, float, float, bool]:
    """:func:`~pushplan.polygon.nearest_on_boundary` for one point: the signed distance,
    the nearest point, the outward normal there and whether it is at a vertex."""
    best = np.inf
    k = 0
    tk = 0.0
    ddx = 0.0
    ddy = 0.0
    for j in range(len2.shape[0]):
        ee = len2[j]
        if not ee > 0.0:
            continue
        rx = px - start[j, 0]
        ry = py - start[j, 1]
        t = (rx * vec[j, 0] + ry * vec[j, 1]) / ee
        if t != t:
            t = 0.0
        if t < 0.0:
            t = 0.0
        elif t > 1.0:
            t = 1.0
        dx = rx - t * vec[j, 0]
        dy = ry - t * vec[j, 1]
        d2 = dx * dx + dy * dy
        if d2 < best or d2 != d2:
            best, k, tk, ddx, ddy = d2, j, t, dx, dy
            if d2 != d2:
                break
    dist = math.sqrt(best)
    if tk <= 0.0:
        sx, sy = normal0[k, 0], normal0[k, 1]
    elif tk >= 1.0:
        sx, sy = normal1[k, 0], normal1[k, 1]
    else:
        sx, sy = normal[k, 0], normal[k, 1]
    sign = 1.0 if ddx * sx + ddy * sy >= 0.0 else -1.0
    on_edge = dist <= 1e-12 * max(scale, 1.0)
    if on_edge:
        nbx, nby = normal[k, 0], normal[k, 1]
    else:
        nbx = sign * ddx / dist
        nby = sign * ddy / dist
    vert = (tk <= 0.0 or tk >= 1.0) and not on_edge
    return sign * dist, px - ddx, py - ddy, nbx, nby, vert


@_compiled
def _geometry(q0: float, q1: float, q2: float, rd: FloatArray, es: FloatArray,
              ev: FloatArray, el: FloatArray, en: FloatArray, en0: FloatArray,
              en1: FloatArray, scale: float, geo: FloatArray) -> None:
    """:meth:`~pushplan.sim._qs_step._Step.geometry` of one push into ``geo`` (15, 2)."""
    size = rd[_R_SIZE]
    th_end = rd[_R_TH] + q2 / size
    cs = math.cos(th_end)
    sn = math.sin(th_end)
    com0 = rd[_R_COM]
    com1 = rd[_R_COM + 1]
    ux = rd[_R_UX]
    uy = rd[_R_UY]
    h = rd[_R_H]
    for k in range(2):
        dx = rd[_R_FW + 2 * k] - (rd[_R_C] + q0)
        dy = rd[_R_FW + 2 * k + 1] - (rd[_R_C + 1] + q1)
        pbx = cs * dx + sn * dy + com0
        pby = -sn * dx + cs * dy + com1
        sd, nearx, neary, nbx, nby, vert = _nearest(pbx, pby, es, ev, el, en, en0, en1,
                                                     scale)
        nx = cs * nbx - sn * nby
        ny = sn * nbx + cs * nby
        rbx = nearx - com0
        rby = neary - com1
        rx = cs * rbx - sn * rby
        ry = sn * rbx + cs * rby
        fxn = dx * ny - dy * nx
        fxt = dx * nx + dy * ny
        gap = sd - rd[_R_RG]
        a2 = fxn / size
        geo[_G_NX, k] = nx
        geo[_G_NY, k] = ny
        geo[_G_A2, k] = a2
        geo[_G_T2, k] = (fxt - sd) / size
        geo[_G_FXN, k] = fxn
        geo[_G_FXT, k] = fxt
        geo[_G_GAP, k] = gap
        geo[_G_RBX, k] = rbx
        geo[_G_RBY, k] = rby
        geo[_G_B, k] = gap + nx * q0 + ny * q1 + a2 * q2
        geo[_G_UN, k] = ux * nx + uy * ny
        geo[_G_E, k] = h * (-ux * ny + uy * nx)
        if vert:
            lim = 1e-12 * size
            inv_rho = 1.0 / (sd if not sd < lim else lim)
            kxr_t = (ry * ny + rx * nx) / size
            geo[_G_G2, k] = -kxr_t * inv_rho
        else:
            inv_rho = 0.0
            geo[_G_G2, k] = 1.0 / size
        geo[_G_G0, k] = ny * inv_rho
        geo[_G_G1, k] = -nx * inv_rho


@_compiled
def _edge_scale(es: FloatArray) -> float:
    """The largest |coordinate| of a polygon's vertices (``nearest_on_boundary``'s scale)."""
    scale = 0.0
    for j in range(es.shape[0]):
        scale = max(scale, abs(es[j, 0]), abs(es[j, 1]))
    return scale


@_compiled
def _geometry_rows(rows: FloatArray, es: FloatArray, ev: FloatArray, el: FloatArray,
                   en: FloatArray, en0: FloatArray, en1: FloatArray, geo: FloatArray,
                   ) -> None:
    """:func:`_geometry` at zero displacement of every push into ``geo`` (m, 15, 2)."""
    for r in range(rows.shape[0]):
        _geometry(0.0, 0.0, 0.0, rows[r], es[r], ev[r], el[r], en[r], en0[r], en1[r],
                  _edge_scale(es[r]), geo[r])


@_compiled
def _contact_rows(fw: FloatArray, c: FloatArray, th: FloatArray, com_b: FloatArray,
                  radius: FloatArray, es: FloatArray, ev: FloatArray, el: FloatArray,
                  en: FloatArray, en0: FloatArray, en1: FloatArray, gap: FloatArray,
                  nrm: FloatArray) -> None:
    """The gaps and world normals of the fingers ``fw`` (m, 2, 2) against the parts at
    (c, θ)."""
    for r in range(fw.shape[0]):
        cs = math.cos(th[r])
        sn = math.sin(th[r])
        scale = _edge_scale(es[r])
        for k in range(2):
            dx = fw[r, k, 0] - c[r, 0]
            dy = fw[r, k, 1] - c[r, 1]
            pbx = cs * dx + sn * dy + com_b[r, 0]
            pby = -sn * dx + cs * dy + com_b[r, 1]
            sd, _, _, nbx, nby, _ = _nearest(pbx, pby, es[r], ev[r], el[r], en[r], en0[r],
                                             en1[r], scale)
            gap[r, k] = sd - radius[r]
            nrm[r, k, 0] = cs * nbx - sn * nby
            nrm[r, k, 1] = sn * nbx + cs * nby


@_compiled
def _residual(x: FloatArray, mode: np.ndarray, sigma: FloatArray, rd: FloatArray,
              jx: FloatArray, jy: FloatArray, pw: FloatArray, prb: FloatArray,
              geo: FloatArray, res: FloatArray, jac: FloatArray, sv_out: FloatArray,
              ) -> float:
    """:meth:`~pushplan.sim._qs_step._Step.residual` (with the Jacobian) and
    :meth:`~pushplan.sim._qs_step._Step.merit` of one push at ``x`` with the geometry
    ``geo`` there; the slip velocities (× h) into ``sv_out``. Returns the merit."""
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
    sl = np.empty(2)
    rho_s = np.empty(2)
    fric = np.empty(2)
    chi_z = np.empty(2)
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
    # The load shift of the fingers' vertical friction (wiggle only).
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
    # The support.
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
            # ∂(slip)/∂q = T + (b·q + h û·n) g + (−n_x q₂/L, −n_y q₂/L, 0).
            beta = -nx * q0 - ny * q1 - a2 * q2 + h * geo[_G_UN, k]
            q2l = q2 / size
            jac[cp, 0] = -ny + beta * g0 - nx * q2l
            jac[cp, 1] = nx + beta * g1 - ny * q2l
            jac[cp, 2] = t2 + beta * g2
        elif on and wig:
            # The same for the slip velocity T·qe − e, through the wiggle's smooth law.
            beta_v = -nx * qe0 - ny * qe1 - a2 * qe2 + h * geo[_G_UN, k]
            qe2l = qe2 / size
            tv = mu * lam * (zf * zf / rho_s[k] ** 3)
            jac[cp, 0] = tv * (-ca * ny + beta_v * g0 - nx * qe2l)
            jac[cp, 1] = tv * (ca * nx + beta_v * g1 - ny * qe2l)
            jac[cp, 2] = tv * (ca * t2 + beta_v * g2)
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
    geo = np.zeros((2, _N_GEO, 2))  # the current iterate's and a trial point's
    res = np.zeros((2, 7))
    jac = np.zeros((2, 7, 7))
    sv = np.zeros((2, 2))
    xt = np.zeros(7)
    dx = np.zeros(7)
    rhs = np.zeros(7)
    lu = np.zeros((7, 7))
    gap = np.zeros(2)
    slip = np.zeros(2)
    for r in range(x.shape[0]):
        rd = rows[r]
        scale = _edge_scale(es[r])
        h = rd[_R_H]
        xr = x[r]
        md = mode[r]
        sg = sigma[r]
        for _ in range(mode_iterations):
            f, cur = _newton(xr, md, sg, rd, jx[r], jy[r], pw[r], prb[r], es[r], ev[r],
                             el[r], en[r], en0[r], en1[r], scale, newton_iterations, geo,
                             res, jac, sv, xt, dx, rhs, lu, gap, slip)
            merit[r] = f
            for k in range(2):
                n_end[r, k, 0] = geo[cur, _G_NX, k]
                n_end[r, k, 1] = geo[cur, _G_NY, k]
            if not _mode_changes(xr, md, sg, gap, slip, rd[_R_MUC], rd[_R_WIG] > 0.0, h,
                                 tiny[r]):
                break


@_compiled
def _newton(x: FloatArray, mode: np.ndarray, sigma: FloatArray, rd: FloatArray,
            jx: FloatArray, jy: FloatArray, pw: FloatArray, prb: FloatArray, es: FloatArray,
            ev: FloatArray, el: FloatArray, en: FloatArray, en0: FloatArray, en1: FloatArray,
            scale: float, iterations: int, geo: FloatArray, res: FloatArray, jac: FloatArray,
            sv: FloatArray, xt: FloatArray, dx: FloatArray, rhs: FloatArray, lu: FloatArray,
            gap: FloatArray, slip: FloatArray) -> tuple[float, int]:
    """:meth:`~pushplan.sim._qs_step._Step.newton` of one push (``x`` in place; the gaps
    and slip velocities there into ``gap`` and ``slip``). Returns the merit and which of
    the buffers ``geo``, ``res``, ``jac`` holds the solution's."""
    h = rd[_R_H]
    ca = rd[_R_CA]
    cur = 0
    _geometry(x[0], x[1], x[2], rd, es, ev, el, en, en0, en1, scale, geo[0])
    f = _residual(x, mode, sigma, rd, jx, jy, pw, prb, geo[0], res[0], jac[0], sv[0])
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
                           sv[tr])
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
    a = np.zeros((2, 3))
    aat = np.zeros((2, 2))
    rhs = np.zeros(2)
    y = np.zeros(2)
    lu = np.zeros((2, 2))
    base = np.zeros(3)
    for r in range(x.shape[0]):
        on0 = mode[r, 0] != _OFF
        on1 = mode[r, 1] != _OFF
        if not (on0 or on1):
            continue
        still = max(abs(x[r, 0]), abs(x[r, 1]), abs(x[r, 2])) < 1e-3 * h[r]
        if not (still or fresh[r]):
            continue
        base[0] = h[r] * ux[r]
        base[1] = h[r] * uy[r]
        base[2] = 0.0
        for k in range(2):
            on = 1.0 if mode[r, k] != _OFF else 0.0
            a[k, 0] = nx[r, k] * on
            a[k, 1] = ny[r, k] * on
            a[k, 2] = a2[r, k] * on
            rhs[k] = b[r, k] * on - (a[k, 0] * base[0] + a[k, 1] * base[1]
                                     + a[k, 2] * base[2])
        for k in range(2):
            for m in range(2):
                aat[k, m] = a[k, 0] * a[m, 0] + a[k, 1] * a[m, 1] + a[k, 2] * a[m, 2]
            if mode[r, k] == _OFF:
                aat[k, k] += 1.0
        _solve_linear(aat, rhs, lu, y)
        for i in range(3):
            x[r, i] = base[i] + a[0, i] * y[0] + a[1, i] * y[1]
