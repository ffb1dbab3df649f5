"""The guaranteed tier of the robust capture set (pushplan.mechanics.robust).

The COR bounds are checked against friction wrenches summed directly over random support
points; the tiers' nesting on Table I corners (Balorda & Bajd 1994, Table I, rows 1 and 5;
tool of Table I turned by the best γ of eq. 16).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pushplan.io import load_part, load_tool
from pushplan.mechanics.robust import (
    cor_radius_bound,
    guaranteed_capture,
    support_second_moment,
    two_finger_contact,
)
from pushplan.mechanics.symmetry import best_tool_rotation

ROOT = Path(__file__).resolve().parents[2]


def _setup(row: int):
    path = next((ROOT / "examples" / "parts").glob(f"paper-alpha*-row{row}.yaml"))
    part = load_part(path)
    tool = load_tool(ROOT / "examples" / "tools" / "paper-tool.yaml").tool
    pc = part.corner(0, tool.finger_radius)
    return part, pc, tool.with_rotation(best_tool_rotation(pc.corner, tool).gamma)


def _wrench(q: np.ndarray, w: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, float]:
    """Support friction (force, moment about the origin) for a CCW turn about c (μ_s = 1)."""
    d = q - c
    s = np.stack([-d[:, 1], d[:, 0]], 1) / np.hypot(d[:, 0], d[:, 1])[:, None]
    f = -(w @ s)
    m = -float(np.sum(w * (q[:, 0] * s[:, 1] - q[:, 1] * s[:, 0])))
    return f, m


def test_cor_bounds_hold_for_random_supports() -> None:
    # R2: the COR lies in the parabola with focus T and the force line as directrix;
    # R3: beyond ρ its distance is bounded by the force line's distance from T.
    rng = np.random.default_rng(3)
    checked = 0
    for _ in range(3000):
        k = int(rng.integers(2, 9))
        q = rng.uniform(-1.0, 1.0, (k, 2))
        w = rng.dirichlet(np.ones(k))
        q -= w @ q  # centroid at T = 0
        rho = float(np.max(np.hypot(q[:, 0], q[:, 1])))
        c = rng.normal(size=2) * rng.choice([0.2, 1.0, 4.0, 40.0])
        big_r = float(np.hypot(*c))
        f, m = _wrench(q, w, c)
        fn = float(np.hypot(*f))
        d_t = abs(m) / fn
        # A point of the force line and its distance from c.
        p = np.array([f[1], -f[0]]) / fn * (m / fn)
        e = f / fn
        d_c = abs((p - c)[0] * e[1] - (p - c)[1] * e[0])
        assert big_r <= d_c + 1e-9
        if big_r > rho:
            own = float(np.linalg.eigvalsh(np.einsum("k,ka,kb->ab", w, q, q))[-1])
            assert big_r <= float(cor_radius_bound(d_t, rho, own)) * (1 + 1e-9)
            checked += 1
    assert checked > 1000


def test_second_moment_of_a_square() -> None:
    # Vertex weights with centroid at the centre of a unit square: the largest directional
    # second moment is that of two opposite corners, (√2/2)² = 0.5, and of the disk ρ² too.
    sq = np.array([(0, 0), (1, 0), (1, 1), (0, 1)], float)
    assert support_second_moment(sq, (0.5, 0.5)) == pytest.approx(0.5)
    # Off centre: never more than ρ² and at least the uniform vertex weights' value.
    com = np.array([0.3, 0.4])
    v = support_second_moment(sq, com)
    assert v <= float(np.max(np.sum((sq - com) ** 2, axis=1)))
    assert v > 0.0


GRID_CX = np.arange(-60.0, 60.1, 10.0)
GRID_TH = np.radians(np.arange(-30.0, 150.1, 10.0))


@pytest.mark.parametrize("row", [1, 5])
@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_the_guaranteed_tier_inside_the_two_contact_tier(row: int, mu: float) -> None:
    # The eqs. 2-7 region is not part of either: its starts are proven by the tube or not at
    # all (tests/sim/test_stage2_slide.py shows one of its starts failing in stage 2).
    part, pc, tool = _setup(row)
    cx, th = np.meshgrid(GRID_CX, GRID_TH)
    reach = two_finger_contact(part, 0, tool, mu, cx, th)
    full = guaranteed_capture(part, 0, tool, mu, cx, th)
    assert full.shape == cx.shape
    assert not np.any(full & ~reach)


def _catalogue_setup(name: str, corner: int):
    from pushplan.io import load_part_spec

    part = load_part_spec(ROOT / "examples" / "catalogue" / f"{name}.yaml").part
    tool0 = load_tool(ROOT / "examples" / "tools" / "paper-tool.yaml").tool
    pc = part.corner(corner, tool0.finger_radius)
    return part, pc, tool0.with_rotation(best_tool_rotation(pc.corner, tool0).gamma)


def _scenes(part, pc, tool, cx, th, pressures):
    """One push per pressure and start (C_x, ϑ0), as the capture sets place the part."""
    from dataclasses import replace

    from pushplan.capture_set import start_poses
    from pushplan.geometry import Pose
    from pushplan.sim.scene import PushScene

    poses = start_poses(part, pc, tool, np.asarray(cx, float), np.asarray(th, float), 5.0)
    base = PushScene(outline=part.outline, com=part.com, part_pose=Pose(0, 0, 0),
                     finger_n=tuple(tool.n), finger_m=tuple(tool.m), tool_start=Pose(0, 0, 0),
                     push_distance=600.0, corner_index=pc.index,
                     finger_radius=tool.finger_radius)
    return [replace(base, pressure=m, part_pose=Pose(*map(float, q)))
            for m in pressures for q in poses]


#: The simulator's settings for checking proofs: the step that closes the first contact at
#: most 0.002 L (the default 0.01 L can carry a finger that strikes near a facet's far end
#: past that end within the step: docs/capture.md, "A guaranteed start the simulator lost").
FINE_STRIKE = {"approach_step": 0.002}


@pytest.mark.parametrize("name, corner", [("trapezoid-90-55x50", 2), ("l-bracket-80x60x35", 0),
                                          ("hex-nut-75", 0)])
def test_guaranteed_starts_are_captured_under_supports_outside_every_family(name, corner):
    """Every start the guaranteed tier proves (5 mm x 5 deg grid, μ_c = 0, the Table I tool
    at the best γ) ends with the corner between the fingers at ϑ_f in the own simulator,
    under the twelve supports of the validation family (used by neither the capture sets
    nor the plan check)."""
    from pushplan.mechanics.stage3 import analyze_stage3
    from pushplan.sim.montecarlo import simulate_parallel
    from pushplan.sim.pressure import VALIDATION_FAMILY, pressure_family
    from pushplan.sim.quasistatic import SimSettings

    part, pc, tool = _catalogue_setup(name, corner)
    cx, th = np.meshgrid(np.arange(-100, 100.1, 5.0), np.radians(np.arange(-90, 180.1, 5.0)))
    g = guaranteed_capture(part, corner, tool, 0.0, cx, th)
    assert g.sum() >= 2
    scenes = _scenes(part, pc, tool, cx[g], th[g],
                     pressure_family(VALIDATION_FAMILY, part.outline, part.com))
    out = simulate_parallel(scenes, SimSettings(**FINE_STRIKE))
    assert out["success"].all()
    theta_f = analyze_stage3(pc.corner, tool).theta_f
    rest = np.degrees(np.asarray(out["pose"][:, 2]) + pc.frame.theta - theta_f)
    assert np.abs((rest + 180.0) % 360.0 - 180.0).max() <= 0.5


def _pivot_equilibrium(q: np.ndarray, w: np.ndarray, j: int, u: float) -> tuple[float, float]:
    """A CCW turn about the support point q[j] (μ_s = 1) under a frictionless push along
    +y at (u, 0): (the contact force λ, the force the pivot must carry); q in the corner's
    frame P."""
    d = np.delete(q, j, axis=0) - q[j]
    ww = np.delete(w, j)
    s = np.stack([-d[:, 1], d[:, 0]], 1) / np.hypot(d[:, 0], d[:, 1])[:, None]
    f = -(ww @ s)
    m = -float(np.sum(ww * (d[:, 0] * s[:, 1] - d[:, 1] * s[:, 0])))
    lam = -m / (u - q[j, 0])
    return lam, float(np.hypot(*(-f - np.array([0.0, lam]))))


def test_the_hex_nut_start_turns_the_way_the_tube_says_on_tripod_12() -> None:
    """hex-nut-75, corner 0, (C_x, ϑ0) = (−10 mm, 20°), μ_c = 0: guaranteed, and on
    ``tripod-12`` it is captured. M strikes its facet near the far end (u ≈ 41.9 of 43.3 mm);
    the quasi-static equilibrium there is a counter-clockwise turn about the foot at
    (−16.7, 28.9) in P (the foot carries less than its weight), whose slide (R1) runs
    towards the vertex, so M cannot reach the facet's end before N strikes."""
    from pushplan.mechanics.stage3 import analyze_stage3
    from pushplan.sim.pressure import pressure_family
    from pushplan.sim.quasistatic import SimSettings, simulate_push

    part, pc, tool = _catalogue_setup("hex-nut-75", 0)
    start = (-10.0, np.radians(20.0))
    assert guaranteed_capture(part, 0, tool, 0.0, *start)
    support = pressure_family(("tripod-12",), part.outline, part.com)[0]
    q = pc.frame.inverse_apply(np.asarray(support.points, float))
    w = np.asarray(support.weights, float)
    eta = pc.corner.eta
    for u in np.linspace(35.0, pc.reach_m[1], 8):
        lam, carried = _pivot_equilibrium(q, w, 0, float(u))
        assert lam > 0.0 and carried < w[0]
        assert (u - q[0, 0]) * np.tan(start[1]) - q[0, 1] < 0.0  # du/dϑ of (R1)
        assert u > eta  # Mason's vote: the normal force turns the part counter-clockwise
    (scene,) = _scenes(part, pc, tool, [start[0]], [start[1]], [support])
    out = simulate_push(scene, SimSettings(**FINE_STRIKE))
    theta = np.degrees(np.asarray(out.poses)[:, 2] + pc.frame.theta)
    first_n = next(i for i, m in enumerate(out.contact_modes) if not m.startswith("N:none"))
    assert theta[:first_n + 1].min() >= 20.0 - 1e-6  # never the wrong way
    assert out.success
    theta_f = analyze_stage3(pc.corner, tool).theta_f
    rest = np.degrees(out.final_pose.theta + pc.frame.theta - theta_f)
    assert abs((rest + 180.0) % 360.0 - 180.0) <= 0.5
