"""Finger friction: the ambiguity interval of the rest orientation (Fig. 11, eq. 17) and
the friction left in the plane when the fingers wiggle (Fig. 12)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from ..mechanics.stage3 import com_path, vertex_position
from ._common import _xy, pyplot

if TYPE_CHECKING:  # pragma: no cover
    from ..mechanics.friction import FrictionAmbiguity


def plot_wiggle_friction(data: dict[str, Any]) -> Any:
    """Fig. 12 from :func:`pushplan.figures.figure_12`'s numbers; returns the Figure.

    (a) at one instant: the contact's velocity (sliding v_t along the facet, the finger's
    vertical v_z) and the friction force against it; (b) the in-plane share of the friction
    over a wiggle period.
    """
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    ins = data["instant"]
    mu = ins["mu_contact"]
    v = np.asarray(ins["velocity"], dtype=float)
    f = np.asarray(ins["friction"], dtype=float)
    kw: dict[str, Any] = {"arrowstyle": "->", "lw": 1.6}
    a1.plot([-1.2, 1.2], [0, 0], color="0.3", lw=3)
    a1.text(-1.15, -0.18, "facet (tangent t in the plane)", fontsize=8)
    a1.annotate("", xy=(1.0, 0.0), xytext=(0, 0), arrowprops={**kw, "color": "C0"})
    a1.text(0.55, 0.07, "v_t = r × ϑ̇", color="C0", fontsize=9)
    a1.annotate("", xy=(0.0, float(v[1]) / 3), xytext=(0, 0), arrowprops={**kw, "color": "C1"})
    a1.text(0.04, float(v[1]) / 3, "v_z (wiggle)", color="C1", fontsize=9)
    tip = v / float(np.hypot(*v)) * 1.1
    a1.annotate("", xy=_xy(tip), xytext=(0, 0), arrowprops={**kw, "color": "C2"})
    a1.text(float(tip[0]) + 0.03, float(tip[1]), "relative velocity", color="C2", fontsize=9)
    ft = f / mu * 0.9
    a1.annotate("", xy=_xy(ft), xytext=(0, 0), arrowprops={**kw, "color": "C3"})
    a1.text(float(ft[0]) - 0.5, float(ft[1]) - 0.12, "friction μ_c F_n", color="C3",
            fontsize=9)
    a1.plot([0, float(ft[0])], [float(ft[1]), float(ft[1])], ":", color="C3")
    a1.text(float(ft[0]) - 0.05, float(ft[1]) + 0.04,
            f"in the plane: {ins['in_plane_share']:.2f}", color="C3", fontsize=8, ha="right")
    a1.set_xlim(-1.3, 1.4)
    a1.set_ylim(-1.1, 1.2)
    a1.set_aspect("equal")
    a1.set_xticks([])
    a1.set_yticks([])
    a1.set_title(f"(a) at the contact: V/v_t = {ins['ratio']:g}, phase {ins['phase_deg']:g}°",
                 fontsize=10)
    ph = np.asarray(data["phase_deg"])
    for k, c in enumerate(data["curves"]):
        a2.plot(ph, c["share"], color=f"C{k}",
                label=f"V/v_t = {c['ratio']:g} (mean {c['mean']:.2f})")
    a2.set_xlabel("wiggle phase [deg]")
    a2.set_ylabel("in-plane friction / μ_c F_n")
    a2.set_ylim(0, 1.35)
    a2.set_xlim(0, 360)
    a2.legend(fontsize=8, loc="upper center", ncol=2)
    a2.set_title("(b) the friction left in the plane over a period", fontsize=10)
    fig.suptitle("Fig. 12: the forces at a contact with friction, fingers wiggled", fontsize=10)
    fig.tight_layout()
    return fig


def plot_friction_ambiguity(r: FrictionAmbiguity, theta: float | None = None) -> Any:
    """Fig. 11: the forces with finger friction, the friction cones, the lines u and v, and
    the interval of rest orientations (eq. 17).

    Left: the corner at orientation ``theta`` (default: the upper end of the interval,
    where a part turning clockwise comes to rest) between the fingers, the contact normals
    through the ICR, both friction cones, and the lines u and v along the push through the
    crossings of the like-sided cone edges; the CoM lies on v. Right: ᴳT_x(ϑ), the ICR's
    x and u(ϑ), v(ϑ) over the domain, with the interval where the CoM lies between u and v.
    Returns the matplotlib Figure.
    """
    from ..mechanics.friction import contact_normals, rest_lines

    plt = pyplot()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6))
    lo_d, hi_d = r.domain
    if not (math.isfinite(lo_d) and hi_d > lo_d):
        ax.text(0.5, 0.5, f"status: {r.status.value}", ha="center", transform=ax.transAxes)
        return fig
    th = r.interval[1] if theta is None and math.isfinite(r.interval[1]) else \
        (theta if theta is not None else (lo_d + hi_d) / 2)
    n = np.asarray(r.finger_n)
    m = np.asarray(r.finger_m)
    c = vertex_position(th, r.alpha, n, m)
    t = com_path(th, r.alpha, r.com_part, n, m)
    n_m, n_n = contact_normals(th, r.alpha)
    reach = 1.3 * float(np.hypot(*(m - n))) + float(np.hypot(*r.com_part))
    for ang in (th, th + r.alpha):
        e = c + reach * np.array([math.cos(ang), math.sin(ang)])
        ax.plot([c[0], e[0]], [c[1], e[1]], color="0.3", lw=1.5)
    # The contact normals meet at the ICR.
    a_mat = np.column_stack([n_m, -n_n])
    try:
        s_icr = np.linalg.solve(a_mat, n - m)
        icr = m + s_icr[0] * n_m
    except np.linalg.LinAlgError:
        icr = None
    length = 0.9 * reach
    mu = r.mu_contact
    for p, nn, name in ((m, n_m, "M"), (n, n_n, "N")):
        tt = np.array([-nn[1], nn[0]])
        ax.plot([p[0], p[0] + length * nn[0]], [p[1], p[1] + length * nn[1]], "--",
                color="C0", lw=1)
        for sgn, style in ((1, "-"), (-1, "-")):
            d = nn + sgn * mu * tt
            d = d / np.hypot(*d)
            ax.plot([p[0], p[0] + length * d[0]], [p[1], p[1] + length * d[1]], style,
                    color="C1" if sgn > 0 else "C2", lw=1)
        ax.plot(*p, "ko", ms=6)
        ax.annotate(name, (float(p[0]), float(p[1])), textcoords="offset points",
                    xytext=(4, -12))
    u, v = rest_lines(th, r.alpha, n, m, mu)
    ylo = min(float(c[1]), float(n[1]), float(m[1])) - 5
    yhi = float(t[1]) + 0.4 * reach
    for x, name, col in ((float(u), "u", "C1"), (float(v), "v", "C2")):
        if math.isfinite(x):
            ax.plot([x, x], [ylo, yhi], ":", color=col, lw=1.5)
            ax.annotate(name, (x, yhi), textcoords="offset points", xytext=(2, -10),
                        color=col)
    if icr is not None and np.all(np.isfinite(icr)) and np.hypot(*(icr - t)) < 4 * reach:
        ax.plot(*icr, "x", color="C0", ms=8, label="ICR")
    ax.plot(*t, "*", color="C3", ms=12, label="CoM T")
    ax.annotate("", xy=(float(t[0]), float(t[1]) - 0.25 * reach),
                xytext=(float(t[0]), float(t[1])),
                arrowprops={"arrowstyle": "->", "color": "C3"})
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x_G")
    ax.set_ylabel("y_G (push)")
    ax.set_title(f"Fig. 11: ϑ = {math.degrees(th):.1f}°, μ_c = {mu:g}")
    ax.legend(fontsize=8, loc="upper left")
    grid = np.linspace(lo_d, hi_d, 400)
    uu, vv = rest_lines(grid, r.alpha, n, m, mu)
    uf, vf = rest_lines(grid, r.alpha, n, m, 0.0)
    tx = com_path(grid, r.alpha, r.com_part, n, m)[..., 0]
    deg = np.degrees(grid)
    bx.plot(deg, tx, color="C3", label="ᴳT_x(ϑ)")
    bx.plot(deg, uf, "--", color="C0", lw=1, label="ICR_x (μ_c = 0)")
    bx.plot(deg, uu, color="C1", lw=1, label="u")
    bx.plot(deg, vv, color="C2", lw=1, label="v")
    for a0, a1 in r.rest_set:
        bx.axvspan(math.degrees(a0), math.degrees(a1), color="0.85", zorder=0)
    if math.isfinite(r.theta_f):
        bx.axvline(math.degrees(r.theta_f), color="k", lw=1)
        bx.annotate(f"ϑ_f = {math.degrees(r.theta_f):.2f}°", (math.degrees(r.theta_f),
                    float(np.nanmin(tx))), textcoords="offset points", xytext=(4, 4),
                    fontsize=8)
    lo_i, hi_i = r.interval
    bx.set_title(f"rest where u <= ᴳT_x <= v: ϑ in [{math.degrees(lo_i):.1f}°, "
                 f"{math.degrees(hi_i):.1f}°]")
    bx.set_xlabel("ϑ [deg]")
    bx.set_ylabel("x_G")
    span = float(np.ptp(tx)) + 1.0
    bx.set_ylim(float(np.min(tx)) - span, float(np.max(tx)) + span)
    bx.legend(fontsize=8)
    fig.tight_layout()
    return fig
