"""One self-contained HTML page for a planned push (``pushplan report``).

The page holds the part and the tool, the plan and its numbers, Figs. 4, 8 and 11 of Balorda
& Bajd (1994) for the chosen corner (Fig. 4 also with the capture set's tiers when the plan
rests on one, :func:`plan_capture_set`), the Monte Carlo results of the simulators with the
entropy reduction, and the plan as JSON to download. Every image is embedded as a base64 PNG
and the style sheet is inline: the page needs no network and no other file.

``docs/reading-a-plan.md`` explains how to read it.
"""

from __future__ import annotations

import base64
import html
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from .errors import InputError

if TYPE_CHECKING:  # pragma: no cover
    import os

    from .capture_set import CaptureSet
    from .part import Part
    from .planning import PushPlan
    from .tool import Tool

__all__ = ["plan_rows", "plan_table_html", "report_html", "write_report", "Section",
           "plan_capture_set",
           "EngineRuns", "own_monte_carlo", "mujoco_monte_carlo", "monte_carlo_table_html",
           "register_hooks"]

_CSS = """
:root { --ok: #1a7f37; --warn: #9a6700; --bad: #cf222e; --muted: #57606a; --line: #d0d7de; }
* { box-sizing: border-box; }
body { font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; color: #1f2328;
       max-width: 1080px; margin: 0 auto; padding: 24px; background: #fff; }
h1 { font-size: 26px; margin: 0 0 4px; } h2 { font-size: 20px; margin: 32px 0 8px;
     border-bottom: 1px solid var(--line); padding-bottom: 4px; }
h3 { font-size: 16px; margin: 20px 0 6px; }
p.lead { font-size: 16px; margin: 8px 0 16px; }
.badge { display: inline-block; padding: 2px 10px; border-radius: 12px; font-weight: 600;
         font-size: 13px; margin-right: 6px; color: #fff; }
.badge.ok { background: var(--ok); } .badge.warn { background: var(--warn); }
.badge.bad { background: var(--bad); }
nav { font-size: 14px; color: var(--muted); } nav a { margin-right: 14px; }
table { border-collapse: collapse; margin: 8px 0 12px; font-size: 14px; }
th, td { border-bottom: 1px solid var(--line); padding: 4px 12px 4px 0; text-align: left;
         vertical-align: top; }
th { font-weight: 600; white-space: nowrap; }
td.num { font-variant-numeric: tabular-nums; text-align: right; }
table.plan th { width: 16em; }
.grid { display: grid; grid-template-columns: repeat(auto-fit, minmax(420px, 1fr)); gap: 16px; }
figure { margin: 8px 0; } figure img { max-width: 100%; height: auto;
         border: 1px solid var(--line); border-radius: 4px; }
figcaption { font-size: 13px; color: var(--muted); }
.warning { background: #fff8c5; border: 1px solid #d4a72c; border-radius: 4px;
           padding: 6px 10px; margin: 6px 0; font-size: 14px; }
.note { color: var(--muted); font-size: 14px; }
a.download { display: inline-block; padding: 8px 14px; border-radius: 6px; color: #fff;
             background: #0969da; text-decoration: none; font-weight: 600; }
.wide { overflow-x: auto; } table.mc th { white-space: normal; }
footer { margin-top: 40px; font-size: 12px; color: var(--muted); }
"""


@dataclass(frozen=True)
class Section:
    """One section of the page: an id for the table of contents, a title and its HTML."""

    id: str
    title: str
    body: str


def _e(x: Any) -> str:
    return html.escape(str(x), quote=True)


def _f(x: float, digits: int = 2, unit: str = "") -> str:
    if x is None or not math.isfinite(x):
        return "–"
    return f"{x:.{digits}f}{unit}"


def _deg(x: float, digits: int = 2) -> str:
    return _f(math.degrees(x), digits, "°") if math.isfinite(x) else "–"


def _pose(p: Any) -> str:
    return f"({_f(p.x)}, {_f(p.y)}) mm, {_deg(p.theta)}"


def plan_rows(plan: PushPlan) -> list[tuple[str, str]]:
    """The plan's numbers as (label, value) rows, in files' units (mm, degrees)."""
    ex, ey, et = plan.uncertainty
    tx, ty, tt = plan.tolerated
    ts = plan.tool_start
    return [
        ("status", plan.status.value + ("" if plan.ok else
                                        " (the uncertainty set does not fit)")),
        ("part", plan.part_name),
        ("pushed corner", f"vertex {plan.corner_index} (α = {_deg(plan.alpha, 1)})"),
        ("tool rotation γ (eq. 16)", _deg(plan.gamma)),
        ("push direction ψ", _deg(plan.psi)),
        ("nominal part pose", _pose(plan.pose)),
        ("uncertainty", f"±{_f(ex)} mm, ±{_f(ey)} mm, ±{_deg(et)}"),
        ("tool start (frame G)", f"({_f(ts.x)}, {_f(ts.y)}) mm, x_G at {_deg(ts.theta)}"),
        ("tool end", f"({_f(plan.path_end[0])}, {_f(plan.path_end[1])}) mm"),
        ("push distance (bound)", _f(plan.push_distance, 1, " mm")),
        ("final orientation ϑ_f in G", _deg(plan.theta_f)),
        ("predicted final pose", _pose(plan.final_pose)),
        ("lateral margin", _f(plan.margin, 2, " mm")),
        ("orientation margin", _deg(plan.margin_theta)),
        ("uncertainty scale", f"{_f(plan.scale)} (tolerates ±{_f(tx)} mm, ±{_f(ty)} mm, "
                              f"±{_deg(tt)})"),
        ("guarantee (Fig. 11)", plan.guarantee.value),
        ("finger friction μ_c", f"{plan.mu_contact:g}"),
        ("recommended finger spread", _f(plan.recommended_spread, 1, " mm")),
    ]


def plan_table_html(plan: PushPlan) -> str:
    """The plan's numbers as an HTML table (also :meth:`PushPlan._repr_html_`)."""
    rows = "".join(f"<tr><th>{_e(k)}</th><td>{_e(v)}</td></tr>" for k, v in plan_rows(plan))
    return f'<table class="plan">{rows}</table>'


def _plan_html(plan: PushPlan) -> str:
    """:meth:`PushPlan._repr_html_`: the plan's table and its warnings."""
    warn = "".join(f"<p>warning: {html.escape(w)}</p>" for w in plan.warnings)
    return plan_table_html(plan) + warn


def register_hooks() -> None:
    """Register the results' ``_repr_html_`` (:mod:`pushplan._display`): a plan's table and
    warnings, a Monte Carlo result's table."""
    from . import _display
    from .planning import PushPlan
    from .sim.montecarlo import MonteCarloResult

    _display.repr_html.register(PushPlan, _plan_html)
    _display.repr_html.register(MonteCarloResult, lambda r: monte_carlo_table_html([r]))


def _corners_table(plan: PushPlan) -> str:
    head = ("corner", "α", "status", "scale", "margin [mm]", "γ", "ϑ_f", "ψ", "guarantee")
    out = ["<table><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>"]
    for r in plan.ranking:
        cells = (str(r.corner_index), _deg(r.alpha, 1), r.status, _f(r.scale),
                 _f(r.margin), _deg(r.gamma, 1), _deg(r.theta_f, 1), _deg(r.psi, 1),
                 r.guarantee)
        out.append("<tr>" + "".join(
            f'<td class="num">{_e(c)}</td>' if k not in (2, 8) else f"<td>{_e(c)}</td>"
            for k, c in enumerate(cells)) + "</tr>")
    out.append("</table>")
    return "".join(out)


def _img(png: bytes, alt: str) -> str:
    data = base64.b64encode(png).decode("ascii")
    return f'<img alt="{_e(alt)}" src="data:image/png;base64,{data}">'


def _figure(png: bytes, alt: str, caption: str) -> str:
    return f"<figure>{_img(png, alt)}<figcaption>{_e(caption)}</figcaption></figure>"


def _badges(plan: PushPlan) -> str:
    st = "ok" if plan.ok else "bad"
    g = "ok" if plan.guarantee.value == "guaranteed" else "warn"
    return (f'<span class="badge {st}">plan: {_e(plan.status.value)}</span>'
            f'<span class="badge {g}">{_e(plan.guarantee.value)}</span>')


def _summary(plan: PushPlan, part: Part, results: Sequence[Any], wiggle: bool) -> str:
    """The headline: what the plan promises, where the part ends (with eq. 17's interval,
    :func:`~pushplan.planning.final_orientation`) and what the simulations on this page
    found (:meth:`~pushplan.sim.montecarlo.MonteCarloResult.describe`), in the words of
    ``plan``, ``simulate`` and ``validate``."""
    from .planning import final_orientation

    fp = plan.final_pose
    ends = final_orientation(plan, part, wiggle=wiggle).describe()
    if plan.ok:
        s = (f"Push corner {plan.corner_index} with the tool turned by γ = "
             f"{_deg(plan.gamma, 1)}, moving along ψ = {_deg(plan.psi, 1)} for "
             f"{_f(plan.push_distance, 0)} mm: the part ends at ({_f(fp.x, 1)}, {_f(fp.y, 1)}) "
             f"mm, {ends}, from anywhere in the uncertainty set (it fits "
             f"{_f(plan.scale)} times).")
    else:
        tx, ty, tt = plan.tolerated
        s = (f"No plan (exit status 1): the planner does not promise a push for the whole "
             f"uncertainty set. The best, corner {plan.corner_index}, tolerates ±{_f(tx)} mm, "
             f"±{_f(ty)} mm, ±{_deg(tt)} (scale {_f(plan.scale)}); pushed anyway, the part "
             f"would end at {ends}.")
    sims = " ".join(f"Simulated ({r.describe()})." for r in results)
    return f'<p class="lead">{_e(s)}</p>' + (f'<p class="lead">{_e(sims)}</p>' if sims else "")


def _part_section(plan: PushPlan, part: Part, tool: Tool, tool_name: str,
                  images: Callable[[str], bytes]) -> Section:
    rows = [("name", part.name), ("vertices", str(len(part.outline))),
            ("centre of mass (B)", f"({_f(part.com[0])}, {_f(part.com[1])}) mm"),
            ("mass", _f(part.mass_kg * 1e3, 1, " g") if math.isfinite(part.mass)
             else "not given"),
            ("area", _f(part.area, 0, " mm²"))]
    trows = [("name", tool_name),
             ("finger N at γ = 0", f"({_f(tool.finger_n[0])}, {_f(tool.finger_n[1])}) mm"),
             ("finger M at γ = 0", f"({_f(tool.finger_m[0])}, {_f(tool.finger_m[1])}) mm"),
             ("finger spread", _f(tool.spread, 1, " mm")),
             ("finger radius", _f(tool.finger_radius, 1, " mm"))]

    def table(rs: Sequence[tuple[str, str]]) -> str:
        return "<table>" + "".join(f"<tr><th>{_e(k)}</th><td>{_e(v)}</td></tr>"
                                   for k, v in rs) + "</table>"

    body = (f'<div class="grid"><div><h3>Part</h3>{table(rows)}</div>'
            f"<div><h3>Tool</h3>{table(trows)}</div></div>"
            + _figure(images("part-tool"), "the part and the tool",
                      "Left: the part in its own frame B with the vertex numbers of its file "
                      "and the pushed corner. Right: the tool's fingers at γ = 0 and at the "
                      "planned γ.")
            + _figure(images("push-world"), "the push in the world",
                      "The push in the world: the part at its nominal start pose (blue, the "
                      "grey outlines at ±ε_θ) and at its predicted final pose (green), the "
                      "fingers at the start and at the end, the tool's path."))
    return Section("part", "The part and the tool", body)


def _plan_section(plan: PushPlan) -> Section:
    warn = "".join(f'<div class="warning">{_e(w)}</div>' for w in plan.warnings)
    body = (plan_table_html(plan) + warn + "<h3>Every corner, best first</h3>"
            + _corners_table(plan)
            + '<p class="note">scale: how many times the uncertainty set fits the corner\'s '
              "capture region (>= 1: the plan holds); margin: the lateral room left at the "
              "given uncertainty.</p>")
    return Section("plan", "The plan", body)


def _tiers_caption(plan: PushPlan, alpha_deg: float) -> str:
    """The caption of the capture-set figure: the tier the plan rests on and its scale."""
    scales = dict(plan.tier_scales)
    tier = plan.capture.value
    rests = (f"The plan rests on the {tier} tier: the set fits it {scales[tier]:.2f} times "
             "over" if tier in scales else "No tier holds the set")
    others = ", ".join(f"{t} {sc:.2f}" for t, sc in plan.tier_scales if t != tier)
    starts = (" Circles and squares: the starts of the paper's Figs. 13 and 14 (eq. 10)."
              if abs(alpha_deg - 90.0) < 1e-6 else "")
    return (f"Fig. 4 with the capture set of corner {plan.corner_index} (docs/capture.md): "
            "cells captured in the simulator under every pressure model (simulated) and "
            "proven for every support pressure (guaranteed); hatched, the paper's region "
            f"(eqs. 2–7) on the set's grid; in red the uncertainty band. {rests} (scale of "
            f"the other tiers: {others or 'none'}).{starts}")


def _figures_section(plan: PushPlan, images: Callable[[str], bytes],
                     extra: Sequence[tuple[str, str, str]] = (),
                     tiers: bool = False) -> Section:
    parts = [_figure(images("fig4-capture-tiers"), "Fig. 4 capture set tiers",
                     _tiers_caption(plan, math.degrees(plan.alpha)))] if tiers else []
    parts += [
        _figure(images("fig4-capture-region"), "Fig. 4 capture region",
                f"Fig. 4 for corner {plan.corner_index}: the capture region of stage 2 "
                f"(eqs. 2–7; solid at μ_c = {plan.mu_contact:g}, dashed at μ_c = 0) and the "
                "uncertainty set (red) placed in it. Inside, the first finger turns the part "
                "towards the other."),
        _figure(images("fig8-stage3"), "Fig. 8 stage 3",
                f"Fig. 8 for corner {plan.corner_index} at γ = {_deg(plan.gamma, 1)}: (a) the "
                "CoM path while both fingers touch (eq. 12), (b) its height ᴳT_y (eq. 13); the "
                "part comes to rest at the minimum ϑ_f."),
    ]
    for key, alt, caption in extra:
        parts.append(_figure(images(key), alt, caption))
    return Section("figures", f"Figures for corner {plan.corner_index}", "".join(parts))


def _path_section(plan: PushPlan, part: Part, options: dict[str, Any]) -> Section:
    """The robot's waypoints (:func:`pushplan.path.robot_path` with ``options``)."""
    from .path import robot_path

    if not plan.ok:
        return Section("path", "The robot path",
                       '<p class="note">No robot path: the plan is '
                       f'{_e(plan.status.value)} (<code>pushplan plan ... --path FILE '
                       "--force-path</code> writes one anyway).</p>")
    try:
        path = robot_path(plan, part, **options)
    except InputError as exc:
        return Section("path", "The robot path",
                       f'<p class="note">No robot path for this plan: {_e(exc)}.</p>')
    head = ("waypoint", "t [s]", "tool x, y [mm]", "z [mm]", "tool θ", "finger N [mm]",
            "finger M [mm]", "opening [mm]")
    rows = ["<table><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>"]
    for w in path.waypoints:
        cells = (w.name, _f(w.time), f"{_f(w.tool.x, 1)}, {_f(w.tool.y, 1)}", _f(w.z, 1),
                 _deg(w.tool.theta, 1), f"{_f(w.finger_n[0], 1)}, {_f(w.finger_n[1], 1)}",
                 f"{_f(w.finger_m[0], 1)}, {_f(w.finger_m[1], 1)}", _f(w.opening, 1))
        rows.append("<tr>" + "".join(f"<td>{_e(c)}</td>" if k == 0 else
                                     f'<td class="num">{_e(c)}</td>'
                                     for k, c in enumerate(cells)) + "</tr>")
    rows.append("</table>")
    g = path.grasp
    warn = "".join(f'<div class="warning">{_e(w)}</div>' for w in path.warnings)
    body = ("".join(rows) + warn
            + f'<p class="note">World frame; the tool pose is that of the tool file\'s frame '
              f"(fingers at γ = 0); z is the finger tips' height above the support (part "
              f"{_f(path.part_height, 1)} mm{' assumed' if path.part_height_assumed else ''}"
              f", transit {_f(path.transit_height, 1)} mm: the tool turns only there, and "
              f"every move off the push keeps {_f(path.clearance, 1)} mm from the part). "
              f"The approach leaves {_f(path.clearance, 0)} mm of travel "
              f"before the earliest contact any pose of the uncertainty set allows; finger "
              f"{_e(path.first_finger)} touches first at the nominal pose. Times at "
              f"{_f(path.speed, 0)} mm/s. The grasp closes on a line through the centre of "
              f"mass at {_deg(g.axis, 1)}, {_f(g.width, 1)} mm wide, needing finger friction "
              f"{_f(g.friction_needed)}. <code>pushplan plan ... --path FILE.json|.csv</code> "
              "writes it for a robot program.</p>")
    return Section("path", "The robot path", body)


def _fig11(plan: PushPlan, part: Part, tool: Tool) -> Any:
    """Fig. 11 for the plan's corner, γ and μ_c (the effective corner for round fingers)."""
    from .mechanics.friction import friction_ambiguity

    pc = part.corner(plan.corner_index, plan.finger_radius)
    # A 0.5° scan (its ends refined by Brent) finds the interval as well, 15 times faster.
    fa = friction_ambiguity(pc.corner, tool.with_rotation(plan.gamma), plan.mu_contact,
                            scan_step=math.radians(0.5))
    return fa.plot()


def _download_section(plan: PushPlan) -> Section:
    from .plan_io import plan_text

    text = plan_text(plan)
    data = base64.b64encode(text.encode("utf-8")).decode("ascii")
    name = f"{plan.part_name}-plan.json"
    body = (f'<p><a class="download" download="{_e(name)}" '
            f'href="data:application/json;base64,{data}">Download the plan (JSON)</a></p>'
            '<p class="note">The same JSON as <code>pushplan plan --json</code> (mm, degrees; '
            "the full plan in radians under <code>plan</code>); "
            "<code>pushplan.plan_io.load_plan</code> reads it back.</p>")
    return Section("download", "The plan as JSON", body)


#: MuJoCo's push speed in the report's Monte Carlo (mm/s; see docs/mujoco.md).
MUJOCO_SPEED = 50.0


@dataclass(frozen=True)
class EngineRuns:
    """Per-push results of one engine's Monte Carlo (for the scatter plot).

    Attributes
    ----------
    engine : str
    starts, finals : ndarray, shape (n, 3)
        The start and final poses (x, y, θ) of the part's frame B.
    success : ndarray of bool, shape (n,)
    """

    engine: str
    starts: Any
    finals: Any
    success: Any


def own_monte_carlo(plan: PushPlan, part: Part, trials: int, seed: int,
                    wiggle: Any = None, speed: float | None = None) -> Any:
    """The plan's Monte Carlo in the own quasi-static simulator: start poses uniform on the
    uncertainty box, a random support pressure distribution per push (condition 4)."""
    from .sim.montecarlo import DEFAULT_PRESSURE, RESOLUTION_MM, monte_carlo
    from .sim.plan_scene import scene_from_plan

    return monte_carlo(scene_from_plan(plan, part, wiggle=wiggle, speed=speed), plan.uncertainty,
                       trials=trials, seed=seed, pressure=DEFAULT_PRESSURE,
                       resolution=RESOLUTION_MM)


def mujoco_monte_carlo(plan: PushPlan, part: Part, trials: int, seed: int,
                       wiggle: Any = None, speed: float | None = None,
                       ) -> tuple[Any, EngineRuns]:
    """The same draws of start poses (the seed's first ``trials``) pushed in MuJoCo."""
    from dataclasses import replace

    import numpy as np

    from .sim.montecarlo import RESOLUTION_MM, Uncertainty, sample_scenes, summarise
    from .sim.mujoco import MujocoSettings, run_pushes
    from .sim.plan_scene import scene_from_plan

    cfg = MujocoSettings(speed=MUJOCO_SPEED)
    unc = Uncertainty(*plan.uncertainty)
    scenes = sample_scenes(scene_from_plan(plan, part, wiggle=wiggle, speed=speed), unc, trials,
                           seed)
    outs = run_pushes(scenes, cfg, desc="mujoco")
    pose = np.array([[o.final_pose.x, o.final_pose.y, o.final_pose.theta] for o in outs])
    com = np.array([o.final_pose.apply(np.asarray(part.com)) for o in outs])
    per = {"pose": pose, "com": com, "success": np.array([o.success for o in outs]),
           "settle": np.array([o.settle_distance for o in outs]),
           "valid": np.ones(len(outs), dtype=bool)}
    res = summarise(per, unc, RESOLUTION_MM, seed=seed,
                    pressure="spread over the outline", wiggle=wiggle,
                    settle_tolerance=cfg.settle_tolerance)
    starts = np.array([[sc.part_pose.x, sc.part_pose.y, sc.part_pose.theta] for sc in scenes])
    return replace(res, engine="mujoco"), EngineRuns("mujoco", starts, pose, per["success"])


def monte_carlo_table_html(results: Sequence[Any]) -> str:
    """Monte Carlo results (:class:`pushplan.sim.montecarlo.MonteCarloResult`) as a table."""
    head = ("engine", "pushes", "success", "final θ mean", "Δθ (range)", "CoM x range",
            "CoM y range", "settled within", "entropy before", "entropy after",
            "reduction", "reduction ≥")
    rows = ['<div class="wide"><table class="mc"><tr>'
            + "".join(f"<th>{h}</th>" for h in head) + "</tr>"]
    for r in results:
        cells = (r.engine, f"{r.valid}", _f(100 * r.success_rate, 0, " %"),
                 _deg(r.theta_final.mean), _deg(r.theta_final.range),
                 _f(r.x_final.range, 2, " mm"), _f(r.y_final.range, 2, " mm"),
                 _f(r.push_distance.median, 0, " mm (median)"),
                 _f(r.entropy_initial_bits, 1, " bits"), _f(r.entropy_final_bits, 1, " bits"),
                 _f(r.entropy_bits, 1, " bits"), _f(r.entropy_bound_bits, 1, " bits"))
        rows.append("<tr>" + "".join(f"<td>{_e(c)}</td>" if k == 0 else
                                     f'<td class="num">{_e(c)}</td>'
                                     for k, c in enumerate(cells)) + "</tr>")
    rows.append("</table></div>")
    return "".join(rows)


def _mujoco_available() -> bool:
    try:
        import mujoco  # noqa: F401
    except ImportError:
        return False
    return True


def _simulation_section(plan: PushPlan, part: Part, tool: Tool, trials: int, seed: int,
                        mujoco_trials: int, wiggle: Any = None, speed: float | None = None,
                        ) -> tuple[Section, dict[str, bytes], list[Any]]:
    notes: list[str] = []
    if not math.isfinite(plan.push_distance):
        return Section("simulation", "Monte Carlo simulation",
                       '<p class="note">No finite push distance: nothing to simulate.</p>'), \
            {}, []
    results = [own_monte_carlo(plan, part, trials, seed, wiggle, speed)]
    runs: list[EngineRuns] = []
    if mujoco_trials > 0 and _mujoco_available():
        res, run = mujoco_monte_carlo(plan, part, mujoco_trials, seed, wiggle, speed)
        results.append(res)
        runs.append(run)
    elif mujoco_trials > 0:
        notes.append('<p class="note">MuJoCo is not installed (<code>pip install '
                     "'pushplan[sim]'</code>): no MuJoCo results.</p>")
    body = (monte_carlo_table_html(results) + "".join(notes)
            + f'<p class="note">Start poses drawn uniformly from the uncertainty box (seed '
              f"{seed}; MuJoCo pushes the same first draws). The own quasi-static simulator "
              "draws a random support pressure distribution for every push (condition 4: "
              f"unknown); MuJoCo pushes at {MUJOCO_SPEED:g} mm/s with the pressure spread "
              "over the outline (docs/mujoco.md). Success: the corner ends between the "
              "fingers. Part entropy (Sanderson [13]) in cells of 0.1 mm, 0.1 mm and 0.1°: "
              "before, uniform over the box; after, the final poses binned (the reduction), "
              "and a lower bound of the reduction from their ranges (docs/montecarlo.md).</p>")
    if runs:
        from .plotting import figure_png, plot_monte_carlo

        png = figure_png(plot_monte_carlo(plan, runs))
        body += _figure(png, "Monte Carlo final poses",
                        "MuJoCo's pushes: each push's final orientation against its start "
                        "(left) and the final position of the part's frame against the plan's "
                        "prediction (right).")
    return Section("simulation", "Monte Carlo simulation", body), {}, results


def report_html(plan: PushPlan, part: Part, tool: Tool, *, tool_name: str = "tool",
                trials: int = 200, seed: int = 0, mujoco_trials: int = 20,
                path_options: dict[str, Any] | None = None,
                sim_speed: float | None = None,
                capture_set: CaptureSet | None = None) -> str:
    """The report page for ``plan`` of ``part`` with ``tool`` (at γ = 0) as one HTML string.

    Parameters
    ----------
    plan : PushPlan
    part : Part
    tool : Tool
        The tool the plan is for, its fingers at γ = 0.
    tool_name : str
    trials : int
        Monte Carlo pushes of the own simulator.
    seed : int
        Seed of the Monte Carlo sampling.
    mujoco_trials : int
        Monte Carlo pushes in MuJoCo where it is installed (0: none).
    path_options : dict, optional
        Keywords of :func:`pushplan.path.robot_path` (speed, clearance, heights, wiggle).
    sim_speed : float, optional
        The simulated pushes' tool speed (default relative to the part's size,
        :func:`pushplan.sim.plan_scene.scene_from_plan`).
    capture_set : CaptureSet, optional
        The capture set of the plan's corner (:func:`plan_capture_set`) when the plan rests
        on one: the figures then show its tiers with the plan's band beside Fig. 4.
    """
    from ._version import __version__
    from .plotting import figure_png, plan_figures, plot_part, plot_tool, pyplot

    if not isinstance(trials, int) or trials < 1:
        raise InputError("trials", trials, "a number of trials >= 1")
    figs = plan_figures(plan, part, tool, capture_set=capture_set)
    figs["fig11-friction"] = _fig11(plan, part, tool)
    plt = pyplot()
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
    plot_part(part, a1, pushed=plan.corner_index)
    plot_tool(tool, a2, gamma=plan.gamma)
    fig.tight_layout()
    figs["part-tool"] = fig
    pngs = {k: figure_png(f) for k, f in figs.items()}
    if not isinstance(mujoco_trials, int) or mujoco_trials < 0:
        raise InputError("mujoco_trials", mujoco_trials, "a number of trials >= 0")
    # The page's simulations push without wiggling (a wiggled push costs some seconds in
    # the simulator; `pushplan simulate --wiggle` runs them), as the plan's check does.
    wiggle = None
    sim, sim_pngs, results = _simulation_section(plan, part, tool, trials, seed,
                                                 mujoco_trials, wiggle, sim_speed)
    pngs.update(sim_pngs)
    sections = [_part_section(plan, part, tool, tool_name, pngs.__getitem__),
                _plan_section(plan), _path_section(plan, part, path_options or {}),
                _figures_section(plan, pngs.__getitem__, [(
                    "fig11-friction", "Fig. 11 friction cones",
                    f"Fig. 11 for corner {plan.corner_index} at μ_c = {plan.mu_contact:g}: the "
                    "friction cones at the two contacts and the lines u and v (left); the part "
                    "may rest wherever its CoM lies between them, the orientations shaded on "
                    "the right (eq. 17). Wiggling the fingers brings it back to ϑ_f.")],
                    tiers=capture_set is not None),
                sim, _download_section(plan)]
    nav = "".join(f'<a href="#{s.id}">{_e(s.title)}</a>' for s in sections)
    body = "".join(f'<section id="{s.id}"><h2>{_e(s.title)}</h2>{s.body}</section>'
                   for s in sections)
    title = f"pushplan report: {plan.part_name}"
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{_e(title)}</title><style>{_CSS}</style></head><body>"
            f"<header><h1>Push plan for {_e(plan.part_name)}</h1>{_badges(plan)}"
            f"{_summary(plan, part, results, wiggle is not None)}</header><nav>{nav}</nav>{body}"
            f"<footer>pushplan {_e(__version__)} · Balorda &amp; Bajd, Reducing positioning "
            "uncertainty of objects by robot pushing, IEEE Trans. Robotics and Automation, "
            "1994.</footer></body></html>\n")


def plan_capture_set(plan: PushPlan, part: Part, tool: Tool, *,
                     resolution: tuple[float, float] | None = None,
                     clearance: float | None = None, cache: Any = None,
                     progress: bool | None = None) -> CaptureSet | None:
    """The capture set a plan of :func:`pushplan.sim.verify.plan_checked` rests on, from
    ``cache`` (default :class:`~pushplan.sim.capture.CaptureCache`), or None for a plan
    that rests on none (``capture`` analytic or none).

    ``resolution`` and ``clearance`` are those the plan was made with (default, as
    ``plan_checked``'s, those of the part). The set is looked up under the options the
    planner asked for: the plan's corner and μ_c, and with a target ω the orientations of
    the band widened as the planner widens it (:func:`~pushplan.planning.capture_window`);
    a set not in the cache is computed again.
    """
    from .planning import capture_window, default_clearance
    from .sim.capture import CaptureCache, default_resolution

    if plan.capture.value not in ("guaranteed", "simulated"):
        return None
    window = capture_window(plan.theta_f, plan.pose.theta, plan.uncertainty[2],
                            plan.target if math.isfinite(plan.target) else None)
    store = cache if cache is not None else CaptureCache()
    cs: CaptureSet = store.get(
        part, tool, corner=plan.corner_index, mu_contact=plan.mu_contact,
        resolution=default_resolution(part) if resolution is None else resolution,
        clearance=default_clearance(part) if clearance is None else clearance,
        theta_window=window, progress=progress)
    return cs


def write_report(text: str, path: str | os.PathLike[str], *, force: bool = False,
                 field: str = "--output") -> None:
    """Write the page atomically (refusing to overwrite unless ``force``)."""
    from .output import write_atomic

    write_atomic(path, text, force=force, field=field)
