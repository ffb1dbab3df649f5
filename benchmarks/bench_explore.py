"""Replanning time of ``pushplan explore`` after a slider move, as ratios against a bare
:func:`pushplan.planning.plan_push` call of the same run.

The page's app is built in process (no browser, no socket) and its replanning callback is
called as the browser calls it: an HTTP POST to Dash's ``/_dash-update-component`` through
Flask's test client, the ε_θ slider stepping over ``--moves`` values (one step of 0.5°
each). Its answer holds everything the page redraws after the move: Fig. 4 (the capture
region read from the page's cache after the first move), the plan's table and warnings.
Printed: the median and the slowest of

- the bare ``plan_push`` for the same values (the baseline),
- the page's replanning function (``pushplan.explore.replan_outputs``) without HTTP,
- the callback over HTTP (Dash's JSON included): the figure the target is about (<= 0.5 s),
- the first move, before the capture region is cached,
- the animation that follows a move (the own simulator, 5 pushes; it does not hold up
  the table),
- for comparison, the checked plan (``pushplan.sim.verify.plan_checked``: plan_push and
  its check in the simulator), which the page does not run on a move.

    python benchmarks/bench_explore.py [--moves 20]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PART = ROOT / "examples" / "parts" / "paper-alpha90-row5.yaml"
TOOL = ROOT / "examples" / "tools" / "paper-tool.yaml"
POSE = (200.0, 100.0, 10.0)
UNC = (2.0, 2.0)
TARGET = 0.0


def _payload(app, inputs: dict[str, object], changed: str) -> tuple[str, dict[str, object]]:
    """The request the browser sends for the replanning callback."""
    key = next(k for k in app.callback_map if "capture-map.figure" in k)
    spec = app.callback_map[key]
    outputs = [{"id": o.split(".")[0], "property": o.split(".")[1]}
               for o in key.strip(".").split("...")]
    ins = [{"id": i["id"], "property": i["property"], "value": inputs[i["id"]]}
           for i in spec["inputs"]]
    return key, {"output": key, "outputs": outputs, "inputs": ins,
                 "changedPropIds": [changed], "state": []}


def _median_max(xs: list[float]) -> str:
    return f"median {1000 * statistics.median(xs):8.1f} ms   max {1000 * max(xs):8.1f} ms"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=20, help="slider moves (default 20)")
    args = ap.parse_args()

    from pushplan.explore import Explorer, create_app, push_animation, replan_outputs
    from pushplan.io import load_part_spec, load_tool
    from pushplan.planning import PushPlan, plan_push
    from pushplan.sim.capture import CaptureCache
    from pushplan.sim.verify import plan_checked

    spec, tool = load_part_spec(PART), load_tool(TOOL)
    mu = tool.mu_contact or 0.0
    values = [5.0 + 0.5 * (k % 10) for k in range(args.moves)]

    def bare(et: float) -> PushPlan:
        return plan_push(spec.part, tool.tool, (POSE[0], POSE[1], math.radians(POSE[2])),
                         (UNC[0], UNC[1], math.radians(et)), mu_contact=mu,
                         target=math.radians(TARGET), corner=spec.corner)

    bare(values[0])  # imports and first-call costs out of the timings
    explorer = Explorer([PART], [TOOL])
    app = create_app(explorer)
    client = app.server.test_client()
    inputs: dict[str, object] = {
        "part": str(PART), "tool": str(TOOL), "pose-x": POSE[0], "pose-y": POSE[1],
        "pose-theta": POSE[2], "unc-x": UNC[0], "unc-y": UNC[1], "unc-theta": values[0],
        "mu": mu, "target": TARGET, "free-target": []}
    key, body = _payload(app, inputs, "unc-theta.value")

    def http(et: float) -> dict[str, object]:
        for i in body["inputs"]:  # type: ignore[union-attr]
            if i["id"] == "unc-theta":
                i["value"] = et
        r = client.post("/_dash-update-component", data=json.dumps(body),
                        content_type="application/json")
        assert r.status_code == 200, r.data[:300]
        return json.loads(r.data)

    t0 = time.perf_counter()
    first = http(values[0])
    t_first = time.perf_counter() - t0
    assert "plan-table" in first["response"], "the callback gave no plan table"

    def timed(f, xs: list[float]) -> list[float]:
        out = []
        for v in xs:
            t = time.perf_counter()
            f(v)
            out.append(time.perf_counter() - t)
        return out

    t_bare = timed(bare, values)
    t_fn = timed(lambda et: replan_outputs(explorer, str(PART), str(TOOL), *POSE, *UNC, et,
                                           mu, TARGET, []), values)
    t_http = timed(http, values)
    plans = [bare(v) for v in values[:3]]
    t_anim = timed(lambda k: push_animation(plans[int(k)], spec.part), [0, 1, 2])
    with tempfile.TemporaryDirectory() as cache:
        t_checked = timed(lambda et: plan_checked(
            spec.part, tool.tool, (POSE[0], POSE[1], math.radians(POSE[2])),
            (UNC[0], UNC[1], math.radians(et)), mu_contact=mu, target=math.radians(TARGET),
            corner=spec.corner, resolution=(5.0, math.radians(5.0)), cache=CaptureCache(cache),
            progress=False), values[:2])
    base = statistics.median(t_bare)
    print(f"pushplan explore: replanning after an ε_θ slider move, {PART.name}, "
          f"{len(values)} moves")
    rows = [("bare plan_push (baseline)", t_bare),
            ("replan_outputs (no HTTP)", t_fn),
            ("callback over HTTP (the page's replan)", t_http),
            ("first move (capture region computed)", [t_first]),
            ("animation after a move (5 pushes)", t_anim),
            ("plan_checked (not run on a move)", t_checked)]
    for name, ts in rows:
        print(f"  {name:<40} {_median_max(ts)}   ratio {statistics.median(ts) / base:6.2f}")
    worst = max(t_http)
    print(f"slowest replan over HTTP: {1000 * worst:.1f} ms "
          f"({'within' if worst <= 0.5 else 'over'} the 0.5 s target)")


if __name__ == "__main__":
    main()
