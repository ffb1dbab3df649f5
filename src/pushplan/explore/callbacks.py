"""The explorer page's callbacks: what the page does when its values change or a button
is pressed, registered on the Dash app in one step per concern (:func:`register_callbacks`),
and what they return: the replanned views (:func:`replan_outputs`, the plan of the paper's
stage-2 region, eqs. 2–7) and the downloaded files (:func:`downloads`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any, TypeVar

from .._serialize import _plain
from ..errors import InputError, PushplanError
from ..plan_io import plan_text
from ..planning import PushPlan
from .figures import push_animation
from .layout import _options, _part_info, _plan_table
from .settings import _SAFE_NAME, REPORT_TRIALS, VERDICT, _dash
from .state import Explorer

_F = TypeVar("_F", bound=Callable[..., Any])


def _callback(app: Any, *dependencies: Any, **options: Any) -> Callable[[_F], _F]:
    """``app.callback(...)`` as a typed decorator (Dash's is untyped)."""
    def register(f: _F) -> _F:
        app.callback(*dependencies, **options)(f)
        return f
    return register


def _plan_key(store: dict[str, Any]) -> str:
    """The identity of the page's plan (its part, tool and numbers)."""
    return json.dumps(store, sort_keys=True)


_ANIMATE_JS = """
function(n, data) {
    if (!data) { return [window.dash_clientside.no_update, ""]; }
    const k = (n || 0) % data.frames.length;
    const frame = data.frames[k];
    const traces = data.figure.data.map(function(t, i) {
        const f = frame[String(i)];
        return f ? Object.assign({}, t, {x: f.x, y: f.y}) : t;
    });
    return [{data: traces, layout: data.figure.layout}, String(k + 1)];
}
"""


def register_callbacks(app: Any, explorer: Explorer) -> None:
    """Every callback of the page on ``app``, in this order: the uploads, the plan, what a
    new plan sets off, the animation's player, the checks and the downloads."""
    _upload_callbacks(app, explorer)
    _plan_callbacks(app, explorer)
    _new_plan_callbacks(app, explorer)
    _player_callbacks(app)
    _check_callbacks(app, explorer)
    _download_callback(app, explorer)


def _upload_callbacks(app: Any, explorer: Explorer) -> None:
    """The part and tool uploads: the file stored and read (:meth:`Explorer.upload`), its
    picker entry added and selected, or its error on the message line."""
    dash = _dash()
    from dash import Input, Output, State

    def uploader(kind: str) -> Callable[[str | None, str | None], Any]:
        def upload(contents: str | None, filename: str | None) -> Any:
            return _upload(kind, contents, filename)
        return upload

    for kind in ("part", "tool"):
        app.callback(Output(kind, "options"), Output(kind, "value"),
                     Output("message", "children", allow_duplicate=True),
                     Input(f"{kind}-upload", "contents"), State(f"{kind}-upload", "filename"),
                     prevent_initial_call=True)(uploader(kind))

    def _upload(kind: str, contents: str | None, filename: str | None) -> Any:
        if not contents:
            raise dash.exceptions.PreventUpdate
        try:
            key = explorer.upload(kind, filename or "", contents)
        except PushplanError as exc:
            return dash.no_update, dash.no_update, f"{kind} upload: {exc}"
        table = explorer.parts if kind == "part" else explorer.tools
        return _options(table), key, ""


def _plan_callbacks(app: Any, explorer: Explorer) -> None:
    """The part's line, the target slider's switch, the tool file's μ_c and the replanning
    after every change of the page's values (:func:`replan_outputs`)."""
    from dash import Input, Output

    @_callback(app, Output("part-info", "children"), Input("part", "value"))
    def part_info(key: str | None) -> str:
        if key is None:
            return "no part"
        try:
            return _part_info(explorer.part(key))
        except PushplanError as exc:
            return f"error: {exc}"

    @_callback(app, Output("target", "disabled"), Input("free-target", "value"))
    def free_target(free: list[str] | None) -> bool:
        return bool(free)

    @_callback(app, Output("mu", "value"), Input("tool", "value"), prevent_initial_call=True)
    def tool_friction(key: str | None) -> float:
        try:
            return explorer.tool(key).mu_contact or 0.0 if key else 0.0
        except PushplanError:
            return 0.0

    @_callback(app,
               Output("capture-map", "figure"), Output("status", "children"),
               Output("verdict", "children"), Output("plan-table", "children"),
               Output("warnings", "children"), Output("plan-store", "data"),
               Output("message", "children"),
               Input("part", "value"), Input("tool", "value"), Input("pose-x", "value"),
               Input("pose-y", "value"), Input("pose-theta", "value"), Input("unc-x", "value"),
               Input("unc-y", "value"), Input("unc-theta", "value"), Input("mu", "value"),
               Input("target", "value"), Input("free-target", "value"))
    def update(part_key: str | None, tool_key: str | None, *values: Any) -> Any:
        out = replan_outputs(explorer, part_key, tool_key, *values)
        return (out["figure"], out["status"], out["verdict"], out["table"], out["warnings"],
                out["store"], out["message"])


def _new_plan_callbacks(app: Any, explorer: Explorer) -> None:
    """What a new plan sets off: its animation (:func:`push_animation`), and the result of
    a check of another plan cleared."""
    dash = _dash()
    from dash import Input, Output, State

    @_callback(app, Output("anim-data", "data"), Output("anim-summary", "children"),
               Output("anim-tick", "n_intervals"), Input("plan-store", "data"),
               prevent_initial_call=True)
    def animate(store: dict[str, Any] | None) -> Any:
        if not store:
            raise dash.exceptions.PreventUpdate
        plan = PushPlan.from_dict(store["plan"])
        try:
            anim = push_animation(plan, explorer.part(store["part"]).part)
        except Exception as exc:  # shown on the page, not lost in the server's log
            return None, f"no animation: {exc}", 0
        return {"figure": anim.figure, "frames": anim.frames}, anim.summary, 0

    @_callback(app, Output("check-result", "children"),
               Output("check-progress", "value", allow_duplicate=True),
               Input("plan-store", "data"), State("check-job", "data"),
               prevent_initial_call=True)
    def clear_check(store: dict[str, Any] | None, jid: str | None) -> Any:
        # A new plan: the result of a check of another plan goes (check_poll drops a
        # running one).
        job = explorer.jobs.get(jid or "")
        if store and job is not None and job.plan == _plan_key(store):
            raise dash.exceptions.PreventUpdate
        return "", "0"


def _player_callbacks(app: Any) -> None:
    """The animation's player: the frames drawn in the browser at each tick, and the
    play/pause button."""
    from dash import Input, Output

    app.clientside_callback(_ANIMATE_JS, Output("animation", "figure"),
                            Output("anim-frame", "children"),
                            Input("anim-tick", "n_intervals"), Input("anim-data", "data"))

    @_callback(app, Output("anim-tick", "disabled"), Output("play", "children"),
               Input("play", "n_clicks"), prevent_initial_call=True)
    def play(n: int | None) -> Any:
        paused = bool((n or 0) % 2)
        return paused, "play" if paused else "pause"


def _check_callbacks(app: Any, explorer: Explorer) -> None:
    """The checks of the plan (:meth:`Explorer.start_check`): a button starts one in a
    thread, a poll shows its progress and then its result."""
    dash = _dash()
    from dash import Input, Output, State

    buttons = (Output("mujoco", "disabled", allow_duplicate=True),
               Output("check-own", "disabled", allow_duplicate=True))

    @_callback(app, Output("check-job", "data"), Output("check-poll", "disabled"),
               Output("check-result", "children", allow_duplicate=True), *buttons,
               Input("mujoco", "n_clicks"), Input("check-own", "n_clicks"),
               State("plan-store", "data"), prevent_initial_call=True)
    def check(_a: Any, _b: Any, store: dict[str, Any] | None) -> Any:
        if not store:
            return None, True, "no plan to check", False, False
        engine = "mujoco" if dash.ctx.triggered_id == "mujoco" else "own"
        plan = PushPlan.from_dict(store["plan"])
        jid = explorer.start_check(plan, store["part"], engine)
        explorer.jobs[jid].plan = _plan_key(store)
        return jid, False, "running ...", True, True

    @_callback(app, Output("check-progress", "value"), Output("check-progress", "max"),
               Output("check-result", "children", allow_duplicate=True),
               Output("check-poll", "disabled", allow_duplicate=True), *buttons,
               Input("check-poll", "n_intervals"), State("check-job", "data"),
               State("plan-store", "data"), prevent_initial_call=True)
    def check_poll(_n: Any, jid: str | None, store: dict[str, Any] | None) -> Any:
        job = explorer.jobs.get(jid or "")
        if job is None or store is None or job.plan != _plan_key(store):
            return "0", "1", "", True, False, False  # none, or a check of another plan
        with job.lock:
            done = job.done
        if not job.finished:
            return (str(done), str(job.total), f"pushing: {done} of {job.total} done", False,
                    True, True)
        return str(done), str(job.total), job.error or job.result, True, False, False


def _download_callback(app: Any, explorer: Explorer) -> None:
    """The download buttons: the plan's JSON, the robot path's CSV or the HTML report
    (:func:`downloads`), or the reason there is none."""
    dash = _dash()
    from dash import Input, Output, State

    @_callback(app, Output("download", "data"), Output("download-message", "children"),
               Input("get-plan", "n_clicks"), Input("get-path", "n_clicks"),
               Input("get-report", "n_clicks"), State("plan-store", "data"),
               prevent_initial_call=True)
    def download(_a: Any, _b: Any, _c: Any, store: dict[str, Any] | None) -> Any:
        if not store:
            return dash.no_update, "no plan to download"
        which = dash.ctx.triggered_id
        try:
            name, text = downloads(explorer, store, str(which))
        except PushplanError as exc:
            return dash.no_update, str(exc)
        return {"content": text, "filename": name}, ""


def replan_outputs(ex: Explorer, part_key: str | None, tool_key: str | None, x: Any,
                   y: Any, th: Any, ux: Any, uy: Any, ut: Any, mu: Any, target: Any,
                   free: Any) -> dict[str, Any]:
    """What the page shows after a change of its values: the plan of :meth:`Explorer.replan`
    (the paper's region; :data:`VERDICT` says what it rests on), its capture map, status,
    table and warnings, and the plan for the other callbacks (``store``); ``message`` is the
    one-line error of bad values (the other outputs then stay as they are)."""
    dash = _dash()
    from dash import html

    nothing = dash.no_update
    blank = {"figure": nothing, "status": nothing, "verdict": nothing, "table": nothing,
             "warnings": nothing, "store": nothing}
    if part_key is None or tool_key is None:
        return {**blank, "message": "pick a part and a tool"}
    numbers = {"pose x": x, "pose y": y, "pose θ": th, "ε_x": ux, "ε_y": uy, "ε_θ": ut,
               "μ_c": mu}
    for label, v in numbers.items():
        if not isinstance(v, (int, float)) or not math.isfinite(v):
            return {**blank, "message": f"{label}: expected a number, got {v!r}"}
    try:
        plan = ex.replan(part_key, tool_key, (x, y, th), (ux, uy, ut), mu,
                         None if free else float(target))
        figure = ex.capture_map(part_key, tool_key, plan)
    except PushplanError as exc:
        return {**blank, "message": str(exc)}
    status = html.Span(plan.status.value, className=f"badge {plan.status.value}",
                       id="plan-status")
    warnings = [html.P(f"warning: {w}", className="warn") for w in plan.warnings]
    store = {"plan": _plain(plan.to_dict()), "part": part_key, "tool": tool_key}
    return {"figure": figure, "status": status,
            "verdict": "verdict tier: " + VERDICT[plan.status.value],
            "table": _plan_table(html, plan), "warnings": warnings, "store": store,
            "message": ""}


def downloads(explorer: Explorer, store: dict[str, Any], which: str) -> tuple[str, str]:
    """The file a download button gives: ``get-plan`` (the plan's JSON,
    :func:`pushplan.planning.plan_to_json`), ``get-path`` (the robot path's CSV,
    :func:`pushplan.path.path_to_csv`, for an ``ok`` plan) or ``get-report`` (the HTML report,
    :func:`pushplan.report.report_html`, with REPORT_TRIALS own-simulator pushes and no
    MuJoCo); returns (file name, text)."""
    plan = PushPlan.from_dict(store["plan"])
    spec = explorer.part(store["part"])
    tool = explorer.tool(store["tool"])
    stem = _SAFE_NAME.sub("_", plan.part_name)
    if which == "get-plan":
        return (f"{stem}-plan.json", plan_text(plan))
    if which == "get-path":
        if not plan.ok:
            raise InputError("robot path", plan.status.value,
                             "an ok plan (the uncertainty set does not fit)")
        from ..path import path_to_csv, robot_path

        return f"{stem}-path.csv", path_to_csv(robot_path(plan, spec.part, tool_name=tool.name))
    from ..report import report_html

    return (f"{stem}-report.html", report_html(plan, spec.part, tool.tool, tool_name=tool.name,
                                               trials=REPORT_TRIALS, mujoco_trials=0))
