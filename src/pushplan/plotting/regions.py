"""Stage 2 in the (C_x, ϑ) plane (Fig. 4): the capture region of eqs. 2–7, the capture
set's tiers and a plan's uncertainty set mapped into it."""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any

import numpy as np

from ..mechanics.stage3 import vertex_position
from ._common import _axes, pyplot, save_figure

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..capture_set import CaptureSet
    from ..mechanics.stage2 import CaptureRegion
    from ..part import Part
    from ..planning import PushPlan


def plot_capture_region(region: CaptureRegion, ax: Axes | None = None, *,
                        frictionless: bool = True, color: str = "C0") -> Axes:
    """Fig. 4: the capture region in the (C_x, ϑ) plane (eqs. 2–7).

    The region for the region's μ_c is drawn solid and, with ``frictionless``, the region
    for μ_c = 0 dashed, as in the paper.

    A part's facets are finite (the paper's are not), and the region then pinches to a
    point where a facet lies along the push, at ϑ = 90° − α (N's facet) and ϑ = 90° (M's),
    drawn as dash-dotted lines: on one side the facet faces away and its finger passes
    beside the part; on the other the finger must land on the facet, whose width across
    the push, L |cos|, shrinks to nothing there (a finger passing beyond the facet's end
    would meet the outline, which eqs. 2–7 do not know). The pieces beyond those lines
    look detached; they are the starts where one finger misses the part.
    """
    ax = _axes(ax)
    sets = [(region, "-", f"μ_c = {region.mu_contact:g}")]
    if frictionless and region.mu_contact > 0:
        sets.append((region.frictionless(), "--", "μ_c = 0"))
    for reg, style, label in sets:
        for k, poly in enumerate(reg.polygons()):
            ax.plot(poly[:, 0], np.degrees(poly[:, 1]), style, color=color,
                    label=label if k == 0 else None)
    lo, hi = region.theta_range
    pinch = [(0.5 * math.pi - region.alpha, region.reach_n[1]),
             (0.5 * math.pi, region.reach_m[1])]
    shown = False
    for th, length in pinch:
        if math.isfinite(length) and lo < th < hi:
            ax.axhline(math.degrees(th), color="0.5", lw=0.8, ls="-.",
                       label=None if shown else "facet along the push (pinch)")
            shown = True
    ax.axvline(region.finger_n[0], color="0.6", lw=0.8, ls=":")
    ax.axvline(region.finger_m[0], color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("C_x [mm]")
    ax.set_ylabel("ϑ [deg]")
    ax.set_title("Fig. 4: the capture region of stage 2")
    ax.legend(fontsize=8)
    return ax


def paper_fig13_14_starts(cs: CaptureSet) -> dict[str, list[tuple[float, float]]]:
    """The starts of the paper's Figs. 13 (ϑ0 = 20°, 44°, 81°) and 14 (23°, 67°, 87°) in
    the set's (C_x, ϑ0): the vertex where both fingers would meet the facets together
    (eq. 10), as :func:`pushplan.sim.corner_scene.corner_scene` places them."""
    out: dict[str, list[tuple[float, float]]] = {}
    n, m = np.asarray(cs.finger_n), np.asarray(cs.finger_m)
    for fig, degs in (("Fig. 13", (20.0, 44.0, 81.0)), ("Fig. 14", (23.0, 67.0, 87.0))):
        pts = []
        for d in degs:
            th = math.radians(d)
            pts.append((float(vertex_position(th, cs.alpha, n, m)[0]), th))
        out[fig] = pts
    return out


def plot_capture_set(cs: CaptureSet, ax: Axes | None = None, *,
                     plan: PushPlan | None = None, part: Part | None = None,
                     starts: dict[str, list[tuple[float, float]]] | None = None) -> Axes:
    """Fig. 4 with the capture set's three tiers (``docs/capture.md``).

    Each grid start is a cell coloured by the largest tier that holds it (simulated,
    guaranteed, analytic: eqs. 2–7), in the (C_x, ϑ0) of the real vertex. With ``plan``
    (and its ``part``), the plan's uncertainty band is drawn on it; ``starts`` adds marked
    starts (e.g. :func:`paper_fig13_14_starts`).
    """
    from matplotlib.colors import ListedColormap

    ax = _axes(ax)
    vx = np.asarray(cs.vertex_x)
    th = np.degrees(np.asarray(cs.theta))
    code = (cs.tier("simulated").astype(int) + cs.tier("guaranteed").astype(int)
            + cs.tier("analytic").astype(int))
    # 0 none, 1 simulated only, 2 + guaranteed (or analytic), 3 all three.
    level = np.where(cs.tier("guaranteed") & cs.tier("simulated"), 3,
                     np.where(cs.tier("analytic") & cs.tier("simulated"), 2,
                              np.where(cs.tier("simulated"), 1,
                                       np.where(code > 0, 4, 0))))
    cmap = ListedColormap(["white", "#a6cee3", "#1f78b4", "#08306b", "#fb9a99"])

    def edges(c: np.ndarray) -> np.ndarray:
        mid = 0.5 * (c[1:] + c[:-1])
        return np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]])

    ax.pcolormesh(edges(vx), edges(th), level, cmap=cmap, vmin=-0.5, vmax=4.5,
                  shading="flat")
    from matplotlib.patches import Patch

    handles: list[Any] = [Patch(color="#a6cee3", label=f"simulated ({cs.count('simulated')})"),
               Patch(color="#1f78b4", label=f"analytic, eqs. 2-7 ({cs.count('analytic')})"),
               Patch(color="#08306b", label=f"guaranteed ({cs.count('guaranteed')})")]
    if np.any(level == 4):
        handles.append(Patch(color="#fb9a99", label="proven but not simulated"))
    ax.axvline(cs.finger_n[0], color="0.5", lw=0.8, ls=":")
    ax.axvline(cs.finger_m[0], color="0.5", lw=0.8, ls=":")
    ax.axhline(math.degrees(cs.theta_f), color="C2", lw=0.8, ls="--")
    if plan is not None and part is not None:
        from ..geometry import rotate

        pc = part.corner(plan.corner_index, plan.finger_radius)
        ex, ey, et = plan.uncertainty
        u = np.array([math.sin(plan.psi), -math.cos(plan.psi)])
        tt = plan.pose.theta + np.linspace(-et, et, 61)
        c = (rotate(np.asarray(pc.vertex), tt) + np.array([plan.pose.x, plan.pose.y])
             - np.asarray(plan.path_start)) @ u
        w = ex * abs(u[0]) + ey * abs(u[1])
        vt = np.degrees(tt + pc.frame.theta - plan.psi + math.pi / 2)
        ax.plot(np.concatenate([c - w, (c + w)[::-1], [c[0] - w]]),
                np.concatenate([vt, vt[::-1], [vt[0]]]), color="C3", lw=1.5)
        handles.append(Patch(color="C3", label="uncertainty band"))
    markers = iter(("o", "s", "^", "D"))
    for label, pts in (starts or {}).items():
        arr = np.asarray(pts, dtype=float)
        h = ax.plot(arr[:, 0], np.degrees(arr[:, 1]), next(markers, "o"), color="C1",
                    mfc="none", ms=7, label=f"{label} starts")[0]
        handles.append(h)
    ax.set_xlabel("C_x, the vertex across the push [mm]")
    ax.set_ylabel("ϑ0 [deg]")
    ax.set_title(f"Capture set: corner {cs.corner_index} (α = {math.degrees(cs.alpha):.0f}°), "
                 f"μ_c = {cs.mu_contact:g}")
    ax.legend(handles=handles, fontsize=7, loc="upper right")
    return ax


def save_capture_figure(cs: CaptureSet, part: Part, path: str | os.PathLike[str], *,
                        force: bool = False, plan: PushPlan | None = None,
                        field: str = "--plot") -> None:
    """Draw :func:`plot_capture_set` to ``path`` (the paper's Fig. 13/14 starts for a
    90° corner such as Table I row 5's)."""
    fig = pyplot().figure(figsize=(7.5, 6))
    ax = fig.add_subplot(111)
    starts = paper_fig13_14_starts(cs) if abs(math.degrees(cs.alpha) - 90) < 1e-6 else None
    plot_capture_set(cs, ax, plan=plan, part=part, starts=starts)
    fig.tight_layout()
    save_figure(fig, path, force=force, field=field)


def plot_uncertainty_set(plan: PushPlan, part: Part, ax: Axes | None = None, *,
                         color: str = "C3", num: int = 61) -> Axes:
    """The plan's uncertainty set mapped exactly into (C_x, ϑ) of the chosen corner
    (:func:`pushplan.planning.uncertainty_band`)."""
    from ..planning import uncertainty_band

    ax = _axes(ax)
    xs, ys = uncertainty_band(plan, part, num)
    ax.plot(xs, ys, color=color, lw=1.5, label="uncertainty set")
    ax.plot(*plan.nominal[:1], math.degrees(plan.nominal[1]), "+", color=color, ms=10)
    ax.legend(fontsize=8)
    return ax
