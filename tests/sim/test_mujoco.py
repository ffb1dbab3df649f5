"""MuJoCo as the independent engine (issue 5): its pushes against the paper's mechanics.

Every expected value here is independent of the MuJoCo adapter: the analytic ϑ_f of stage 3
(eqs. 10–15) with the tool rotation γ of eq. (16), a linear-programming check of which rest
orientations friction at the fingers allows (eq. 17, Fig. 11), and the mass model's centre
of mass computed by hand.
"""

from __future__ import annotations

import importlib
import io
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import linprog

from pushplan import Corner, Tool, analyze_stage3, best_tool_rotation
from pushplan.errors import InputError, MissingExtraError
from pushplan.geometry import Pose, rotate, unit
from pushplan.mechanics.stage3 import vertex_position
from pushplan.polygon import centroid as polygon_centroid
from pushplan.polygon import convex_pieces, point_in_polygon, signed_area
from pushplan.progress import progress
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N, TableIRow
from pushplan.sim.corner_push import corner_push, round_finger_corner, starts_around
from pushplan.sim.scene import PushScene, SupportPressure, Wiggle

#: Round fingers of radius 0.5 mm (the paper's prismatic bars are not points).
RADIUS = 0.5


def _table_setup(row: TableIRow) -> tuple[Corner, Tool, float, tuple[float, float]]:
    """Corner, tool turned by the best γ (eq. 16), analytic ϑ_f and domain for round fingers.

    A round finger of radius r on a straight facet is a point finger on the facet moved out
    by r: the corner's vertex moves out along the bisector by r / sin(α/2), so in the part
    frame the CoM moves by (r / sin(α/2)) u(α/2) (docs/mujoco.md).
    """
    a = math.radians(row.alpha_deg)
    corner = Corner(a, (row.eta_mm, row.xi_mm))
    tool0 = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M, finger_radius=RADIUS)
    tool = tool0.with_rotation(best_tool_rotation(corner, tool0).gamma)
    res = analyze_stage3(round_finger_corner(corner, RADIUS), tool)
    assert res.stable
    return corner, tool, res.theta_f, res.domain


def _start(corner: Corner, tool: Tool, theta0: float, **kw: object) -> PushScene:
    """Start in the capture region; where it is empty at ``theta0`` (Table I rows 1 and 3
    everywhere near ϑ_f, frictionless), start with both fingers just short of the facets.
    The scenes are the paper's, in mm: 2 mm ahead of the fingers, pushed at 10 mm/s."""
    kw = {"gap": 2.0, "speed": 10.0, **kw}
    try:
        return corner_push(corner, tool, theta0, **kw)  # type: ignore[arg-type]
    except InputError:
        return corner_push(corner, tool, theta0, start="stage3", **kw)  # type: ignore[arg-type]


def _rest_possible(alpha: float, com: np.ndarray, n: np.ndarray, m: np.ndarray, theta: float,
                   mu: float) -> bool:
    """Can the part rest at ϑ with finger friction μ? (eq. 17, Fig. 11, by linear programming)

    In pure translation the support friction acts at the CoM against the push; contact forces
    inside the friction cones at N and M must balance it and its torque.
    """
    c = vertex_position(theta, alpha, n, m)
    t = c + rotate(com, theta)
    n_m, t_m = unit(theta + math.pi / 2), unit(theta)
    n_n, t_n = unit(theta + alpha - math.pi / 2), unit(theta + alpha)

    def cross(r: np.ndarray, v: np.ndarray) -> float:
        return float(r[0] * v[1] - r[1] * v[0])

    rn, rm = n - t, m - t
    a_eq = np.array([[n_n[0], t_n[0], n_m[0], t_m[0]], [n_n[1], t_n[1], n_m[1], t_m[1]],
                     [cross(rn, n_n), cross(rn, t_n), cross(rm, n_m), cross(rm, t_m)]])
    a_ub = np.array([[-mu, 1, 0, 0], [-mu, -1, 0, 0], [0, 0, -mu, 1], [0, 0, -mu, -1]])
    r = linprog(np.zeros(4), A_ub=a_ub, b_ub=np.zeros(4), A_eq=a_eq, b_eq=[0.0, 1.0, 0.0],
                bounds=[(0, None), (None, None)] * 2, method="highs")
    return bool(r.status == 0)


# ----------------------------------------------------------------- without MuJoCo


def test_import_pushplan_does_not_import_mujoco() -> None:
    code = ("import sys, pushplan, pushplan.sim, pushplan.sim.corner_push; "
            "assert 'mujoco' not in sys.modules, 'mujoco imported'")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_missing_mujoco_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    from pushplan.sim import mujoco as adapter

    monkeypatch.setitem(sys.modules, "mujoco", None)  # makes `import mujoco` fail
    with pytest.raises(MissingExtraError, match=r"pushplan\[sim\]"):
        adapter._mujoco()


def test_convex_pieces_tile_a_non_convex_outline() -> None:
    # An L-bracket and a comb: pieces convex, areas add up, a point is in the outline iff it
    # is in a piece.
    shapes = [
        [(0, 0), (60, 0), (60, 15), (15, 15), (15, 50), (0, 50)],
        [(0, 0), (50, 0), (50, 30), (40, 30), (40, 10), (30, 10), (30, 30), (20, 30),
         (20, 10), (10, 10), (10, 30), (0, 30)],
    ]
    rng = np.random.default_rng(3)
    for outline in shapes:
        pieces = convex_pieces(outline)
        assert len(pieces) > 1
        for pc in pieces:
            e = np.roll(pc, -1, axis=0) - pc
            turn = e[:, 0] * np.roll(e, -1, axis=0)[:, 1] - e[:, 1] * np.roll(e, -1, axis=0)[:, 0]
            assert np.all(turn >= -1e-9)
        assert sum(float(signed_area(pc)) for pc in pieces) == pytest.approx(
            float(signed_area(outline)), rel=1e-12)
        pts = rng.uniform(-5, 65, size=(4000, 2))
        inside = point_in_polygon(pts, outline)
        in_piece = np.any([point_in_polygon(pts, pc) for pc in pieces], axis=0)
        assert np.array_equal(inside, in_piece)


def test_round_finger_corner_moves_the_facets_out_by_the_radius() -> None:
    # Derivation check: the shifted CoM is r farther from each facet than the CoM was.
    rng = np.random.default_rng(5)
    for _ in range(50):
        a = rng.uniform(0.3, 2.8)
        polar = rng.uniform(0.05, 0.95) * a
        t = rng.uniform(5, 80) * unit(polar)
        r = rng.uniform(0.1, 3.0)
        c = Corner(a, (float(t[0]), float(t[1])))
        s = np.asarray(round_finger_corner(c, r).com)
        n_in = unit(a - math.pi / 2)  # inward normal of the N facet
        assert s[1] == pytest.approx(t[1] + r)
        assert float(s @ n_in) == pytest.approx(float(t @ n_in) + r)


def test_progress_bar_only_when_asked() -> None:
    buf = io.StringIO()  # not a terminal: no bar by default
    assert list(progress(range(3), 3, stream=buf)) == [0, 1, 2]
    assert buf.getvalue() == ""
    buf = io.StringIO()
    assert list(progress(range(4), 4, True, stream=buf, desc="push")) == [0, 1, 2, 3]
    assert "4/4" in buf.getvalue() and buf.getvalue().startswith("\rpush [")


# ----------------------------------------------------------------- with MuJoCo


@pytest.mark.mujoco
def test_settings_reject_bad_values() -> None:
    from pushplan.sim.mujoco import MujocoSettings

    with pytest.raises(InputError, match="support"):
        MujocoSettings(support="floating")
    with pytest.raises(InputError, match="contact_timeconst"):
        MujocoSettings(contact_timeconst=0.0)
    with pytest.raises(InputError, match="timestep"):
        MujocoSettings(timestep=-1e-3)


@pytest.mark.mujoco
@pytest.mark.parametrize("support", ["planar", "free"])
def test_body_com_is_the_scenes(support: str) -> None:
    """A non-convex L-bracket with a CoM off its area centroid: MuJoCo's own CoM of the
    body (prism pieces plus the insert) is the scene's, and its mass is the scene's."""
    from pushplan.sim.mujoco import ComMismatchError, MujocoSettings, build_push, check_com

    # Imported after pushplan's adapter, which picks the headless OpenGL platform first.
    mujoco = importlib.import_module("mujoco")

    outline = ((0, 0), (60, 0), (60, 15), (15, 15), (15, 50), (0, 50))
    centroid = polygon_centroid(outline)
    com = (8.0, 30.0)
    assert not np.allclose(com, centroid)
    pose = Pose(120.0, -40.0, 0.7)
    scene = PushScene(outline=outline, com=com, part_pose=pose, finger_n=(-20, -10),
                      finger_m=(20, -10), tool_start=Pose(110.0, -90.0, 0.2),
                      push_distance=10.0, mass=0.15)
    push = build_push(scene, MujocoSettings(support=support))
    body = push.part_body
    assert len(push.part_geoms) > 1  # cut into convex pieces
    assert float(push.model.body_subtreemass[body]) == pytest.approx(0.15, rel=1e-9)
    want = pose.apply(com)  # by hand: rotate the CoM into the world, add the position
    got = np.asarray(push.data.xipos[body][:2]) / push.scale
    assert got == pytest.approx(want, abs=1e-6)
    assert check_com(push) == pytest.approx(want, abs=1e-6)
    # A body whose CoM is off is caught.
    push.model.body_ipos[body][0] += 0.01 * push.settings.size
    mujoco.mj_forward(push.model, push.data)
    with pytest.raises(ComMismatchError):
        check_com(push)


@pytest.mark.mujoco
def test_table_i_frictionless_final_orientation() -> None:
    """Balorda & Bajd 1994, Table I, all nine rows, tool turned by γ of eq. (16), frictionless
    round fingers: MuJoCo's final ϑ agrees with the analytic ϑ_f (eqs. 13–15) within 1° (it
    comes within hundredths) from a start on either side of ϑ_f, and the corner ends
    between the fingers."""
    from pushplan.sim.mujoco import MujocoSettings, run_pushes

    scenes, expect, kinds = [], [], []
    for row in TABLE_I:
        corner, tool, theta_f, _ = _table_setup(row)
        # Either side of ϑ_f, in the capture region where it has one (eq. 6), inside the
        # stage-3 domain (row 8's is only 5° wide).
        for theta0, kind in starts_around(corner, tool, theta_f):
            # 600 mm: the slowest part (row 3) needs ~370 mm to settle within 0.1°.
            scenes.append(corner_push(corner, tool, theta0, push_distance=600.0, start=kind,
                                      gap=2.0, speed=10.0))
            expect.append(theta_f)
            kinds.append(kind)
    assert kinds.count("capture") >= 12
    outs = run_pushes(scenes, MujocoSettings(speed=100.0), workers=1, progress=False)
    errors = [math.degrees(o.final_pose.theta - f) for o, f in zip(outs, expect, strict=True)]
    assert max(abs(e) for e in errors) < 0.2, errors
    assert all(o.success for o in outs)
    assert all(o.engine == "mujoco" for o in outs)
    assert all(math.isfinite(o.settle_distance) and 0 < o.settle_distance < 600 for o in outs)


@pytest.mark.mujoco
def test_frictionless_rest_does_not_depend_on_the_pressure() -> None:
    """§II-A: the final orientation holds whatever the (unknown) support pressure is, as long
    as its centroid is the CoM (conditions 3–4): three weighted points, or a ring of eight.

    (All of it at the CoM is degenerate: nothing resists rotation about the CoM, and the
    part swings about ϑ_f on its inertia instead of creeping to it; docs/mujoco.md.)"""
    from pushplan.sim.mujoco import MujocoSettings, run_pushes

    row = TABLE_I[4]
    corner, tool, theta_f, _ = _table_setup(row)
    t = np.asarray(corner.com)
    # Weights for three points with centroid T: solve Σ w_i p_i = T, Σ w_i = 1.
    pts = np.array([[t[0] - 20, t[1] - 10], [t[0] + 25, t[1] - 5], [t[0], t[1] + 20]])
    w = np.linalg.solve(np.vstack([pts.T, np.ones(3)]), np.array([t[0], t[1], 1.0]))
    assert np.all(w > 0)
    three = SupportPressure(tuple(map(tuple, pts.tolist())), tuple(w.tolist()), kind="three")
    ring = t + 20.0 * unit(np.linspace(0, 2 * np.pi, 8, endpoint=False))
    eight = SupportPressure(tuple(map(tuple, ring.tolist())), (0.125,) * 8, kind="ring")
    scenes = [_start(corner, tool, theta_f + math.radians(20), push_distance=300.0,
                     pressure=p) for p in (three, eight)]
    outs = run_pushes(scenes, MujocoSettings(speed=100.0), workers=1, progress=False)
    for o in outs:
        assert math.degrees(o.final_pose.theta - theta_f) == pytest.approx(0.0, abs=0.2)


def _spread(outs: list) -> float:  # type: ignore[type-arg]
    th = [math.degrees(o.final_pose.theta) for o in outs]
    return max(th) - min(th)


@pytest.mark.mujoco
def test_finger_friction_spread_and_wiggling_removes_it() -> None:
    """Figs. 13–14 on Table I row 5 (the part of Fig. 14), μ_c = 0.3, from the paper's initial
    orientations. Without wiggling the final orientations spread over degrees (the paper
    measured 9°), each inside the interval where friction can hold the part (eq. 17, checked
    by linear programming); wiggling the fingers up and down (§II-C) removes most of it (the
    paper: 0.6°) and brings the part to the frictionless ϑ_f."""
    from pushplan.sim.mujoco import MujocoSettings, run_pushes

    row = TABLE_I[4]
    corner, tool, theta_f, (lo, hi) = _table_setup(row)
    st = MujocoSettings(speed=50.0)
    plain = [_start(corner, tool, math.radians(d), push_distance=300.0, mu_contact=0.3)
             for d in (20.0, 44.0, 81.0)]  # Fig. 13
    wiggled = [_start(corner, tool, math.radians(d), push_distance=300.0, mu_contact=0.3,
                      wiggle=Wiggle(2.0, 2.0)) for d in (23.0, 67.0, 87.0)]  # Fig. 14
    outs = run_pushes(plain + wiggled, st, workers=1, progress=False)
    no_wiggle, with_wiggle = outs[:3], outs[3:]
    assert all(o.success for o in outs)
    # The interval of possible rest orientations, eq. (17), for the round fingers.
    a = corner.alpha
    com = np.asarray(round_finger_corner(corner, RADIUS).com)
    grid = np.linspace(lo, hi, 721)[1:-1]
    ok = np.array([_rest_possible(a, com, tool.n, tool.m, th, 0.3) for th in grid])
    lo_f, hi_f = math.degrees(grid[ok].min()), math.degrees(grid[ok].max())
    assert lo_f < math.degrees(theta_f) < hi_f
    for o in no_wiggle:
        assert lo_f - 0.3 <= math.degrees(o.final_pose.theta) <= hi_f + 0.3
    assert _spread(no_wiggle) > 5.0
    assert _spread(with_wiggle) < 1.0
    assert _spread(with_wiggle) < 0.1 * _spread(no_wiggle)
    for o in with_wiggle:
        assert math.degrees(o.final_pose.theta - theta_f) == pytest.approx(0.0, abs=0.5)


@pytest.mark.mujoco
def test_parallel_runner_gives_the_serial_results() -> None:
    from pushplan.sim.mujoco import MujocoSettings, run_pushes

    corner, tool, theta_f, _ = _table_setup(TABLE_I[8])
    scenes = [_start(corner, tool, theta_f + math.radians(d), push_distance=60.0)
              for d in (-10.0, 10.0)]
    st = MujocoSettings(speed=100.0, samples=20)
    serial = run_pushes(scenes, st, workers=1, progress=False)
    parallel = run_pushes(scenes, st, workers=2, progress=False)
    assert [o.to_dict() for o in serial] == [o.to_dict() for o in parallel]
    assert serial[0].poses[0] == pytest.approx(
        (scenes[0].part_pose.x, scenes[0].part_pose.y, scenes[0].part_pose.theta))
    assert len(serial[0].travel) == len(serial[0].poses) == len(serial[0].contact_modes)
    assert serial[0].travel[-1] == pytest.approx(60.0)


@pytest.mark.mujoco
def test_render_push_writes_frames(tmp_path: object) -> None:
    from pathlib import Path

    from PIL import Image

    from pushplan.errors import OutputExistsError
    from pushplan.sim.mujoco import render_push

    corner, tool, theta_f, _ = _table_setup(TABLE_I[4])
    scene = _start(corner, tool, theta_f - math.radians(20), push_distance=40.0, speed=40.0)
    folder = Path(str(tmp_path)) / "frames"
    files = render_push(scene, folder, fps=2, duration=1.5, width=160, height=120)
    assert [f.name for f in files] == [f"frame_{i:04d}.png" for i in range(3)]
    first = np.asarray(Image.open(files[0]))
    last = np.asarray(Image.open(files[-1]))
    assert first.shape == (120, 160, 3)
    assert first.std() > 5  # not a blank image
    assert np.abs(first.astype(int) - last.astype(int)).sum() > 0  # the part moved
    gif = Path(str(tmp_path)) / "push.gif"
    render_push(scene, gif, fps=2, duration=1.0, width=80, height=60)
    with Image.open(gif) as im:
        assert im.n_frames == 2
    with pytest.raises(OutputExistsError):
        render_push(scene, gif, fps=2, duration=1.0, width=80, height=60)


@pytest.mark.mujoco
def test_render_after_mujoco_was_imported_elsewhere(tmp_path: object) -> None:
    """A program that imported MuJoCo before pushplan (so MuJoCo chose its OpenGL platform
    without a headless one) still gets its frames, rendered in a fresh process."""
    from pathlib import Path

    folder = Path(str(tmp_path)) / "frames"
    code = f"""
import os
os.environ.pop("MUJOCO_GL", None)
os.environ["DISPLAY"] = ""
import mujoco  # first, with the default platform
import math
from pushplan import Corner, Tool
from pushplan.sim.corner_push import corner_push, round_finger_corner, starts_around
from pushplan.sim.mujoco import render_push
corner = Corner(math.radians(90), (39.6, 30.2))
tool = Tool((-28.5, -2.5), (29.4, -2.5), finger_radius=0.5)
scene = corner_push(corner, tool, math.radians(40), push_distance=20.0, speed=40.0, gap=2.0)
files = render_push(scene, {str(folder)!r}, fps=2, duration=1.0, width=64, height=48)
print(len(files))
"""
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       check=True)
    assert r.stdout.strip().splitlines()[-1] == "2"
    assert sorted(p.name for p in folder.iterdir()) == ["frame_0000.png", "frame_0001.png"]


@pytest.mark.mujoco
def test_scene_mujoco_cannot_push_is_refused() -> None:
    from dataclasses import replace

    from pushplan.sim.mujoco import build_push

    corner, tool, theta_f, _ = _table_setup(TABLE_I[4])
    scene = _start(corner, tool, theta_f, push_distance=50.0)
    for field, value in (("push_distance", 0.0), ("speed", -1.0), ("mass", 0.0),
                         ("mu_support", -0.1)):
        with pytest.raises(InputError, match=field):
            build_push(replace(scene, **{field: value}))
    with pytest.raises(InputError, match="outline"):
        build_push(replace(scene, outline=((0, 0), (1, 1), (2, 2))))


@pytest.mark.mujoco
def test_non_convex_part_comes_to_the_analytic_rest() -> None:
    """An L-bracket (cut into convex pieces) pushed at its outer 90° corner, uniform density:
    the CoM is the area centroid, and MuJoCo's rest orientation is the analytic ϑ_f."""
    from dataclasses import replace

    from pushplan.sim.mujoco import MujocoSettings, build_push, run_push

    outline = ((0, 0), (120, 0), (120, 30), (30, 30), (30, 100), (0, 100))
    centroid = polygon_centroid(outline)
    corner = Corner(math.pi / 2, (float(centroid[0]), float(centroid[1])))
    tool0 = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M, finger_radius=RADIUS)
    tool = tool0.with_rotation(best_tool_rotation(corner, tool0).gamma)
    res = analyze_stage3(round_finger_corner(corner, RADIUS), tool)
    assert res.stable
    scene = replace(_start(corner, tool, res.theta_f + math.radians(15), push_distance=300.0),
                    outline=outline)
    st = MujocoSettings(speed=100.0)
    assert len(build_push(scene, st).part_geoms) == 2
    out = run_push(scene, st)
    assert out.success
    assert math.degrees(out.final_pose.theta - res.theta_f) == pytest.approx(0.0, abs=0.2)


@pytest.mark.mujoco
def test_success_is_for_the_named_corner() -> None:
    """Where a scene names its pushed corner (a ``corner_index``), only that corner between
    the fingers counts; the corner pushed here is vertex 0 of the outline (C)."""
    from dataclasses import dataclass, replace

    from pushplan.sim.mujoco import MujocoSettings, run_pushes

    @dataclass(frozen=True)
    class NamedScene(PushScene):
        corner_index: int | None = None

    corner, tool, theta_f, _ = _table_setup(TABLE_I[8])
    base = _start(corner, tool, theta_f + math.radians(5), push_distance=80.0)
    fields = {f: getattr(base, f) for f in base.__dataclass_fields__}
    named = NamedScene(**fields)
    scenes = [replace(named, corner_index=0), replace(named, corner_index=2),
              replace(named, outline=tuple(reversed(base.outline)), corner_index=3)]  # C last
    outs = run_pushes(scenes, MujocoSettings(speed=100.0), workers=1, progress=False)
    assert [o.success for o in outs] == [True, False, True]
