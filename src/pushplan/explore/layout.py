"""The explorer page's layout: its style, the controls (part and tool pickers and uploads,
the nominal pose, its uncertainty, μ_c and the target ω) on the left, the views (the
capture map of Fig. 4, the plan's table and warnings, the animation, the checks and the
downloads) on the right, and the pieces the callbacks fill in.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..errors import PushplanError
from ..io import PartSpec
from ..planning import PushPlan
from .settings import _SAFE_NAME, ANIMATION_FRAMES, MUJOCO_TRIALS
from .state import Explorer

_CSS = """
body { font-family: system-ui, sans-serif; margin: 0; color: #222; }
header { background: #123; color: #fff; padding: 8px 16px; }
header h1 { font-size: 18px; margin: 0; display: inline; }
header span { margin-left: 12px; font-size: 13px; color: #cde; }
.main { display: flex; gap: 12px; padding: 10px; }
.controls { width: 330px; flex: none; font-size: 13px; }
.controls label.field { display: block; font-weight: 600; margin-top: 8px; }
.controls input[type=number] { width: 80px; }
.views { flex: 1; min-width: 0; }
.row { display: flex; gap: 10px; }
.row > div { flex: 1; min-width: 0; }
.upload { border: 1px dashed #889; padding: 6px; text-align: center; margin-top: 4px;
          cursor: pointer; font-size: 12px; }
table.plan { border-collapse: collapse; font-size: 12px; }
table.plan th { text-align: left; padding: 2px 8px 2px 0; font-weight: 500; color: #555; }
table.plan td { padding: 2px 0; font-family: ui-monospace, monospace; }
.warn { color: #8a4b00; font-size: 12px; margin: 2px 0; }
.error { color: #b00020; font-size: 13px; }
.verdict { font-size: 12px; background: #eef3f8; padding: 4px 6px; margin: 4px 0; }
.badge { display: inline-block; padding: 1px 8px; border-radius: 8px; color: #fff; }
.badge.ok { background: #2e7d32; } .badge.no-plan { background: #c62828; }
button { margin: 2px 4px 2px 0; }
"""


def _options(table: dict[str, str]) -> list[dict[str, str]]:
    return [{"label": label, "value": key} for key, label in table.items()]


def _slider(dcc: Any, ident: str, low: float, high: float, step: float, value: float,
            marks: Sequence[float]) -> Any:
    return dcc.Slider(id=ident, min=low, max=high, step=step, value=value,
                      marks={m: f"{m:g}" for m in marks}, updatemode="drag")


def _part_info(spec: PartSpec) -> str:
    part = spec.part
    holes = f", {len(part.holes)} holes" if part.holes else ""
    return (f"{part.name}: {len(part.outline)} vertices{holes}, centre of mass "
            f"({part.com[0]:.3f}, {part.com[1]:.3f}) mm")


def _plan_table(html: Any, plan: PushPlan) -> Any:
    from ..report import plan_rows

    rows = [html.Tr([html.Th(k), html.Td(v, id=f"plan-{_SAFE_NAME.sub('-', k)}")])
            for k, v in plan_rows(plan)]
    return html.Table(rows, className="plan", id="plan-rows")


def _number(dcc: Any, ident: str, value: float, step: float) -> Any:
    return dcc.Input(id=ident, type="number", value=value, step=step, debounce=False)


def _start_friction(explorer: Explorer, tool_key: str | None) -> float:
    """μ_c of the first tool file, the friction slider's start (0 without one, or when it
    does not load)."""
    mu0 = 0.0
    if tool_key is not None:
        try:
            mu0 = explorer.tool(tool_key).mu_contact or 0.0
        except PushplanError:
            mu0 = 0.0
    return mu0


def page_layout(explorer: Explorer, pose: Sequence[float], uncertainty: Sequence[float],
                target_deg: float | None) -> Any:
    """The page: its header, then the controls (the first part and tool of ``explorer``
    selected, the given start values) beside the views."""
    from dash import html

    controls = _controls(explorer, pose, uncertainty, target_deg)
    return html.Div([
        html.Header([html.H1("pushplan explore"),
                     html.Span("Balorda & Bajd 1994: plan a sensorless two-finger push")]),
        html.Div(className="main", children=[controls, _views()]),
    ])


def _controls(explorer: Explorer, pose: Sequence[float], uncertainty: Sequence[float],
              target_deg: float | None) -> Any:
    """The controls: the pickers and uploads, the pose, the uncertainty, μ_c, ω and the
    line of the last error (mm and degrees)."""
    from dash import dcc, html

    first_part = next(iter(explorer.parts), None)
    first_tool = next(iter(explorer.tools), None)
    mu0 = _start_friction(explorer, first_tool)
    controls = html.Div(className="controls", children=[
        html.Label(className="field", children="Part"),
        dcc.Dropdown(id="part", options=_options(explorer.parts), value=first_part,
                     clearable=False),
        dcc.Upload(id="part-upload", className="upload", children=html.Div(
            "Drop or choose a part file (YAML, JSON, DXF, SVG, STL)")),
        html.Div(id="part-info", style={"fontSize": "12px", "marginTop": "4px"}),
        html.Label(className="field", children="Tool"),
        dcc.Dropdown(id="tool", options=_options(explorer.tools), value=first_tool,
                     clearable=False),
        dcc.Upload(id="tool-upload", className="upload",
                   children=html.Div("Drop or choose a tool file (YAML, JSON)")),
        html.Label(className="field", children="Nominal pose x, y [mm], θ [deg]"),
        html.Div([_number(dcc, "pose-x", pose[0], 1), _number(dcc, "pose-y", pose[1], 1),
                  _number(dcc, "pose-theta", pose[2], 1)]),
        html.Label(className="field", children="Uncertainty ε_x [mm]"),
        _slider(dcc, "unc-x", 0, 20, 0.1, uncertainty[0], (0, 5, 10, 15, 20)),
        html.Label(className="field", children="Uncertainty ε_y [mm]"),
        _slider(dcc, "unc-y", 0, 20, 0.1, uncertainty[1], (0, 5, 10, 15, 20)),
        html.Label(className="field", children="Uncertainty ε_θ [deg]"),
        _slider(dcc, "unc-theta", 0, 45, 0.5, uncertainty[2], (0, 15, 30, 45)),
        html.Label(className="field", children="Finger friction μ_c"),
        _slider(dcc, "mu", 0, 1, 0.01, mu0, (0, 0.25, 0.5, 0.75, 1)),
        html.Label(className="field", children="Target orientation ω [deg]"),
        dcc.Checklist(id="free-target", options=[
            {"label": " let the planner choose ψ", "value": "free"}],
            value=[] if target_deg is not None else ["free"]),
        _slider(dcc, "target", -180, 180, 1, 0.0 if target_deg is None else target_deg,
                (-180, -90, 0, 90, 180)),
        html.Div(id="message", className="error"),
    ])
    return controls


def _views() -> Any:
    """The views: the capture map beside the plan's status, verdict, table and warnings;
    the animation beside the checks and downloads; and the plan's store."""
    from dash import dcc, html

    views = html.Div(className="views", children=[
        html.Div(className="row", children=[
            html.Div([dcc.Graph(id="capture-map", config={"displaylogo": False})]),
            html.Div([
                html.Div(id="status"),
                html.Div(id="verdict", className="verdict"),
                html.Div(id="plan-table"),
                html.Div(id="warnings"),
            ]),
        ]),
        html.Div(className="row", children=[
            html.Div([
                dcc.Graph(id="animation", config={"displaylogo": False}),
                html.Div([html.Button("pause", id="play"), " frame ",
                          html.Span("0", id="anim-frame"),
                          f" of {ANIMATION_FRAMES} · ", html.Span(id="anim-summary")]),
                dcc.Interval(id="anim-tick", interval=150),
                dcc.Store(id="anim-data"),
            ]),
            html.Div([
                html.H4("Check the plan"),
                html.Div([html.Button("check in MuJoCo", id="mujoco"),
                          f" {MUJOCO_TRIALS} pushes (the nominal pose and draws from the set)"]),
                html.Div([html.Button("check in the own simulator", id="check-own"),
                          " the check of pushplan plan (a few seconds)"]),
                html.Div(html.Progress(id="check-progress", value="0", max="1")),
                html.Div(id="check-result"),
                dcc.Interval(id="check-poll", interval=500, disabled=True),
                dcc.Store(id="check-job"),
                html.H4("Downloads"),
                html.Button("plan JSON", id="get-plan"),
                html.Button("robot path CSV", id="get-path"),
                html.Button("HTML report", id="get-report"),
                dcc.Loading(html.Div(id="download-message", className="error")),
                dcc.Download(id="download"),
            ]),
        ]),
        dcc.Store(id="plan-store"),
    ])
    return views
