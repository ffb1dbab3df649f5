"""An independent implementation of Mason's rotation-sense rule for the capture region tests.

It knows nothing of eqs. (2)–(7): it places the corner's wedge in front of the tool, casts
each finger's path (a vertical ray) against the two facets, and for the facet a finger meets
first applies Mason's voting rule (Mason 1986; Balorda & Bajd 1994, §II): of the pushing line
and the two friction-cone edges through the contact, the majority decides the sense of
rotation about the CoM; a sliding contact must slide away from the vertex.
"""

from __future__ import annotations

import math

import numpy as np


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _rot(v: np.ndarray, ang: np.ndarray) -> np.ndarray:
    c, s = np.cos(ang), np.sin(ang)
    return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], axis=-1)


def valid_start(cx, theta, alpha, com, finger_n, finger_m, mu, *, lengths=(np.inf, np.inf),
                height: float = 1000.0) -> np.ndarray:
    """True where a push starting with the vertex at (cx, height) and orientation theta turns
    the part the right way whichever finger strikes first (point fingers).

    lengths: the M and N facet lengths (finite facets: a finger beyond a facet's far end
    meets the rest of the part, which counts as a wrong contact).
    """
    cx = np.asarray(cx, dtype=float)
    th = np.asarray(theta, dtype=float) + 0 * cx
    c = np.stack([cx, np.full_like(cx, height)], axis=-1)
    # The two facets as rays from C in G, their inward normals, the CoM in G.
    dirs = {"M": np.stack([np.cos(th), np.sin(th)], -1),
            "N": np.stack([np.cos(th + alpha), np.sin(th + alpha)], -1)}
    normals = {"M": _rot(dirs["M"], np.full_like(th, math.pi / 2)),
               "N": _rot(dirs["N"], np.full_like(th, -math.pi / 2))}
    length = {"M": lengths[0], "N": lengths[1]}
    t = c + _rot(np.broadcast_to(np.asarray(com, float), c.shape), th)
    push = np.array([0.0, 1.0])
    cone = math.atan(mu)
    ok = np.ones(cx.shape, dtype=bool)
    touched = np.zeros(cx.shape, dtype=bool)
    for name, f in (("M", np.asarray(finger_m, float)), ("N", np.asarray(finger_n, float))):
        want = 1.0 if name == "M" else -1.0  # CCW for M, CW for N
        # Hit parameter along each facet ray: C_x + s d_x = F_x.
        hits = {}
        for facet in ("M", "N"):
            d = dirs[facet]
            with np.errstate(divide="ignore", invalid="ignore"):
                s = (f[0] - c[..., 0]) / d[..., 0]
            y = c[..., 1] + s * d[..., 1]
            good = (s >= 0) & np.isfinite(s) & (y > f[1])
            hits[facet] = (np.where(good, y, np.inf), s)
        y_own, s_own = hits[name]
        other = "N" if name == "M" else "M"
        y_oth, s_oth = hits[other]
        own_first = y_own < y_oth
        hit_any = np.isfinite(np.minimum(y_own, y_oth))
        wrong = hit_any & (~own_first | (s_own > length[name]))
        # Mason's votes at the contact on the own facet.
        q = c + s_own[..., None] * dirs[name]
        n = normals[name]
        lines = [np.broadcast_to(push, n.shape), _rot(n, np.full_like(th, cone)),
                 _rot(n, np.full_like(th, -cone))]
        votes = sum(np.sign(_cross(q - t, ln)) for ln in lines)
        sense_ok = np.sign(votes) == want
        # Sliding direction: the pushing direction's tangential part along the facet
        # (away from C is +dirs) must not point at the vertex unless it sticks.
        tangential = np.sum(push * dirs[name], axis=-1)
        inside_cone = np.arccos(np.clip(np.sum(push * n, axis=-1), -1, 1)) < cone
        slide_ok = inside_cone | (tangential > 0)
        contact = hit_any & own_first & (s_own <= length[name])
        ok &= ~wrong & (~contact | (sense_ok & slide_ok))
        touched |= contact
    return ok & touched


def plan_obeys_mason(plan, part, mu: float, *, shrink: float = 1.0, k: int = 3000,
                     seed: int = 3) -> np.ndarray:
    """Sample a plan's world uncertainty box (times ``shrink``), map each pose to the tool's
    start frame with plain trigonometry, and check it with :func:`valid_start` (finite facets,
    point fingers). Returns the boolean verdict per sample."""
    pc = part.corner(plan.corner_index)
    ex, ey, et = (shrink * u for u in plan.uncertainty)
    rng = np.random.default_rng(seed)
    x = plan.pose.x + rng.uniform(-ex, ex, k)
    y = plan.pose.y + rng.uniform(-ey, ey, k)
    th = plan.pose.theta + rng.uniform(-et, et, k)
    vx, vy = pc.vertex
    v = np.stack([x + np.cos(th) * vx - np.sin(th) * vy, y + np.sin(th) * vx + np.cos(th) * vy],
                 axis=1)
    u = np.array([math.sin(plan.psi), -math.cos(plan.psi)])
    cx = (v - np.asarray(plan.path_start)) @ u
    vt = th + pc.frame.theta - plan.psi + math.pi / 2
    return valid_start(cx, vt, pc.alpha, pc.com_p, plan.finger_n, plan.finger_m, mu,
                       lengths=(pc.length_m, pc.length_n))
