"""The grasp at the predicted final pose: the grasp line through the centre of mass, the
fingers closed on the outline along it (:func:`choose_grasp`), opened clear of the part,
and the tool's pose that holds them there.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..geometry import FloatArray, Pose, rotate, unit
from ..polygon import outline_distance
from .contact import sweep_contact
from .model import Grasp, _pt
from .safety import _outline_distance


def choose_grasp(outline: ArrayLike, com: ArrayLike, finger_radius: float, *,
                 clearance: float | None = None,
                 source_index: tuple[int, ...] | None = None,
                 directions: int = 180) -> tuple[Grasp, tuple[float, float], tuple[float, float]]:
    """The grasp on a placed outline (see :mod:`pushplan.path` for the rule).

    Parameters
    ----------
    outline : array_like, shape (n, 2)
        The part's outline where it lies, counter-clockwise.
    com : array_like, shape (2,)
        The centre of mass there.
    finger_radius : float
    clearance : float, optional
        How far outside the outline the open fingers come down (the pre-grasp). Default
        L / 10, L the outline's largest extent (as :func:`robot_path`).
    source_index : tuple of int, optional
        The vertices' indices as given (for :attr:`Grasp.edges`).
    directions : int
        Grasp directions tried besides the edge normals.

    Returns
    -------
    grasp : Grasp
    open_n, open_m : (x, y)
        The finger centres at the pre-grasp.

    Examples
    --------
    >>> g, _, _ = choose_grasp([(0, 0), (100, 0), (100, 80), (0, 80)], (40, 30), 0.0)
    >>> round(math.degrees(g.axis)), round(g.width), g.friction_needed
    (90, 80, 0.0)
    """
    p = np.asarray(outline, dtype=float)
    t = np.asarray(com, dtype=float)
    r = float(finger_radius)
    src = source_index or tuple(range(len(p)))
    e = np.roll(p, -1, axis=0) - p
    normals = np.arctan2(-e[:, 0], e[:, 1])  # outward normal angles of a CCW outline
    phi = np.concatenate([normals % math.pi,
                          np.linspace(0.0, math.pi, directions, endpoint=False)])
    d = unit(phi)  # (C, 2)
    size = float(np.max(np.ptp(p, axis=0)))
    if clearance is None:
        clearance = 0.1 * size
    tol = 1e-9 * max(size, 1.0)
    # The line T + s d crosses edge j at s; the nearest crossing on each side is where the
    # line leaves the part.
    den = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]  # (C, n)
    rel = p - t
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (rel[:, 0] * e[:, 1] - rel[:, 1] * e[:, 0])[None, :] / den
        w = (rel[None, :, 0] * d[:, None, 1] - rel[None, :, 1] * d[:, None, 0]) / den
    crossing = (den != 0.0) & (w >= 0.0) & (w <= 1.0)
    exits = (np.where(crossing & (s > 0), s, np.inf).min(axis=1),
             np.where(crossing & (s < 0), s, -np.inf).max(axis=1))
    offsets = np.linspace(0.0, max(40.0 * r, 1e-3 * size), 321)
    valid = np.isfinite(exits[0]) & np.isfinite(exits[1])
    sides = []
    for sign, s_exit in zip((1.0, -1.0), exits, strict=True):
        out = sign * d  # (C, 2)
        s_e = np.where(valid, s_exit, 0.0)
        # The first free disc position beyond the exit, then close the finger from there.
        cs = (t + s_e[:, None] * d)[:, None, :] + offsets[None, :, None] * out[:, None, :]
        free = outline_distance(cs, p) > r + tol  # (C, K)
        ok = valid & np.any(free, axis=1)
        start = cs[np.arange(len(phi)), np.argmax(free, axis=1)]
        hit = sweep_contact(p, start[:, None, :], r, -out)
        travel = hit.travel[:, 0]
        ok &= np.isfinite(travel)
        centre = start - np.where(ok, travel, 0.0)[:, None] * out
        open_c = centre + clearance * out
        back = sweep_contact(p, open_c[:, None, :], r, -out).travel[:, 0]
        ok &= (outline_distance(open_c, p) > r + tol) & (back >= clearance - 1e-6 * size)
        cosang = np.clip(np.sum(hit.normal[:, 0] * out, axis=1), -1.0, 1.0)
        sides.append((ok, centre, open_c, hit.point[:, 0], np.arccos(np.where(ok, cosang, 1.0)),
                      hit.edge[:, 0], hit.vertex[:, 0]))
    (ok_m, cm, om, pm, am, em, vm), (ok_n, cn, on, pn, an, en, vn) = sides
    usable = ok_m & ok_n
    if not np.any(usable):
        raise InputError("part", "outline", "an outline the fingers can close on through "
                         "the centre of mass")
    need = np.tan(np.minimum(np.maximum(am, an), math.radians(89.9)))
    width = np.hypot(*(pm - pn).T)
    # Facet contacts before vertex contacts, then the least friction (to 0.001), then the
    # narrowest.
    vertices = (vm >= 0).astype(float) + (vn >= 0)
    idx = np.flatnonzero(usable)
    k = int(idx[np.lexsort((width[idx], np.round(need[idx], 3), vertices[idx]))[0]])
    g = Grasp(axis=float(phi[k]), centre=_pt(t), contact_n=_pt(pn[k]), contact_m=_pt(pm[k]),
              finger_n=_pt(cn[k]), finger_m=_pt(cm[k]), width=float(width[k]),
              friction_needed=float(need[k]),
              edges=(src[en[k]] if en[k] >= 0 else -1, src[em[k]] if em[k] >= 0 else -1))
    return g, _pt(on[k]), _pt(om[k])


def _open_fingers(grasp: Grasp, opened: FloatArray, final_outline: FloatArray, r: float,
                  gap: float, back: float) -> FloatArray:
    """The open fingers (``opened``, N and M) further out along the grasp line, in steps of
    ``back``, until they come down ``gap`` from the part in the plane as well."""
    closed_f = np.array([grasp.finger_n, grasp.finger_m])
    outward = (opened - closed_f) / np.hypot(*(opened - closed_f).T)[:, None]
    for _ in range(10_000):
        # Relative slack: where the first opening lies exactly `gap` out, rounding must not
        # decide whether one more step is taken (the path then scales with the part).
        if float(np.min(_outline_distance(opened, final_outline))) - r >= gap * (1 - 1e-9):
            return opened
        opened = opened + back * outward
    raise InputError("clearance", gap, "a clearance the open fingers can keep at the grasp")


def _grasp_pose(grasp: Grasp, base: FloatArray, fn: ArrayLike, fm: ArrayLike) -> Pose:
    """The tool's pose that puts the fingers ``base`` (N, M in G at γ = 0) on the grasp
    line with their midpoint at that of ``fn`` and ``fm``."""
    base_n, base_m = base
    base_axis = math.atan2(float(base_m[1] - base_n[1]), float(base_m[0] - base_n[0]))
    mid0 = 0.5 * (base_n + base_m)
    th = grasp.axis - base_axis
    mid = 0.5 * (np.asarray(fn) + np.asarray(fm))
    org = mid - rotate(mid0, th)
    return Pose(float(org[0]), float(org[1]), th)

