"""Invariants of the planner and JSON round trips of every stored result (hypothesis).

* Moving the whole world scene (the part's pose, and ω when given) by a rigid motion moves
  the plan's tool start, path and predicted final pose by the same motion. The uncertainty
  box is aligned with the world axes, so a rotation maps it to itself only by multiples of
  90° (ε_x and ε_y swap for odd multiples) or when ε_x = ε_y = 0; other rotations are drawn
  with ε_x = ε_y = 0.
* Scaling the part, the tool, the pose's position, ε_x, ε_y and the start clearance by k
  scales every length of the plan by k and keeps its angles (the default clearance is an
  absolute 5 length units; ``tests/robustness/test_numerical_edges.py`` shows what a fixed
  clearance does to a micro-part).
* Every stored result survives JSON: PushPlan (and the file of ``save_plan``), CaptureRegion,
  GuaranteeResult, SpreadAdvice, and part and tool files through ``pushplan.io``. The plans
  of the rigid-motion property are the ones stored (a plan's JSON and its file), so that
  each of its cases plans twice, not three times.

Every property runs 1,000 cases.

The moved scene pushes the corner the first plan chose: which of two corners with an equal
score wins is decided by rounding and is no invariant.
"""

from __future__ import annotations

import dataclasses
import json
import math
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from pushplan._serialize import from_dict, to_dict
from pushplan.errors import InputError
from pushplan.geometry import Pose
from pushplan.io import (
    ToolSpec,
    load_part_spec,
    load_tool,
    save_part,
    save_tool,
)
from pushplan.mechanics.guarantee import Guarantee, GuaranteeResult, guaranteed_class
from pushplan.mechanics.stage2 import (
    CaptureRegion,
    SpreadAdvice,
    capture_region,
    recommended_spread,
)
from pushplan.part import Part
from pushplan.plan_io import load_plan, save_plan
from pushplan.planning import CornerRank, PlanStatus, PushPlan, plan_push
from pushplan.tool import Tool

SETTINGS = settings(max_examples=1000, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


_JITTER = np.array([0.0731, 0.0113, 0.1571, 0.0419, 0.1237, 0.0953])


@st.composite
def maybe_parts(draw: st.DrawFn) -> Part | None:
    """A star-shaped polygon about the origin (3 to 6 vertices, convex or not), its CoM near
    the origin; None where the drawn outline has a gap of 0.9π or more or the CoM falls
    outside it."""
    n = draw(st.integers(3, 6))
    # Fixed irregular offsets keep even the simplest drawn values from a symmetric scene, in
    # which two corners or two tool rotations tie and rounding picks one.
    gaps = np.array(draw(st.lists(st.floats(0.3, 2.0), min_size=n, max_size=n))) + _JITTER[:n]
    angles = np.cumsum(gaps / gaps.sum() * 2 * math.pi) + draw(st.floats(0, 2 * math.pi))
    radii = np.array(draw(st.lists(st.floats(25.0, 90.0), min_size=n, max_size=n)))
    radii = radii + 10 * _JITTER[:n]
    outline = np.stack([radii * np.cos(angles), radii * np.sin(angles)], 1)
    com = (draw(st.floats(-6, 6)) + 0.731, draw(st.floats(-6, 6)) - 0.417)
    if np.max(gaps / gaps.sum()) * 2 * math.pi >= 0.9 * math.pi:
        return None
    try:
        return Part([tuple(p) for p in outline.tolist()], com)
    except InputError:
        return None


def parts() -> st.SearchStrategy[Part]:
    """:func:`maybe_parts` without the None."""
    return maybe_parts().filter(lambda p: p is not None)  # type: ignore[return-value]


@st.composite
def tools(draw: st.DrawFn) -> Tool:
    spread = draw(st.floats(30.0, 90.0))
    c = (draw(st.floats(-10, 10)) + 0.237, draw(st.floats(-6, 6)) - 0.319)
    tilt = math.radians(draw(st.floats(-10, 10)) + 0.61)
    h = 0.5 * spread
    radius = draw(st.sampled_from([0.0, 0.0, 1.5]))
    return Tool((c[0] - h * math.cos(tilt), c[1] - h * math.sin(tilt)),
                (c[0] + h * math.cos(tilt), c[1] + h * math.sin(tilt)), 0.0, radius)


#: The part's nominal world pose (x, y, θ) and the uncertainty (ε_x, ε_y, ε_θ) about it.
POSES = st.tuples(st.floats(-300, 300), st.floats(-300, 300), st.floats(-math.pi, math.pi))
UNCERTAINTIES = st.tuples(st.floats(0, 3), st.floats(0, 3), st.floats(0, 8).map(math.radians))


@st.composite
def scenes(draw: st.DrawFn):
    part, tool = draw(parts()), draw(tools())
    pose, unc = draw(POSES), draw(UNCERTAINTIES)
    mu = draw(st.sampled_from([0.0, 0.2, 0.5]))
    target = draw(st.one_of(st.none(), st.floats(-math.pi, math.pi)))
    return part, tool, pose, unc, mu, target


def _plan(part, tool, pose, unc, mu, target, **kw) -> PushPlan:
    # 31 ψ candidates (the default is 181) keep a case at ~10 ms; any number is invariant.
    try:
        return plan_push(part, tool, pose, unc, mu_contact=mu, target=target, psi_samples=31,
                         **kw)
    except InputError:  # no corner of this part can be held: nothing to compare
        assume(False)
        raise


def _rot(a: float) -> np.ndarray:
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def _angle_close(a: float, b: float, tol: float = 1e-8) -> bool:
    return abs(math.remainder(a - b, 2 * math.pi)) < tol


def _point_close(p, q, size: float) -> bool:
    return bool(np.allclose(np.asarray(p, float), np.asarray(q, float), rtol=0,
                            atol=1e-7 * size))


@SETTINGS
@given(scenes(), st.floats(-1e4, 1e4), st.floats(-1e4, 1e4), st.integers(-3, 3),
       st.booleans(), st.floats(-math.pi, math.pi))
def test_rigid_motion_of_the_world_moves_the_plan(scene, tx, ty, quarter, free, phi_any):
    part, tool, pose, unc, mu, target = scene
    if free:  # any rotation; the box then has no lateral extent
        phi, unc = phi_any, (0.0, 0.0, unc[2])
        moved_unc = unc
    else:
        phi = quarter * math.pi / 2
        moved_unc = (unc[1], unc[0], unc[2]) if quarter % 2 else unc
    base = _plan(part, tool, pose, unc, mu, target)
    r, t = _rot(phi), np.array([tx, ty])
    xy = r @ np.array(pose[:2]) + t
    moved = _plan(part, tool, (float(xy[0]), float(xy[1]), pose[2] + phi), moved_unc, mu,
                  None if target is None else target + phi, corner=base.corner_index)
    size = 1.0 + float(np.max(np.abs(xy))) + base.push_distance
    _same(PushPlan.from_dict(_json(base)), base)  # and the plan survives JSON ...
    _survives_its_file(moved)  # ... and its file
    assert moved.status is base.status
    assert math.isclose(moved.scale, base.scale, rel_tol=1e-6, abs_tol=1e-9)
    assert math.isclose(moved.gamma, base.gamma, abs_tol=1e-9)
    assert math.isclose(moved.theta_f, base.theta_f, abs_tol=1e-9)
    assert _angle_close(moved.psi, base.psi + phi)
    assert _angle_close(moved.tool_start.theta, base.tool_start.theta + phi)
    for a, b in ((moved.path_start, base.path_start), (moved.path_end, base.path_end)):
        assert _point_close(a, r @ np.asarray(b) + t, size)
    fp, fb = moved.final_pose, base.final_pose
    assert _point_close((fp.x, fp.y), r @ np.array([fb.x, fb.y]) + t, size)
    assert _angle_close(fp.theta, fb.theta + phi)
    assert math.isclose(moved.push_distance, base.push_distance, rel_tol=1e-6, abs_tol=1e-7)
    assert moved.guarantee is base.guarantee
    # The start in the tool's frame, (C_x, ϑ_0) of Fig. 4, does not move at all.
    assert np.allclose(moved.nominal, base.nominal, atol=1e-7 * size)


@SETTINGS
@given(scenes(), st.floats(1e-2, 1e2))
def test_scaling_the_scene_scales_lengths_and_keeps_angles(scene, k):
    part, tool, pose, unc, mu, target = scene
    base = _plan(part, tool, pose, unc, mu, target, clearance=5.0)
    big_part = Part([(k * x, k * y) for x, y in part.outline], (k * part.com[0], k * part.com[1]))
    big_tool = Tool((k * tool.finger_n[0], k * tool.finger_n[1]),
                    (k * tool.finger_m[0], k * tool.finger_m[1]), 0.0, k * tool.finger_radius)
    big = _plan(big_part, big_tool, (k * pose[0], k * pose[1], pose[2]),
                (k * unc[0], k * unc[1], unc[2]), mu, target, clearance=5.0 * k,
                corner=base.corner_index)
    size = k * (1.0 + float(np.max(np.abs(pose[:2]))) + base.push_distance)
    assert big.status is base.status and big.corner_index == base.corner_index
    for name in ("gamma", "psi", "theta_f", "alpha", "scale"):
        assert math.isclose(getattr(big, name), getattr(base, name), rel_tol=1e-7,
                            abs_tol=1e-9), name
    assert _angle_close(big.final_pose.theta, base.final_pose.theta)
    for a, b in ((big.path_start, base.path_start), (big.path_end, base.path_end),
                 ((big.final_pose.x, big.final_pose.y), (base.final_pose.x, base.final_pose.y)),
                 (big.finger_n, base.finger_n), (big.finger_m, base.finger_m)):
        assert _point_close(a, k * np.asarray(b), size)
    assert math.isclose(big.push_distance, k * base.push_distance, rel_tol=1e-6)
    assert math.isclose(big.margin, k * base.margin, rel_tol=1e-6, abs_tol=1e-7 * size)
    assert math.isclose(big.recommended_spread, k * base.recommended_spread, rel_tol=1e-7)


def _json(obj):
    return json.loads(json.dumps(to_dict(obj), allow_nan=False))


def _same(a, b) -> None:
    """Equal as stored: every field's JSON form."""
    assert to_dict(a) == to_dict(b)


#: Any float a result may hold, NaN and infinities included.
ANY_FLOAT = st.one_of(st.floats(allow_nan=True, allow_infinity=True),
                      st.sampled_from([math.inf, -math.inf, math.nan, 0.0, -0.0]))
PAIR = st.tuples(ANY_FLOAT, ANY_FLOAT)


@st.composite
def stored_plans(draw: st.DrawFn) -> PushPlan:
    """A real plan with its numbers, texts and ranking replaced by arbitrary values."""
    plan = _reference_plan()
    ranks = draw(st.lists(st.builds(
        CornerRank, st.integers(0, 10**6), ANY_FLOAT,
        st.sampled_from(["ok", "no-plan", "com-outside-wedge", "facet-too-short"]),
        ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT,
        st.sampled_from([g.value for g in Guarantee])), max_size=4))
    pose = st.builds(Pose, ANY_FLOAT, ANY_FLOAT, ANY_FLOAT)
    return dataclasses.replace(
        plan, status=draw(st.sampled_from(list(PlanStatus))), part_name=draw(st.text()),
        gamma=draw(ANY_FLOAT), psi=draw(ANY_FLOAT), tool_start=draw(pose),
        final_pose=draw(pose), path_end=draw(PAIR), margin=draw(ANY_FLOAT),
        tolerated=draw(st.tuples(ANY_FLOAT, ANY_FLOAT, ANY_FLOAT)),
        guarantee=draw(st.sampled_from(list(Guarantee))),
        guarantee_leaves=tuple(draw(st.lists(PAIR, max_size=3))),
        warnings=tuple(draw(st.lists(st.text(), max_size=3))), ranking=tuple(ranks))


@lru_cache(maxsize=1)
def _reference_plan() -> PushPlan:
    part = Part([(0, 0), (100, 0), (100, 80), (0, 80)], (39.6, 30.2))
    return plan_push(part, Tool((-28.5, -2.5), (29.4, -2.5)), (0, 0, 0.1), (1, 1, 0.05),
                     mu_contact=0.3)


def _identical(a: object, b: object) -> bool:
    """Equal, with NaN equal to NaN and -0.0 told from 0.0 (JSON keeps the sign)."""
    x, y = to_dict(a), to_dict(b)
    return json.dumps(x, sort_keys=True) == json.dumps(y, sort_keys=True)


@SETTINGS
@given(stored_plans())
def test_push_plan_survives_json(plan):
    back = PushPlan.from_dict(_json(plan))
    assert _identical(back, plan)
    # Numbers come back bit for bit: ±inf stay infinities, NaN stays NaN.
    for a, b in ((back.margin, plan.margin), (back.gamma, plan.gamma)):
        assert (math.isnan(a) and math.isnan(b)) or (a == b and math.copysign(1, a) ==
                                                     math.copysign(1, b))
    assert [r.margin for r in back.ranking if not math.isnan(r.margin)] == \
        [r.margin for r in plan.ranking if not math.isnan(r.margin)]


@st.composite
def corner_scenes(draw: st.DrawFn):
    part, tool = draw(parts()), draw(tools())
    corners = part.corners(tool.finger_radius)
    pc = corners[draw(st.integers(0, len(corners) - 1))]
    try:
        pc.corner  # noqa: B018 (the CoM must lie in the corner's wedge)
    except InputError:
        assume(False)
    gamma = math.radians(draw(st.floats(-60, 60)))
    return part, pc, tool.with_rotation(gamma), draw(st.sampled_from([0.0, 0.3, 10.0])), \
        draw(st.floats(0, 20)), draw(st.booleans())


@SETTINGS
@given(corner_scenes())
def test_region_guarantee_and_spread_survive_json(scene):
    part, pc, tool, mu, lateral, finite = scene
    region = capture_region(pc, tool, mu, finite_facets=finite)  # reach may be infinite
    assert from_dict(CaptureRegion, _json(region)) == region
    guarantee = guaranteed_class(pc.corner, tool.n, tool.m)
    back = from_dict(GuaranteeResult, _json(guarantee))
    assert _identical(back, guarantee) and back.status is guarantee.status
    advice = recommended_spread(part, pc, tool, mu, lateral_uncertainty=lateral)
    assert from_dict(SpreadAdvice, _json(advice)) == advice


@SETTINGS
@given(parts(), tools(), st.sampled_from([".yaml", ".json"]),
       st.one_of(st.none(), st.floats(0, 10)))
def test_part_and_tool_files_round_trip(part, tool, suffix, mu):
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / f"part{suffix}"
        corner = part.corners()[0].index  # the saved outline is the stored one
        save_part(part, p, corner=corner)
        spec = load_part_spec(p)
        assert spec.part.outline == part.outline and spec.part.com == part.com
        assert spec.corner == corner and spec.part.name == part.name
        t = Path(tmp) / f"tool{suffix}"
        save_tool(ToolSpec(tool, "fingers", mu), t)
        assert load_tool(t) == ToolSpec(tool, "fingers", mu)


def _survives_its_file(plan: PushPlan) -> None:
    """``save_plan`` then ``load_plan`` gives the plan back, field for field."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "plan.json"
        save_plan(plan, path)
        back = load_plan(path)
    _same(back, plan)
    assert back.final_pose == plan.final_pose and back.tool_start == plan.tool_start
