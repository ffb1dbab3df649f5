"""Checked plans read back from disk (:mod:`pushplan.sim.plan_cache`): a repeated plan is
the plan computed the first time, check included, and is not planned or simulated again;
other inputs or other code are planned afresh."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

import pushplan.sim.plan_cache as plan_cache
import pushplan.sim.verify as verify
from pushplan.io import load_part, load_tool
from pushplan.part import Part
from pushplan.sim.plan_cache import PlanCache
from pushplan.sim.verify import plan_checked
from pushplan.tool import Tool

ROOT = Path(__file__).resolve().parents[2]
PART = ROOT / "examples" / "parts" / "paper-alpha90-row5.yaml"
TOOL = ROOT / "examples" / "tools" / "paper-tool.yaml"
UNC = (2.0, 2.0, math.radians(5.0))
POSE = (200.0, 100.0, math.radians(10.0))


def _plan(cache: PlanCache, pose=POSE):
    # The paper's region and its check in the simulator, as `pushplan plan` hands it out.
    return plan_checked(load_part(PART), load_tool(TOOL).tool, pose, UNC, target=0.0,
                        capture=False, clearance=5.0, plan_cache=cache)


@pytest.mark.slow
def test_a_repeated_plan_is_the_first_one_read_back(tmp_path, monkeypatch) -> None:
    cache = PlanCache(tmp_path)
    first = _plan(cache)
    assert first.ok and first.verified is not None and first.verified.pushes > 0
    assert (cache.hits, cache.misses) == (0, 1)
    assert len(list(tmp_path.glob("plan-*.json"))) == 1

    def no_simulation(*args, **kwargs):
        raise AssertionError("a stored plan was planned and checked again")

    monkeypatch.setattr(verify, "verify_plans", no_simulation)
    monkeypatch.setattr(verify, "plan_push", no_simulation)
    again = _plan(cache)
    assert cache.hits == 1
    assert json.dumps(again.to_dict()) == json.dumps(first.to_dict())
    assert again.verified == first.verified
    # Another pose, or other code, is planned afresh (and so fails here).
    with pytest.raises(AssertionError, match="planned and checked again"):
        _plan(cache, pose=(201.0, 100.0, math.radians(10.0)))
    monkeypatch.setattr(plan_cache, "source_digest", lambda: "other code")
    with pytest.raises(AssertionError, match="planned and checked again"):
        _plan(cache)


def test_a_disabled_cache_neither_reads_nor_writes(tmp_path) -> None:
    cache = PlanCache(tmp_path, enabled=False)
    part, tool = load_part(PART), load_tool(TOOL).tool
    where = cache.path(part, tool, {"pose": 1})
    where.write_text("{}")
    assert cache.load(where) is None
    cache.store(tmp_path / "plan-new.json", object())  # type: ignore[arg-type]
    assert not (tmp_path / "plan-new.json").exists()
    # An unreadable file is planned again, not an error.
    on = PlanCache(tmp_path)
    assert on.load(where) is None and on.misses == 1


def test_the_key_holds_every_input(tmp_path) -> None:
    cache = PlanCache(tmp_path)
    part, tool = load_part(PART), load_tool(TOOL).tool
    base = {"pose": (1.0, 2.0, 0.1), "target": 0.0}
    keys = {cache.path(part, tool, base),
            cache.path(part, tool, {**base, "target": 1e-12}),
            cache.path(part, tool, {**base, "pose": (1.0, 2.0, 0.1 + 1e-15)}),
            cache.path(part, Tool(tool.n, tool.m, 0.0, tool.finger_radius + 0.5), base),
            cache.path(Part(part.outline, (part.com[0] + 1e-9, part.com[1])), tool, base)}
    assert len(keys) == 5
    assert cache.path(part, tool, dict(base)) == cache.path(part, tool, base)
    # The planner turns the tool itself (γ, eq. 16): its rotation given is no input.
    assert cache.path(part, tool.with_rotation(0.1), base) == cache.path(part, tool, base)


@pytest.mark.slow
def test_the_command_line_reads_a_repeated_plan_back(tmp_path) -> None:
    env = {"PUSHPLAN_CACHE": str(tmp_path), "PATH": str(Path(sys.executable).parent)}
    cmd = [sys.executable, "-m", "pushplan", "plan", str(PART), "--tool", str(TOOL),
           "--pose", "200,100,10", "--uncertainty", "2,2,5", "--target-deg", "0", "--json"]
    runs = [subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
            for _ in range(2)]
    assert [r.returncode for r in runs] == [0, 0], runs[0].stderr
    assert runs[1].stdout == runs[0].stdout
    assert len(list(tmp_path.glob("plan-*.json"))) == 1
    fresh = subprocess.run(cmd + ["--no-cache"], capture_output=True, text=True, env=env,
                           timeout=600)
    assert fresh.returncode == 0 and json.loads(fresh.stdout) == json.loads(runs[0].stdout)
