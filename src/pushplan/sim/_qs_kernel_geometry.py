"""The contact geometry of the compiled step (:mod:`pushplan.sim._qs_kernel`): the per-push
data of a step packed for the kernel, the nearest point of the rounded outline to each finger
(:func:`pushplan.polygon.nearest_on_boundary`), the contact geometry at the end of the step
(:meth:`pushplan.sim._qs_step._Step.geometry`) and the gaps and normals at its start
(:func:`pushplan.sim._qs_contact._contacts`), compiled with numba (``docs/simulator.md``,
"The compiled step").

The data are those gathered by :class:`~pushplan.sim._qs_step._Step`: the per-push scalars
packed into one (m, 28) array (the columns ``_R_*``), the pressure points (m, K) and the
edges (m, E) as they are.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, TypeVar, cast

import numpy as np
from numba import njit

from ..geometry import FloatArray
from ._qs_model import _Batch, _fingers_world
from ._qs_step import _Step

_F = TypeVar("_F", bound=Callable[..., Any])


def _compiled(fn: _F) -> _F:
    """``fn`` compiled in nopython mode, the machine code cached beside the module, with
    numpy's error model: a float division is the IEEE one (no test for a zero divisor, which
    Python's model makes before every division to raise ``ZeroDivisionError``); the results
    are bitwise the same, 3–5 % faster (``docs/simulator.md``, "The compiled step")."""
    return cast(_F, njit(cache=True, error_model="numpy")(fn))


def _inlined(fn: _F) -> _F:
    """:func:`_compiled`, and inlined into its callers by numba (no call, no reference
    counts of the arrays passed): for the small functions that every Newton iteration
    calls — the contact geometry and the residual. Bitwise the same, 11–13 % faster a
    check, 15–25 % longer to compile (``docs/simulator.md``, "The compiled step")."""
    return cast(_F, njit(cache=True, error_model="numpy", inline="always")(fn))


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


@_inlined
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


@_inlined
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


@_inlined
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
        _contact_push(fw[r], c[r, 0], c[r, 1], th[r], com_b[r, 0], com_b[r, 1], radius[r],
                      es[r], ev[r], el[r], en[r], en0[r], en1[r], gap[r], nrm[r])


@_inlined
def _contact_push(fw: FloatArray, cx: float, cy: float, th: float, com_x: float,
                  com_y: float, radius: float, es: FloatArray, ev: FloatArray,
                  el: FloatArray, en: FloatArray, en0: FloatArray, en1: FloatArray,
                  gap: FloatArray, nrm: FloatArray) -> None:
    """The gaps (2,) and world normals (2, 2) of the fingers ``fw`` (2, 2) against one part
    at (c, θ) (its CoM ``com`` in the body frame, the rounded finger's ``radius``)."""
    cs = math.cos(th)
    sn = math.sin(th)
    scale = _edge_scale(es)
    for k in range(2):
        dx = fw[k, 0] - cx
        dy = fw[k, 1] - cy
        pbx = cs * dx + sn * dy + com_x
        pby = -sn * dx + cs * dy + com_y
        sd, _, _, nbx, nby, _ = _nearest(pbx, pby, es, ev, el, en, en0, en1, scale)
        gap[k] = sd - radius
        nrm[k, 0] = cs * nbx - sn * nby
        nrm[k, 1] = sn * nbx + cs * nby
