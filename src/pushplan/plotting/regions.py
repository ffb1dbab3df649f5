"""Stage 2 in the (C_x, ϑ) plane (Fig. 4): the capture region of eqs. 2–7, the capture
set's tiers and a plan's uncertainty set mapped into it."""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any

import numpy as np

from ..capture_set import TIERS
from ..geometry import FloatArray
from ..mechanics.stage3 import vertex_position
from ..part import effective_offset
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


def _vertex_shift(alpha: float, finger_radius: float, theta: np.ndarray) -> np.ndarray:
    """C'_x − C_x at ϑ: the x_G component of C' − C = (o_x, o_y) in P
    (:func:`pushplan.part.effective_offset`), o_x cos ϑ − o_y sin ϑ."""
    ox, oy = effective_offset(alpha, finger_radius)
    return np.asarray(ox * np.cos(theta) - oy * np.sin(theta))


def paper_fig13_14_starts(cs: CaptureSet) -> dict[str, list[tuple[float, float]]]:
    """The starts of the paper's Figs. 13 (ϑ0 = 20°, 44°, 81°) and 14 (23°, 67°, 87°) in
    the set's (C_x, ϑ0): the vertex where both fingers would meet the facets together
    (eq. 10; for round fingers the effective vertex C' on the offset facets, moved back to
    the real vertex C)."""
    out: dict[str, list[tuple[float, float]]] = {}
    n, m = np.asarray(cs.finger_n), np.asarray(cs.finger_m)
    for fig, degs in (("Fig. 13", (20.0, 44.0, 81.0)), ("Fig. 14", (23.0, 67.0, 87.0))):
        pts = []
        for d in degs:
            th = math.radians(d)
            cx = float(vertex_position(th, cs.alpha, n, m)[0])
            pts.append((cx - float(_vertex_shift(cs.alpha, cs.finger_radius, np.array(th))),
                        th))
        out[fig] = pts
    return out


def real_vertex_band(plan: PushPlan, part: Part, num: int = 61,
                     theta_mid: float | None = None) -> tuple[FloatArray, FloatArray]:
    """The plan's uncertainty band in the capture set's plane: (C_x of the real vertex C,
    ϑ in degrees), each shape (2 num + 1,).

    :func:`pushplan.placement.uncertainty_band` gives the effective vertex's C'_x; the real
    vertex lies at C_x = C'_x − (o_x cos ϑ − o_y sin ϑ), (o_x, o_y) = C' − C in P
    (:meth:`pushplan.capture_set.GridRegion.bounds` shifts the other way). With
    ``theta_mid`` (radians) the band is moved by whole turns to lie nearest it.
    """
    from ..placement import uncertainty_band

    cxe, vt = uncertainty_band(plan, part, num)
    th = np.radians(vt)
    if theta_mid is not None:
        th = th - 2 * math.pi * round((float(th[num // 2]) - theta_mid) / (2 * math.pi))
    cx = cxe - _vertex_shift(plan.alpha, plan.finger_radius, th)
    return np.asarray(cx), np.asarray(np.degrees(th))


#: The colours of the tier cells: none, simulated only, guaranteed (and simulated),
#: guaranteed but not simulated; the analytic tier is hatched over them.
TIER_COLOURS = ("white", "#a6cee3", "#1f78b4", "#fb9a99")


def tier_levels(cs: CaptureSet) -> np.ndarray:
    """The cell colour index of each grid start (:data:`TIER_COLOURS`), shape (I, J):
    0 in no tier, 1 simulated only, 2 guaranteed and simulated, 3 guaranteed only."""
    sim, gua = cs.tier("simulated"), cs.tier("guaranteed")
    return np.where(gua & sim, 2, np.where(sim, 1, np.where(gua, 3, 0)))


def _edges(c: np.ndarray) -> np.ndarray:
    if len(c) == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]])


def plot_capture_set(cs: CaptureSet, ax: Axes | None = None, *,
                     plan: PushPlan | None = None, part: Part | None = None,
                     starts: dict[str, list[tuple[float, float]]] | None = None) -> Axes:
    """Fig. 4 with the capture set's three tiers (``docs/capture.md``).

    Each grid start is a cell in the (C_x, ϑ0) of the real vertex, coloured by
    :func:`tier_levels` (simulated; guaranteed), the starts of the analytic tier (eqs. 2–7)
    hatched. With ``plan`` (and its ``part``), the plan's uncertainty band
    (:func:`real_vertex_band`) is drawn on it; ``starts`` adds marked starts (e.g.
    :func:`paper_fig13_14_starts`).
    """
    from matplotlib.collections import PatchCollection
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch, Rectangle

    ax = _axes(ax)
    vx = np.asarray(cs.vertex_x)
    th = np.degrees(np.asarray(cs.theta))
    ex, et = _edges(vx), _edges(th)
    level = tier_levels(cs)
    mesh = ax.pcolormesh(ex, et, level, cmap=ListedColormap(list(TIER_COLOURS)),
                         vmin=-0.5, vmax=len(TIER_COLOURS) - 0.5, shading="flat")
    mesh.set_gid("tiers")
    ii, jj = np.nonzero(cs.tier("analytic"))
    cells = [Rectangle((ex[j], et[i]), ex[j + 1] - ex[j], et[i + 1] - et[i])
             for i, j in zip(ii, jj, strict=True)]
    hatch = PatchCollection(cells, facecolor="none", edgecolor="k", hatch="///", lw=0.6)
    hatch.set_gid("analytic")
    ax.add_collection(hatch)
    handles: list[Any] = [
        Patch(color=TIER_COLOURS[1], label=f"simulated ({cs.count('simulated')})"),
        Patch(color=TIER_COLOURS[2], label=f"guaranteed ({cs.count('guaranteed')})"),
        Patch(facecolor="none", edgecolor="k", hatch="///",
              label=f"analytic, eqs. 2-7 ({cs.count('analytic')})")]
    if np.any(level == 3):
        handles.append(Patch(color=TIER_COLOURS[3], label="guaranteed but not simulated"))
    ax.axvline(cs.finger_n[0], color="0.5", lw=0.8, ls=":")
    ax.axvline(cs.finger_m[0], color="0.5", lw=0.8, ls=":")
    handles.append(ax.axhline(math.degrees(cs.theta_f), color="C2", lw=0.8, ls="--",
                              label="ϑ_f"))
    if plan is not None and part is not None:
        mid = 0.5 * (cs.theta[0] + cs.theta[-1])
        bx, by = real_vertex_band(plan, part, theta_mid=mid)
        handles.append(ax.plot(bx, by, color="C3", lw=1.5, label="uncertainty band")[0])
    markers = iter(("o", "s", "^", "D"))
    for label, pts in (starts or {}).items():
        arr = np.asarray(pts, dtype=float)
        h = ax.plot(arr[:, 0], np.degrees(arr[:, 1]), next(markers, "o"), color="C1",
                    mfc="none", ms=7, label=f"{label} starts")[0]
        handles.append(h)
    ax.set_xlim(ex[0], ex[-1])
    ax.set_ylim(et[0], et[-1])
    ax.set_xlabel("C_x, the vertex across the push [mm]")
    ax.set_ylabel("ϑ0 [deg]")
    ax.set_title(f"Capture set: corner {cs.corner_index} (α = {math.degrees(cs.alpha):.0f}°), "
                 f"γ = {math.degrees(cs.gamma):.1f}°, μ_c = {cs.mu_contact:g}", fontsize=9)
    ax.legend(handles=handles, fontsize=7, loc="upper right")
    return ax


def capture_figure_data(cs: CaptureSet, *, plan: PushPlan | None = None,
                        part: Part | None = None) -> dict[str, Any]:
    """The numbers of :func:`capture_set_figure` (mm and degrees, ready for JSON): the grid,
    the three tier masks (``[i_theta][j_x]``), the paper's Fig. 13/14 starts (a 90° corner)
    and the plan's band with the tier it rests on."""
    starts = fig13_14_starts_if_right(cs)
    out: dict[str, Any] = {
        "corner_index": cs.corner_index, "alpha_deg": math.degrees(cs.alpha),
        "gamma_deg": math.degrees(cs.gamma), "finger_n_mm": list(cs.finger_n),
        "finger_m_mm": list(cs.finger_m), "finger_radius_mm": cs.finger_radius,
        "mu_contact": cs.mu_contact, "theta_f_deg": math.degrees(cs.theta_f),
        "pressure_models": list(cs.pressure_models),
        "vertex_x_mm": list(cs.vertex_x), "theta_deg": np.degrees(cs.theta).tolist(),
        "tiers": {name: cs.tier(name).tolist() for name in TIERS},
        "counts": {name: cs.count(name) for name in TIERS},
        "starts": {k: [[x, math.degrees(t)] for x, t in v] for k, v in (starts or {}).items()},
        "band": None, "plan": None}
    if plan is not None and part is not None:
        bx, by = real_vertex_band(plan, part,
                                  theta_mid=0.5 * (cs.theta[0] + cs.theta[-1]))
        out["band"] = {"vertex_x_mm": bx.tolist(), "theta_deg": by.tolist()}
        out["plan"] = {"pose": [plan.pose.x, plan.pose.y, math.degrees(plan.pose.theta)],
                       "uncertainty": [*plan.uncertainty[:2], math.degrees(plan.uncertainty[2])],
                       "status": plan.status.value, "capture": plan.capture.value,
                       "scale": plan.scale, "tier_scales": dict(plan.tier_scales),
                       "psi_deg": math.degrees(plan.psi)}
    return out


def capture_set_figure(cs: CaptureSet, *, plan: PushPlan | None = None,
                       part: Part | None = None) -> Any:
    """A matplotlib Figure of :func:`plot_capture_set` with the paper's Fig. 13/14 starts
    for a 90° corner (:func:`fig13_14_starts_if_right`) and ``plan``'s band."""
    fig = pyplot().figure(figsize=(7.5, 6))
    plot_capture_set(cs, fig.add_subplot(111), plan=plan, part=part,
                     starts=fig13_14_starts_if_right(cs))
    fig.tight_layout()
    return fig


def save_capture_figure(cs: CaptureSet, part: Part, path: str | os.PathLike[str], *,
                        force: bool = False, plan: PushPlan | None = None,
                        field: str = "--plot") -> None:
    """Draw :func:`plot_capture_set` to ``path`` (the paper's Fig. 13/14 starts for a
    90° corner such as Table I row 5's)."""
    save_figure(capture_set_figure(cs, plan=plan, part=part), path, force=force, field=field)


def fig13_14_starts_if_right(cs: CaptureSet) -> dict[str, list[tuple[float, float]]] | None:
    """:func:`paper_fig13_14_starts` for a 90° corner (the paper's), else None."""
    return paper_fig13_14_starts(cs) if abs(math.degrees(cs.alpha) - 90) < 1e-6 else None


def plot_uncertainty_set(plan: PushPlan, part: Part, ax: Axes | None = None, *,
                         color: str = "C3", num: int = 61) -> Axes:
    """The plan's uncertainty set mapped exactly into (C_x, ϑ) of the chosen corner
    (:func:`pushplan.planning.uncertainty_band`)."""
    from ..placement import uncertainty_band

    ax = _axes(ax)
    xs, ys = uncertainty_band(plan, part, num)
    ax.plot(xs, ys, color=color, lw=1.5, label="uncertainty set")
    ax.plot(*plan.nominal[:1], math.degrees(plan.nominal[1]), "+", color=color, ms=10)
    ax.legend(fontsize=8)
    return ax
