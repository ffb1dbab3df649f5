"""Invariants of stage 3 (eqs. 10–16) over random corners and tools (hypothesis), 1,000
cases each."""

from __future__ import annotations

import json
import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pushplan import (
    Corner,
    Stage3Result,
    Tool,
    ToolRotationResult,
    analyze_stage3,
    best_tool_rotation,
)

SETTINGS = settings(max_examples=1000, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


@st.composite
def scenes(draw):
    alpha = math.radians(draw(st.floats(10.0, 170.0)))
    phi = alpha * draw(st.floats(0.02, 0.98))
    rho = draw(st.floats(0.5, 200.0))
    com = (rho * math.cos(phi), rho * math.sin(phi))
    spread = draw(st.floats(1.0, 300.0))
    gamma = math.radians(draw(st.floats(-60.0, 60.0)))
    cx, cy = draw(st.floats(-100, 100)), draw(st.floats(-100, 100))
    n = (cx - spread / 2 * math.cos(gamma), cy - spread / 2 * math.sin(gamma))
    m = (cx + spread / 2 * math.cos(gamma), cy + spread / 2 * math.sin(gamma))
    return Corner(alpha, com), Tool(n, m)


def _same(r0: Stage3Result, r1: Stage3Result, *, theta=lambda t: t, scale=1.0) -> None:
    assert r0.status is r1.status
    if r0.stable:
        assert abs(theta(r0.theta_f) - r1.theta_f) < 1e-9
        assert math.isclose(r1.depth, r0.depth * scale, rel_tol=1e-6, abs_tol=1e-9 * scale)
        assert math.isclose(r1.symmetry, r0.symmetry * scale, rel_tol=1e-6,
                            abs_tol=1e-8 * scale)


@SETTINGS
@given(scenes(), st.floats(-500, 500), st.floats(-500, 500))
def test_translating_the_tool_changes_nothing(scene, dx, dy):
    corner, tool = scene
    r0 = analyze_stage3(corner, tool)
    r1 = analyze_stage3(corner, tool.translated((dx, dy)))
    _same(r0, r1)
    if r0.stable:
        # The part moves with the fingers: vertex and CoM at rest shift by the same vector.
        assert abs(r1.vertex[0] - r0.vertex[0] - dx) < 1e-6
        assert abs(r1.com[1] - r0.com[1] - dy) < 1e-6


@SETTINGS
@given(scenes())
def test_mirror_symmetry(scene):
    corner, tool = scene
    r0 = analyze_stage3(corner, tool)
    n, m = tool.finger_n, tool.finger_m
    r1 = analyze_stage3(corner.mirrored(), Tool((-m[0], m[1]), (-n[0], n[1])))
    _same(r0, r1, theta=lambda t: math.pi - corner.alpha - t)


@SETTINGS
@given(scenes(), st.floats(1e-3, 1e3))
def test_length_scaling(scene, k):
    corner, tool = scene
    r0 = analyze_stage3(corner, tool)
    n, m = np.asarray(tool.finger_n) * k, np.asarray(tool.finger_m) * k
    r1 = analyze_stage3(corner.scaled(k), Tool(tuple(n), tuple(m)))
    _same(r0, r1, scale=k)


@SETTINGS
@given(scenes())
def test_stage3_result_json_round_trip(scene):
    r = analyze_stage3(*scene)
    text = json.dumps(r.to_dict(), allow_nan=False)
    back = Stage3Result.from_dict(json.loads(text))
    assert back.status is r.status
    for key, value in r.to_dict().items():
        other = back.to_dict()[key]
        assert other == value


@SETTINGS
@given(scenes())
def test_tool_rotation_result_json_round_trip(scene):
    corner, tool = scene
    r = best_tool_rotation(corner, tool, samples=181)
    back = ToolRotationResult.from_dict(json.loads(json.dumps(r.to_dict(), allow_nan=False)))
    assert back.status is r.status
    assert back.to_dict() == r.to_dict()
