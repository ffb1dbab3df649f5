"""``pushplan design``: the best finger placement for the Table I parts (docs/design.md).

The design's numbers are checked against computations written here from the planner's
public pieces (plan_push per part, verify_plan per corner), a brute-force grid, and MuJoCo.
"""

from __future__ import annotations

import json
import math

import pytest

from pushplan.cli import main
from pushplan.design import (
    CHECK_MODELS,
    OPERATING_FRACTION,
    REFERENCE_POSE,
    REFERENCE_UNCERTAINTY,
    check_mujoco,
    design_tool,
    tool_from_m,
)
from pushplan.io import load_part, load_tool
from pushplan.planning import plan_push
from pushplan.sim.pressure import PRESSURE_FAMILY
from pushplan.sim.verify import VERIFY_SAMPLES, verify_plans
from tests.conftest import EXAMPLES

PARTS = sorted((EXAMPLES / "parts").glob("paper-*.yaml"))
TOOL = EXAMPLES / "tools" / "paper-tool.yaml"
#: A cheap design for the tests: spreads 70 to 90 mm every 10 mm, heights 0, the compass
#: search's 1 mm step only.
SPREAD = (70.0, 90.0)
STEP = 10.0


@pytest.fixture(scope="module")
def parts():
    return [load_part(p) for p in PARTS]


@pytest.fixture(scope="module")
def design(parts):
    return design_tool(parts, spread=SPREAD, spread_step=STEP, height=0.0,
                       baseline=load_tool(TOOL).tool, progress=False, refine_steps=(1.0,))


def checked_scales(parts, tool, full):
    """Each part's scale written out: the planner's ranking at the reference box (one
    plan_push per part), then round by round each part's next corner planned at 0.95 of its
    tolerated box and pushed in the own simulator (all parts' pushes in one batch), until
    one passes. Returns per part (corner, scale, corners that failed)."""
    rankings = [[r for r in plan_push(p, tool, REFERENCE_POSE, REFERENCE_UNCERTAINTY).ranking
                 if r.scale > 0] for p in parts]
    result = [None] * len(parts)
    failed = [[] for _ in parts]
    while True:
        todo = [i for i in range(len(parts)) if result[i] is None and rankings[i]]
        if not todo:
            break
        plans = []
        for i in todo:
            r = rankings[i][0]
            k = OPERATING_FRACTION * r.scale
            plans.append(plan_push(parts[i], tool, REFERENCE_POSE,
                                   tuple(k * e for e in REFERENCE_UNCERTAINTY),
                                   corner=r.corner_index))
        checked = verify_plans(plans, [parts[i] for i in todo],
                               pressure_models=PRESSURE_FAMILY if full else CHECK_MODELS,
                               samples=VERIFY_SAMPLES if full else 0, extremes=full)
        for i, plan, v in zip(todo, plans, checked, strict=True):
            r = rankings[i].pop(0)
            if plan.ok and v.ok:
                result[i] = (r.corner_index, r.scale, failed[i])
            else:
                failed[i].append(r.corner_index)
    return [res if res is not None else (-1, 0.0, failed[i]) for i, res in enumerate(result)]


def test_translation_changes_no_scale(parts):
    # The lateral offset and the common height are not searched: moving both fingers
    # together must leave every corner's scale as it is (the planner picks the offset).
    tool = tool_from_m(40.0, 2.0)
    for part in parts[::4]:
        a = plan_push(part, tool, REFERENCE_POSE, REFERENCE_UNCERTAINTY).ranking
        b = plan_push(part, tool.translated((7.3, -4.1)), REFERENCE_POSE,
                      REFERENCE_UNCERTAINTY).ranking
        assert [(r.corner_index, round(r.scale, 6)) for r in a] == \
               [(r.corner_index, round(r.scale, 6)) for r in b]


def test_designed_tool_beats_the_paper_tool(design, parts):
    # The paper's tool scored here part by part, independently of the design's code.
    paper = load_tool(TOOL).tool
    mine = checked_scales(parts, paper, full=True)
    assert [pd.scale for pd in design.baseline.parts] == pytest.approx([m[1] for m in mine])
    assert [pd.corner_index for pd in design.baseline.parts] == [m[0] for m in mine]
    paper_worst = min(m[1] for m in mine)
    assert design.worst_scale > paper_worst
    assert design.worst_scale > 1.2 * paper_worst  # not a rounding: a real gain
    t = design.tool
    assert t.finger_m[0] == pytest.approx(-t.finger_n[0])
    assert SPREAD[0] - 1e-9 <= t.spread <= SPREAD[1] + 1e-9
    assert round(t.finger_m[0] * 10) == pytest.approx(t.finger_m[0] * 10, abs=1e-9)


def test_objective_recomputed_per_part(design, parts):
    # The designed tool's worst scale, recomputed with one plan_push per part (+ checks).
    mine = checked_scales(parts, design.tool, full=True)
    assert [pd.corner_index for pd in design.score.parts] == [m[0] for m in mine]
    assert [pd.scale for pd in design.score.parts] == pytest.approx([m[1] for m in mine])
    assert design.worst_scale == pytest.approx(min(m[1] for m in mine))
    for pd, part in zip(design.score.parts, parts, strict=True):
        assert pd.part == part.name
        assert pd.tolerated[2] == pytest.approx(pd.scale * math.radians(1.0))
        assert 0 < pd.push_distance <= pd.plan.push_distance_bound + 1e-9


def test_pareto_front_against_brute_force(design, parts):
    # The spread-only slice (heights 0) by brute force: every grid spread, each part's
    # first corner that passes the search's check.
    brute = {}
    for s in (70.0, 80.0, 90.0):
        tool = tool_from_m(round(s / 2, 1), 0.0)
        brute[s] = min(m[1] for m in checked_scales(parts, tool, full=False))
    front = {round(q.spread, 1): q.worst_scale for q in design.pareto}
    assert set(front) == set(brute)
    for s, v in brute.items():
        assert front[s] == pytest.approx(v)
    best = max(brute, key=lambda s: brute[s])
    # The compass search starts at the grid's best and only moves to better tools.
    assert design.search_scale >= brute[best] - 1e-9
    assert abs(design.tool.spread - best) <= STEP
    assert [q.optimal for q in design.pareto][0]


@pytest.mark.mujoco
def test_mujoco_confirms_each_part(design, parts):
    checks = check_mujoco(design.score, parts, workers=2, progress=False)
    assert [c.part for c in checks] == [p.name for p in parts]
    for c, pd in zip(checks, design.score.parts, strict=True):
        assert c.pushes == 8, c  # the corners of the part's uncertainty box
        assert c.captured == 8, c
        assert c.worst_error <= math.radians(0.5), c
        plan = pd.plan
        # The box pushed is OPERATING_FRACTION of the tolerated one.
        assert plan.uncertainty[0] == pytest.approx(OPERATING_FRACTION * pd.tolerated[0])


def test_cli_json_keys_and_tool_file(tmp_path, capsys):
    out = tmp_path / "designed.yaml"
    argv = ["design", str(PARTS[0]), str(PARTS[4]), "--spread", "70,70", "--height", "0",
            "--baseline", str(TOOL), "--json", "-o", str(out)]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"tool", "worst_scale", "baseline", "parts", "pareto", "objective",
            "optimiser"} <= set(data)
    assert set(data["tool"]) >= {"finger_n_mm", "finger_m_mm", "finger_radius_mm"}
    assert set(data["baseline"]) >= {"tool", "worst_scale"}
    assert [p["part"] for p in data["parts"]] == [load_part(PARTS[0]).name,
                                                  load_part(PARTS[4]).name]
    for p in data["parts"]:
        assert {"part", "corner_index", "gamma_deg", "scale", "push_distance_mm"} <= set(p)
    assert data["worst_scale"] == pytest.approx(min(p["scale"] for p in data["parts"]))
    tool = load_tool(out).tool
    assert list(tool.finger_n) == data["tool"]["finger_n_mm"]
    assert list(tool.finger_m) == [35.0, 0.0]
    # The tool file is not overwritten without --force (refused before any work).
    assert main(argv) == 2
    assert "exists" in capsys.readouterr().err


def test_workers_give_the_same_design(monkeypatch, capsys):
    # Two local Dask workers through pushplan.sweep.map_tasks: the same tool and parts.
    import pushplan.sweep

    calls = []
    real = pushplan.sweep.map_tasks

    def spy(fn, items, **kw):
        calls.append((kw.get("workers"), kw.get("scheduler")))
        return real(fn, items, **kw)

    monkeypatch.setattr(pushplan.sweep, "map_tasks", spy)
    argv = ["design", str(PARTS[3]), "--spread", "80,80", "--height", "0", "--json"]
    out = []
    for w in ("1", "2"):
        assert main([*argv, "--workers", w]) == 0
        out.append(json.loads(capsys.readouterr().out))
    # And on a running cluster, by its address (started here on the loopback address).
    import distributed

    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        assert main([*argv, "--scheduler", address]) == 0
        out.append(json.loads(capsys.readouterr().out))
    # One worker ran in this process; two workers and the address went through map_tasks.
    assert {c for c in calls if c[1] is None} == {(2, None)}
    assert any(c[1] == address for c in calls)
    assert out[0]["tool"] == out[1]["tool"] == out[2]["tool"]
    assert out[0]["tool"]["finger_n_mm"] == [-40.0, 0.0]
    assert out[0]["parts"] == out[1]["parts"] == out[2]["parts"]


@pytest.mark.parametrize("extra, word", [
    (["--spread", "90,30"], "--spread"),
    (["--spread", "a,b"], "--spread"),
    (["--finger-radius=-1"], "--finger-radius"),
    (["--spread-step", "0"], "--spread-step"),
    (["--workers", "0"], "--workers"),
])
def test_bad_options_exit_2(extra, word, capsys):
    assert main(["design", str(PARTS[0]), *extra]) == 2
    err = capsys.readouterr().err
    assert word in err and err.count("\n") == 1 and "Traceback" not in err


def test_missing_part_exits_2(tmp_path, capsys):
    assert main(["design", str(tmp_path / "nope.yaml")]) == 2
    err = capsys.readouterr().err
    assert "nope.yaml" in err and err.count("\n") == 1
