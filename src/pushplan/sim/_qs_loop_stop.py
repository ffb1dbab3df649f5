"""The data of the compiled loop (:mod:`pushplan.sim._qs_loop`) and its early stop: the
static scalars of M pushes packed into one array, the layout of a push's state between
steps, the fingers' centres, and the stop tests of
:class:`~pushplan.sim._qs_stop._EarlyStop` for one push (settled, escaped), compiled with
numba (``docs/simulator.md``, "Early stop" and "The compiled step").
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry import FloatArray
from ._qs_contact import _OFF
from ._qs_kernel_geometry import _compiled, _inlined
from ._qs_model import _Batch
from ._qs_stop import ESCAPE_MARGIN, NONPARALLEL, TAIL_FRACTION

# The columns of the packed static scalars of a push (``pack_pushes``): its size, push
# distance, support and finger friction, the rounded finger's radius, the push direction,
# the CoM (body frame), the tool's start pose, the fingers (tool frame), the inverse second
# moment of the pressure, and the part's CoM and orientation at the start.
_P_SIZE, _P_DIST, _P_MUS, _P_MUC, _P_RG, _P_UX, _P_UY, _P_COM, _P_TOOL = 0, 1, 2, 3, 4, 5, 6, 7, 9
_P_FING, _P_SINV, _P_C0, _P_TH0 = 12, 16, 20, 22
_N_P = 23

# A push's state between steps (besides its last two solutions, modes, slip signs and the
# early stop's checkpoints): CoM, orientation, travel, the next step's length, the last
# two lengths, whether the last two steps had the same modes, whether the step is a repeat,
# the stall count, the accepted steps, the stop code, the early stop's next checkpoint and
# count, and the push's tiny length, shortest and longest step.
_S_C, _S_TH, _S_TRAVEL, _S_H, _S_HLAST, _S_HPREV, _S_SMOOTH, _S_RETRY = 0, 2, 3, 4, 5, 6, 7, 8
_S_STALLED, _S_STEPS, _S_STOPPED, _S_NEXT, _S_COUNT, _S_TINY, _S_HMIN = range(9, 16)
_S_HMAX = 16
_N_S = 17


def pack_pushes(b: _Batch) -> FloatArray:
    """The static scalars of the pushes of ``b`` as one contiguous (M, 23) array."""
    out = np.empty((b.m, _N_P))
    for col, arr in ((_P_SIZE, b.size), (_P_DIST, b.dist), (_P_MUS, b.mu_s),
                     (_P_MUC, b.mu_c), (_P_RG, b.radius_geom), (_P_UX, b.u[:, 0]),
                     (_P_UY, b.u[:, 1]), (_P_TH0, b.theta0)):
        out[:, col] = arr
    out[:, _P_COM:_P_COM + 2] = b.com_b
    out[:, _P_TOOL:_P_TOOL + 3] = b.tool
    out[:, _P_FING:_P_FING + 4] = b.fingers.reshape(b.m, 4)
    out[:, _P_SINV:_P_SINV + 4] = b.s_inv.reshape(b.m, 4)
    out[:, _P_C0:_P_C0 + 2] = b.c0
    return out


@_inlined
def _fingers(sc: FloatArray, travel: float, out: FloatArray) -> None:
    """The centres of fingers N and M in the world (x_N, y_N, x_M, y_M into ``out``) after
    the tool of the push with the scalars ``sc`` has travelled ``travel``
    (:func:`~pushplan.sim._qs_model._fingers_world`)."""
    cs = math.cos(sc[_P_TOOL + 2])
    sn = math.sin(sc[_P_TOOL + 2])
    for k in range(2):
        fx = sc[_P_FING + 2 * k]
        fy = sc[_P_FING + 2 * k + 1]
        out[2 * k] = (cs * fx - sn * fy) + sc[_P_TOOL] + travel * sc[_P_UX]
        out[2 * k + 1] = (sn * fx + cs * fy) + sc[_P_TOOL + 1] + travel * sc[_P_UY]


@_compiled
def _settled_or_escaped(sc: FloatArray, es: FloatArray, ev: FloatArray, tol: float,
                        s: FloatArray, th0: float, h: float, mode: np.ndarray,
                        normal: FloatArray, cp: FloatArray) -> float:
    """:meth:`~pushplan.sim._qs_stop._EarlyStop.update` of the push with the scalars
    ``sc`` and the edges ``es``, ``ev`` after an accepted step of length ``h``
    (orientation ``th0`` before it; its state ``s``, modes and contact normals (2, 2) after
    it; the orientation at the last five checkpoints ``cp``, in place): the stop code (0
    to go on, 1 settled, 2 escaped)."""
    cross = normal[0, 0] * normal[1, 1] - normal[0, 1] * normal[1, 0]
    both = mode[0] != _OFF and mode[1] != _OFF and abs(cross) >= NONPARALLEL
    quarter = 0.25 * sc[_P_SIZE]
    travel = s[_S_TRAVEL]
    th = s[_S_TH]
    if not both:
        s[_S_COUNT] = 0.0
        s[_S_NEXT] = np.inf
        if mode[0] == _OFF and mode[1] == _OFF and _escaped(sc, es, ev, s):
            return 2.0
        return 0.0
    if s[_S_COUNT] == 0.0:
        cp[4] = th
        s[_S_COUNT] = 1.0
        s[_S_NEXT] = travel + quarter
        return 0.0
    if not travel >= s[_S_NEXT]:
        return 0.0
    # A checkpoint passed: the orientation there, interpolated inside the step.
    s0 = travel - h
    mark = s[_S_NEXT]
    f = min(max((mark - s0) / max(travel - s0, 1e-300), 0.0), 1.0)
    for i in range(4):
        cp[i] = cp[i + 1]
    cp[4] = th0 + f * (th - th0)
    s[_S_COUNT] += 1.0
    s[_S_NEXT] = mark + quarter
    a1 = cp[3] - cp[2]
    a2 = cp[4] - cp[3]
    left = max(sc[_P_DIST] - travel, 0.0) / quarter
    geo = np.inf
    if a1 * a2 > 0 and abs(a2) < abs(a1):
        rho = a2 / a1
        geo = rho / (1.0 - rho)
    tail = abs(a2) * min(geo, left)
    if s[_S_COUNT] >= 5 and abs(cp[4] - cp[0]) < tol and tail <= TAIL_FRACTION * tol:
        return 1.0
    return 0.0


@_compiled
def _escaped(sc: FloatArray, es: FloatArray, ev: FloatArray, s: FloatArray) -> bool:
    """:meth:`~pushplan.sim._qs_stop._EarlyStop._escaped` of the push with the scalars
    ``sc`` and the edges ``es``, ``ev``: whether neither finger's path along the push meets
    the part any more."""
    cs = math.cos(s[_S_TH])
    sn = math.sin(s[_S_TH])
    ux = sc[_P_UX]
    uy = sc[_P_UY]
    f = np.empty(4)
    _fingers(sc, s[_S_TRAVEL], f)
    rad = sc[_P_RG] + ESCAPE_MARGIN * sc[_P_SIZE]
    for k in range(2):
        for j in range(es.shape[0]):
            sx = es[j, 0] - sc[_P_COM]
            sy = es[j, 1] - sc[_P_COM + 1]
            ex = cs * ev[j, 0] - sn * ev[j, 1]
            ey = sn * ev[j, 0] + cs * ev[j, 1]
            d0 = s[_S_C] + (cs * sx - sn * sy) - f[2 * k]
            d1 = s[_S_C + 1] + (sn * sx + cs * sy) - f[2 * k + 1]
            a0 = d0 * ux + d1 * uy  # along the push
            p0 = -d0 * uy + d1 * ux  # across it
            ea = ex * ux + ey * uy
            ep = -ex * uy + ey * ux
            a1 = a0 + ea
            p1 = p0 + ep
            if not (math.hypot(a0, p0) if a0 < 0 else abs(p0)) > rad:
                return False
            if p0 * p1 < 0 and a0 + (a1 - a0) * p0 / (p0 - p1) >= 0:
                return False
            len2 = ea * ea + ep * ep
            t = 0.0
            if len2 > 0:
                t = min(max(-(a0 * ea + p0 * ep) / len2, 0.0), 1.0)
            if not math.hypot(a0 + t * ea, p0 + t * ep) > rad:
                return False
    return True
