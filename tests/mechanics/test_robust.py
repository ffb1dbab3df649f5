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


@pytest.mark.parametrize("name, corner", [("trapezoid-90-55x50", 2), ("l-bracket-80x60x35", 0)])
def test_guaranteed_starts_are_captured_under_supports_outside_every_family(name, corner):
    """Every start the guaranteed tier proves (5 mm x 5 deg grid, μ_c = 0, the Table I tool
    at the best γ) ends with the corner between the fingers at ϑ_f in the own simulator,
    under the twelve supports of the validation family (used by neither the capture sets
    nor the plan check).

    Not for every part yet: hex-nut-75's corner 0 has four guaranteed starts, and from
    (C_x, ϑ0) = (−10 mm, 20°) on ``tripod-12`` finger M slides past the end of its facet
    onto the next edge in stage 3 (docs/capture.md, "Open: a guaranteed start that fails")."""
    from dataclasses import replace

    from pushplan.capture_set import start_poses
    from pushplan.geometry import Pose
    from pushplan.io import load_part_spec
    from pushplan.mechanics.stage3 import analyze_stage3
    from pushplan.sim.montecarlo import simulate_parallel
    from pushplan.sim.pressure import VALIDATION_FAMILY, pressure_family
    from pushplan.sim.quasistatic import SimSettings
    from pushplan.sim.scene import PushScene

    part = load_part_spec(ROOT / "examples" / "catalogue" / f"{name}.yaml").part
    tool0 = load_tool(ROOT / "examples" / "tools" / "paper-tool.yaml").tool
    pc = part.corner(corner, tool0.finger_radius)
    tool = tool0.with_rotation(best_tool_rotation(pc.corner, tool0).gamma)
    cx, th = np.meshgrid(np.arange(-100, 100.1, 5.0), np.radians(np.arange(-90, 180.1, 5.0)))
    g = guaranteed_capture(part, corner, tool, 0.0, cx, th)
    assert g.sum() >= 2
    poses = start_poses(part, pc, tool, cx[g], th[g], 5.0)
    base = PushScene(outline=part.outline, com=part.com, part_pose=Pose(0, 0, 0),
                     finger_n=tuple(tool.n), finger_m=tuple(tool.m), tool_start=Pose(0, 0, 0),
                     push_distance=600.0, corner_index=pc.index,
                     finger_radius=tool.finger_radius)
    scenes = [replace(base, pressure=m, part_pose=Pose(*map(float, q)))
              for m in pressure_family(VALIDATION_FAMILY, part.outline, part.com)
              for q in poses]
    out = simulate_parallel(scenes, SimSettings())
    assert out["success"].all()
    theta_f = analyze_stage3(pc.corner, tool).theta_f
    rest = np.degrees(np.asarray(out["pose"][:, 2]) + pc.frame.theta - theta_f)
    assert np.abs((rest + 180.0) % 360.0 - 180.0).max() <= 0.5
