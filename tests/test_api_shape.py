"""The API's shape (docs/api.md): unit-free defaults, mass units, one corner index, str-valued
enums, Tool's rotations, Pose's algebra and bounded error messages.

Each test checks against an independent computation: the same scene in another unit, the
file's own vertex list, numpy's matrix products, or a brute-force search.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import replace

import numpy as np
import pytest

from pushplan.errors import InputError
from pushplan.geometry import Pose, wrap_angle
from pushplan.mechanics.guarantee import Guarantee
from pushplan.part import Part
from pushplan.path import robot_path
from pushplan.planning import CornerStatus, PlanStatus, plan_push, plan_to_json
from pushplan.sim.plan_scene import scene_from_plan
from pushplan.tool import Tool

PLATE = [(0.0, 0.0), (100.0, 0.0), (100.0, 80.0), (0.0, 80.0)]
COM = (39.6, 30.2)
FINGERS = ((-28.5, -2.5), (29.4, -2.5))


def _scaled_plan(k: float):  # type: ignore[no-untyped-def]
    part = Part([(x * k, y * k) for x, y in PLATE], (COM[0] * k, COM[1] * k), name="plate")
    tool = Tool((FINGERS[0][0] * k, FINGERS[0][1] * k), (FINGERS[1][0] * k, FINGERS[1][1] * k))
    plan = plan_push(part, tool, (200.0 * k, 100.0 * k, 0.2), (2.0 * k, 2.0 * k, 0.1),
                     target=0.0)
    return part, plan


def test_same_plate_in_metres_plans_the_same_push_scaled() -> None:
    # The library's defaults (clearance, path speed and clearance) are relative to the
    # part's size: the plate in metres gives the plan in millimetres times 1e-3.
    part_mm, mm = _scaled_plan(1.0)
    part_m, m = _scaled_plan(1e-3)
    assert mm.ok and m.ok and mm.corner_index == m.corner_index
    for name in ("gamma", "theta_f", "psi", "alpha", "scale"):
        assert getattr(m, name) == pytest.approx(getattr(mm, name), rel=1e-9, abs=1e-12)
    assert m.push_distance == pytest.approx(1e-3 * mm.push_distance, rel=1e-9)
    for a, b in ((m.tool_start, mm.tool_start), (m.final_pose, mm.final_pose)):
        assert (a.x, a.y) == pytest.approx((1e-3 * b.x, 1e-3 * b.y), rel=1e-9)
        assert a.theta == pytest.approx(b.theta, abs=1e-12)
    assert m.path_start == pytest.approx(tuple(1e-3 * v for v in mm.path_start), rel=1e-9)
    # Under the old absolute default (5 units) the plan in metres started 5 m away.
    assert m.push_distance < 1.0
    # The simulated pushes' default speed scales too (10 mm/s for this plate in mm).
    s_mm, s_m = scene_from_plan(mm, part_mm), scene_from_plan(m, part_m)
    assert s_mm.speed == pytest.approx(10.0, rel=1e-12)
    assert s_m.speed == pytest.approx(1e-3 * s_mm.speed, rel=1e-12)
    assert s_m.tool_start.x == pytest.approx(1e-3 * s_mm.tool_start.x, rel=1e-9)
    p_mm, p_m = robot_path(mm, part_mm), robot_path(m, part_m)
    assert p_m.speed == pytest.approx(1e-3 * p_mm.speed, rel=1e-12)
    assert len(p_m.waypoints) == len(p_mm.waypoints)
    for a, b in zip(p_m.waypoints, p_mm.waypoints, strict=True):
        assert a.name == b.name
        assert (a.tool.x, a.tool.y, a.z) == pytest.approx(
            (1e-3 * b.tool.x, 1e-3 * b.tool.y, 1e-3 * b.z), rel=1e-9, abs=1e-12)
        assert a.tool.theta == pytest.approx(b.tool.theta, abs=1e-12)
        if math.isfinite(b.time):
            assert a.time == pytest.approx(b.time, rel=1e-9, abs=1e-12)


def test_an_explicit_clearance_is_the_start_gap() -> None:
    part = Part(PLATE, COM)
    tool = Tool(*FINGERS)
    near = plan_push(part, tool, (0.0, 0.0, 0.0), (1.0, 1.0, 0.05), target=0.0, clearance=5.0)
    far = plan_push(part, tool, (0.0, 0.0, 0.0), (1.0, 1.0, 0.05), target=0.0, clearance=15.0)
    # The start moves back by the difference along the push; nothing else changes.
    assert far.push_distance - near.push_distance == pytest.approx(10.0, rel=1e-9)
    with pytest.raises(InputError, match="clearance"):
        plan_push(part, tool, (0.0, 0.0, 0.0), (1.0, 1.0, 0.05), clearance=0.0)


def test_mass_has_one_meaning() -> None:
    grams = Part(PLATE, COM, mass=57.1, mass_unit="g")
    kilos = Part(PLATE, COM, mass=0.0571)
    assert kilos.mass_unit == "kg" and kilos.mass_kg == 0.0571
    assert grams.mass_kg == pytest.approx(0.0571, rel=1e-15)
    with pytest.raises(InputError, match="mass_unit"):
        Part(PLATE, COM, mass=1.0, mass_unit="lb")
    # The scene for the simulators is in kg, whichever unit the part was given in.
    _, plan = _scaled_plan(1.0)
    part = Part(PLATE, COM, name="plate", mass=57.1, mass_unit="g")
    assert scene_from_plan(plan, part).mass == pytest.approx(0.0571, rel=1e-15)
    part_kg = Part(PLATE, COM, name="plate", mass=0.0571)
    assert scene_from_plan(plan, part_kg).mass == pytest.approx(0.0571, rel=1e-15)


def test_part_files_give_grams(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from pushplan.io import load_part

    f = tmp_path / "plate.yaml"
    f.write_text("name: plate\noutline_mm: [[0, 0], [100, 0], [100, 80], [0, 80]]\n"
                 "mass:\n  body: {mass_g: 80}\n")
    part = load_part(f)
    assert part.mass_unit == "g" and part.mass == pytest.approx(80.0)
    assert part.mass_kg == pytest.approx(0.080)


# A clockwise outline with a straight (collinear) vertex 2: the stored outline drops it and
# runs counter-clockwise, so positions in Part.outline differ from the file's indices.
CW = [(0.0, 0.0), (0.0, 60.0), (50.0, 60.0), (100.0, 60.0), (100.0, 0.0)]


def test_corner_takes_the_files_index() -> None:
    part = Part(CW, (50.0, 30.0))
    assert len(part.outline) == 4
    for i in (0, 1, 3, 4):
        pc = part.corner(i)
        assert pc.source_index == i and pc.vertex == CW[i]
        # The position in the stored outline names the same vertex.
        assert part.outline[pc.index] == CW[i]
        assert part.corner_at(pc.index) == pc
    with pytest.raises(InputError, match="collinear"):
        part.corner(2)
    with pytest.warns(DeprecationWarning):
        old = part.corner(1, source=False)
    assert old == part.corner_at(1)


def test_plan_and_ranking_count_corners_as_the_file() -> None:
    part = Part(CW, (50.0, 30.0))
    tool = Tool(*FINGERS)
    for i in (0, 1, 3, 4):
        plan = plan_push(part, tool, (0.0, 0.0, 0.0), (1.0, 1.0, 0.05), corner=i)
        assert plan.corner_index == i
        assert part.corner(i).vertex == CW[i]
    plan = plan_push(part, tool, (0.0, 0.0, 0.0), (1.0, 1.0, 0.05))
    assert sorted(r.corner_index for r in plan.ranking) == [0, 1, 3, 4]


def test_statuses_are_str_valued_enums() -> None:
    _, plan = _scaled_plan(1.0)
    assert plan.status is PlanStatus.OK and plan.status == "ok"
    for r in plan.ranking:
        assert isinstance(r.status, CornerStatus) and isinstance(r.guarantee, Guarantee)
        assert r.status == r.status.value and r.guarantee == r.guarantee.value
    doc = plan_to_json(plan)
    text = json.dumps(doc)
    row = json.loads(text)["corners"][0]
    assert json.loads(text)["plan"]["ranking"][0]["status"] == plan.ranking[0].status.value
    assert row["status"] == plan.ranking[0].status.value
    assert row["guarantee"] == plan.ranking[0].guarantee.value


def test_tool_rotations_absolute_and_relative() -> None:
    tool = Tool(*FINGERS, rotation=0.3)
    assert tool.with_rotation(0.5).rotation == 0.5
    assert tool.rotated_by(0.5).rotation == pytest.approx(0.8)
    # rotated_by turns the fingers further by delta (numpy's rotation matrix).
    d = 0.5
    rot = np.array([[math.cos(d), -math.sin(d)], [math.sin(d), math.cos(d)]])
    assert np.allclose(tool.rotated_by(d).m, rot @ tool.m)
    assert np.allclose(tool.rotated_by(d).n, rot @ tool.n)
    with pytest.warns(DeprecationWarning):
        assert tool.rotated(0.5) == tool.with_rotation(0.5)


def _h(x: float, y: float, t: float) -> np.ndarray:
    return np.array([[math.cos(t), -math.sin(t), x], [math.sin(t), math.cos(t), y],
                     [0.0, 0.0, 1.0]])


def test_pose_matrix_inverse_compose_against_numpy() -> None:
    rng = np.random.default_rng(7)
    for _ in range(200):
        a = Pose(*rng.uniform(-50, 50, 2), rng.uniform(-10, 10))
        b = Pose(*rng.uniform(-50, 50, 2), rng.uniform(-10, 10))
        ma, mb = _h(a.x, a.y, a.theta), _h(b.x, b.y, b.theta)
        assert np.allclose(a.matrix(), ma, atol=1e-12)
        p = rng.uniform(-20, 20, 2)
        assert np.allclose(a.matrix() @ np.r_[p, 1.0], np.r_[a.apply(p), 1.0])
        c = a.compose(b)
        assert np.allclose(c.matrix(), ma @ mb, atol=1e-9)
        assert -math.pi <= c.theta < math.pi
        inv = a.inverse()
        assert np.allclose(inv.matrix(), np.linalg.inv(ma), atol=1e-9)
        e = a.compose(inv)
        assert np.allclose((e.x, e.y), (0.0, 0.0), atol=1e-9)
        assert abs(float(wrap_angle(e.theta))) < 1e-12


def test_compose_wraps_to_the_nearest_equivalent_angle() -> None:
    # Brute force: of the angles theta_a + theta_b + 2πk, the one in [-π, π).
    for ta in np.linspace(-7.0, 7.0, 29):
        for tb in np.linspace(-7.0, 7.0, 29):
            c = Pose(0.0, 0.0, float(ta)).compose(Pose(0.0, 0.0, float(tb)))
            cands = [ta + tb + 2 * math.pi * k for k in range(-5, 6)]
            want = next(x for x in cands if -math.pi <= x < math.pi)
            assert c.theta == pytest.approx(want, abs=1e-12)


def test_no_corner_message_stays_short_for_a_fine_outline() -> None:
    # 1,000 vertices, none a corner the tool can hold: the message names a few corners and
    # counts the rest.
    a = np.linspace(0.0, 2 * math.pi, 1000, endpoint=False)
    part = Part(np.c_[50 * np.cos(a), 30 * np.sin(a)], (0.0, 0.0))
    with pytest.raises(InputError) as info:
        plan_push(part, Tool(*FINGERS), (0.0, 0.0, 0.0), (2.0, 2.0, 0.1))
    msg = str(info.value)
    assert len(msg.encode()) < 1024
    assert "and 995 more" in msg and re.search(r"\(1000 [a-z-]+\)", msg)


def test_every_input_error_is_bounded() -> None:
    huge = [[float(i), 0.0] for i in range(100_000)]
    e = InputError("x" * 5000, huge, "y" * 50_000)
    assert len(str(e).encode()) < 1024


def _rho(outline, com) -> float:  # type: ignore[no-untyped-def]
    """ρ by hand: the largest distance from the CoM to a vertex."""
    return max(math.hypot(x - com[0], y - com[1]) for x, y in outline)


def test_simulation_defaults_scale_with_the_part() -> None:
    # corner_scene, a hand-built PushScene and a capture set's grid and clearance, for the
    # same corner, plate and tool in mm and in m: every length times 1e-3, angles equal.
    from pushplan.corner import Corner
    from pushplan.sim.capture import capture_set
    from pushplan.sim.corner_scene import corner_scene
    from pushplan.sim.scene import PushScene, SupportPressure

    def scene(k: float) -> PushScene:
        corner = Corner(math.radians(90.0), (COM[0] * k, COM[1] * k))
        tool = Tool(*((x * k, y * k) for x, y in FINGERS))
        return corner_scene(corner, tool, math.radians(40.0), push_distance=150.0 * k)

    mm, m = scene(1.0), scene(1e-3)
    assert np.allclose(m.outline, 1e-3 * np.asarray(mm.outline), rtol=1e-12, atol=0)
    assert (m.part_pose.x, m.part_pose.y) == pytest.approx(
        (1e-3 * mm.part_pose.x, 1e-3 * mm.part_pose.y), rel=1e-9)
    assert m.part_pose.theta == pytest.approx(mm.part_pose.theta, abs=1e-12)
    assert m.speed == pytest.approx(1e-3 * mm.speed, rel=1e-12)
    # The default start gap is 0.1 ρ of the scene's polygon: as if passed explicitly.
    gap = 0.1 * _rho(mm.outline, mm.com)
    explicit = corner_scene(Corner(math.radians(90.0), COM), Tool(*FINGERS), math.radians(40.0),
                            push_distance=150.0, clearance=gap)
    assert explicit.part_pose == mm.part_pose
    # A PushScene given no speed goes at 0.1 of its outline's largest side per second (the
    # plate is 100 x 80: 10 mm/s); its mass is 0.1 kg in any length unit.
    for k in (1.0, 1e-3):
        plate = PushScene(outline=tuple((x * k, y * k) for x, y in PLATE),
                          com=(COM[0] * k, COM[1] * k), part_pose=Pose(0.0, 0.0, 0.0),
                          finger_n=FINGERS[0], finger_m=FINGERS[1],
                          tool_start=Pose(0.0, -100.0 * k, 0.0), push_distance=50.0 * k)
        assert plate.speed == pytest.approx(10.0 * k, rel=1e-12)
        assert plate.mass == 0.1
        assert PushScene.from_dict(plate.to_dict()) == plate
        # A check's variant of the scene is the one dataclasses.replace makes.
        support = SupportPressure(((10.0 * k, 10.0 * k), (30.0 * k, 50.0 * k)), (0.5, 0.5))
        moved = plate.started(support, Pose(1.0 * k, 2.0 * k, 0.3))
        assert moved == replace(plate, pressure=support, part_pose=Pose(1.0 * k, 2.0 * k, 0.3))
        assert moved.speed == plate.speed and plate.pressure is None
    # The capture set's default grid is (0.1 ρ, 5°) and its clearance 0.1 ρ.
    sets = []
    for k in (1.0, 1e-3):
        part = Part([(x * k, y * k) for x, y in PLATE], (COM[0] * k, COM[1] * k))
        tool = Tool(*((x * k, y * k) for x, y in FINGERS))
        cs = capture_set(part, tool, corner=0, pressure_models=(), workers=1, progress=False,
                         theta_window=(math.radians(30.0), math.radians(60.0)))
        assert cs.clearance == pytest.approx(0.1 * _rho(part.outline, part.com), rel=1e-12)
        assert max(np.diff(cs.vertex_x)) <= 0.1 * part.radius() * (1 + 1e-9)
        assert max(np.diff(cs.theta)) <= math.radians(5.0) * (1 + 1e-9)
        sets.append(cs)
    c_mm, c_m = sets
    assert c_m.clearance == pytest.approx(1e-3 * c_mm.clearance, rel=1e-12)
    assert np.allclose(c_m.vertex_x, 1e-3 * np.asarray(c_mm.vertex_x), rtol=1e-9, atol=0)
    assert np.allclose(c_m.theta, c_mm.theta, rtol=0, atol=1e-12)
    assert c_m.analytic == c_mm.analytic and c_m.guaranteed == c_mm.guaranteed


def test_corner_push_and_entropy_cells_scale_with_the_part() -> None:
    # corner_push (the MuJoCo tests' scenes) and the Monte Carlo's entropy cells, for Table I
    # row 5's corner in mm and in m: lengths times 1e-3, angles equal; in mm the defaults are
    # the paper's 2 mm gap and, for a part of radius 50 mm, cells of 0.1 mm and 0.1°.
    from pushplan.corner import Corner
    from pushplan.sim.corner_push import corner_push
    from pushplan.sim.montecarlo import default_resolution, monte_carlo

    def scene(k: float):  # type: ignore[no-untyped-def]
        corner = Corner(math.radians(90.0), (COM[0] * k, COM[1] * k))
        tool = Tool(*((x * k, y * k) for x, y in FINGERS))
        return corner_push(corner, tool, math.radians(40.0), push_distance=150.0 * k)

    mm, m = scene(1.0), scene(1e-3)
    front = max(FINGERS[0][1], FINGERS[1][1])
    assert mm.part_pose.y - front == pytest.approx(0.04 * math.hypot(*COM), rel=1e-12)
    assert mm.part_pose.y - front == pytest.approx(2.0, abs=0.01)  # |CT| = 49.8 mm
    assert (m.part_pose.x, m.part_pose.y) == pytest.approx(
        (1e-3 * mm.part_pose.x, 1e-3 * mm.part_pose.y), rel=1e-9)
    assert m.speed == pytest.approx(1e-3 * mm.speed, rel=1e-12)
    rho = _rho(mm.outline, mm.com)
    cells = default_resolution(mm)
    assert cells == pytest.approx((0.002 * rho, 0.002 * rho, math.radians(0.1)), rel=1e-12)
    assert default_resolution(m) == pytest.approx(
        (1e-3 * cells[0], 1e-3 * cells[1], cells[2]), rel=1e-9)
    unc = (1.0, 1.0, math.radians(2.0))
    r_mm = monte_carlo(mm, unc, trials=4, seed=1, workers=1, progress=False)
    r_m = monte_carlo(m, (1e-3, 1e-3, unc[2]), trials=4, seed=1, workers=1, progress=False)
    assert r_mm.resolution == pytest.approx(cells, rel=1e-12)
    # The same cells in each unit: the same entropy before the push (boxes drawn alike).
    assert r_m.entropy_initial_bits == pytest.approx(r_mm.entropy_initial_bits, abs=1e-9)


def test_capture_and_path_status_are_enums_in_files(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from dataclasses import replace

    from pushplan.path import path_to_json
    from pushplan.plan_io import load_plan, save_plan
    from pushplan.planning import CaptureTier, PushPlan

    part, plan = _scaled_plan(1.0)
    assert plan.capture is CaptureTier.ANALYTIC and plan.capture == "analytic"
    # A plain string is taken as the member with that value.
    assert replace(plan, capture="simulated").capture is CaptureTier.SIMULATED
    with pytest.raises(ValueError):
        replace(plan, capture="proven")
    doc = plan.to_dict()
    assert type(doc["capture"]) is str and doc["capture"] == "analytic"
    assert type(plan_to_json(plan)["capture"]) is str
    back = PushPlan.from_dict(json.loads(json.dumps(doc)))
    assert back.capture is CaptureTier.ANALYTIC and back == plan
    loaded = load_plan(save_plan(plan, tmp_path / "plan.json"))
    assert loaded.capture is CaptureTier.ANALYTIC and loaded == plan
    assert json.dumps(loaded.to_dict()) == json.dumps(doc)
    path = robot_path(plan, part)
    assert path.status is PlanStatus.OK and path.status == "ok"
    assert type(path.to_dict()["status"]) is str and path.to_dict()["status"] == "ok"
    assert json.loads(json.dumps(path_to_json(path)))["header"]["status"] == "ok"
