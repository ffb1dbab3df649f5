"""The extreme supports of the plan check (``docs/planning.md``, "The extreme supports").

:func:`~pushplan.sim.pressure.hull_tripods` stands the part on three corners of its hull.
Checked here against independent computations: the feet against scipy's convex hull, the
centroid against the CoM, the largest directional second moment against a linear
programme over every distribution on a dense grid in the hull; and the check that pushes
them, on a drawn plan of the soundness family that the six-model check handed out and a
support outside both families sends off the part.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import linprog
from scipy.spatial import ConvexHull
from tests.drawn_cases import ITEM6, ITEM10, planned

from pushplan.geometry import Pose, wrap_angle
from pushplan.part import Part
from pushplan.polygon import grid_points, point_in_polygon
from pushplan.sim.montecarlo import simulate_parallel
from pushplan.sim.plan_scene import scene_from_plan
from pushplan.sim.pressure import (
    HULL_TRIPOD_WEIGHT,
    PRESSURE_FAMILY,
    hull_tripods,
    pressure_family,
)
from pushplan.sim.quasistatic import SimSettings, simulate_push
from pushplan.sim.verify import (
    CORNER_MODELS,
    CORNER_SUPPORTS,
    DISC_LADDER,
    DISC_SUPPORTS,
    verification_poses,
    verify_plan,
)


def _parts(count: int, seed: int) -> list[Part]:
    rng = np.random.default_rng(seed)
    parts = []
    while len(parts) < count:
        n = int(rng.integers(4, 9))
        ang = np.sort(rng.uniform(0, 2 * math.pi, n))
        r = 50.0 * rng.uniform(0.55, 1.0, n)  # star-shaped, often non-convex
        pts = np.stack([r * np.cos(ang), r * np.sin(ang)], 1)
        lo, hi = pts.min(0), pts.max(0)
        com = lo + (hi - lo) * rng.uniform(0.3, 0.7, 2)
        if not point_in_polygon(com[None], pts)[0]:
            continue
        parts.append(Part([tuple(p) for p in pts.tolist()], tuple(com.tolist())))
    return parts


@pytest.mark.parametrize("part", _parts(6, 3))
def test_hull_tripods_stand_the_part_on_three_hull_corners(part: Part) -> None:
    outline = np.asarray(part.outline, dtype=float)
    hull = outline[ConvexHull(outline).vertices]
    tripods = hull_tripods(part.outline, part.com)
    assert tripods
    for t in tripods:
        feet, w = np.asarray(t.points), np.asarray(t.weights)
        assert feet.shape == (3, 2)
        assert all(np.min(np.hypot(*(hull - f).T)) < 1e-9 for f in feet)
        assert np.all(w >= HULL_TRIPOD_WEIGHT - 1e-12) and math.isclose(w.sum(), 1.0)
        assert np.allclose(w @ feet, part.com, atol=1e-9)


@pytest.mark.parametrize("part", _parts(6, 7))
def test_discs_spread_over_their_radius_about_the_com(part: Part) -> None:
    size = float(np.max(np.hypot(*(np.asarray(part.outline) - part.com).T)))
    for name, frac in (("disc-10", 0.10), ("disc-25", 0.25)):
        (d,) = pressure_family((name,), part.outline, part.com)
        pts, w = np.asarray(d.points), np.asarray(d.weights)
        assert np.allclose(w @ pts, part.com, atol=1e-9) and math.isclose(w.sum(), 1.0)
        assert np.all(w >= 0)
        near = np.hypot(*(pts - part.com).T) <= frac * size * (1 + 1e-9)
        if near.sum() >= 3:  # else the outline's vertices join in (a CoM in a notch)
            assert near.all()  # (points where the refit would turn negative drop out)
        (again,) = pressure_family((name,), part.outline, part.com)
        assert again == d  # deterministic


@pytest.mark.parametrize("part", _parts(4, 5))
def test_no_support_in_the_hull_has_a_larger_second_moment(part: Part) -> None:
    """A linear programme over every distribution on a dense grid of the hull (its
    vertices included) with centroid T: no direction has a larger second moment than the
    best hull tripod gives, and the best is reached."""
    com = np.asarray(part.com)
    outline = np.asarray(part.outline, dtype=float)
    hull = outline[ConvexHull(outline).vertices]
    grid = grid_points(hull, 2.0)
    pts = np.vstack([hull, grid]) - com
    tripods = hull_tripods(part.outline, part.com, min_weight=0.0)
    for phi in np.linspace(0.0, math.pi, 12, endpoint=False):
        d = np.array([math.cos(phi), math.sin(phi)])
        lp = linprog(-(pts @ d) ** 2, A_eq=np.vstack([np.ones(len(pts)), pts.T]),
                     b_eq=np.array([1.0, 0.0, 0.0]), bounds=(0, None), method="highs")
        assert lp.status == 0
        best = max(float(np.asarray(t.weights) @ ((np.asarray(t.points) - com) @ d) ** 2)
                   for t in tripods)
        assert best >= -lp.fun * (1 - 1e-9)
        assert best <= -lp.fun * (1 + 1e-9)


def test_the_check_pushes_the_extreme_supports_from_the_corners() -> None:
    part, plan = planned(ITEM6)
    assert plan.ok and plan.corner_index == 4
    # The physics: from the box's corner (+x, +y, −ϑ), on feet outside both families
    # (the validation family's tripod-11), the part turns until its facet 4-5 lies flat
    # against both fingers, walks along them and turns off the corner.
    ex, ey, et = plan.uncertainty
    start = Pose(plan.pose.x + ex, plan.pose.y + ey, plan.pose.theta - et)
    pc = part.corner(plan.corner_index, plan.finger_radius)
    feet = pressure_family(("tripod-11",), part.outline, part.com)[0]
    scene = replace(scene_from_plan(plan, part), corner_index=pc.index, pressure=feet,
                    part_pose=start)
    out = simulate_push(scene)
    off = abs(math.degrees(float(wrap_angle(out.final_pose.theta - plan.final_pose.theta))))
    assert not out.success and off > 20.0
    # Six models from 16 poses do not see it.
    six = verify_plan(plan, part, extremes=False)
    assert six.ok and six.verified is not None and six.verified.succeeded == 96
    # The part on three corners of its hull does, from the box's corners.
    tripods = hull_tripods(part.outline, part.com)
    corners = verification_poses(plan)[:8]
    on_hull = [replace(scene, pressure=t, part_pose=Pose(*map(float, q)))
               for t in tripods for q in corners]
    assert not simulate_parallel(on_hull, SimSettings(), stop_early=True)["success"].all()
    checked = verify_plan(plan, part)
    assert not checked.ok
    assert checked.verified is not None
    # The plan is `may-fail` (Fig. 11 over every orientation it may enter stage 3 at), so
    # the check also pushes every pose on the disc ladder, and the corner supports' discs
    # (rungs of the ladder) not again from the corners.
    corner = len(tripods) + len([m for m in CORNER_MODELS if m not in DISC_LADDER])
    assert plan.guarantee.value == "may-fail"
    assert checked.verified.pushes == 16 * (len(PRESSURE_FAMILY) + len(DISC_LADDER)) + \
        8 * corner
    assert checked.verified.pressure_models == PRESSURE_FAMILY + (CORNER_SUPPORTS,
                                                                  DISC_SUPPORTS)
    assert f"{CORNER_SUPPORTS} from the corners" in checked.warnings[-1]


def test_where_fig_11_cannot_decide_the_check_scans_the_disc_ladder() -> None:
    part, plan = planned(ITEM10)
    assert plan.ok and plan.corner_index == 3 and plan.guarantee == "may-fail"
    # The physics: from a pose inside the box, on points within 0.1 L of the CoM (hub-1 of
    # the validation family), the part ends held on edges 2-3 and 4-5, 52 degrees off.
    ex, ey, et = plan.uncertainty
    start = Pose(plan.pose.x - 0.8194642954906026 * ex, plan.pose.y - 0.4314988003142961 * ey,
                 plan.pose.theta - 0.5943893070116959 * et)
    pc = part.corner(plan.corner_index, plan.finger_radius)
    hub = pressure_family(("hub-1",), part.outline, part.com)[0]
    out = simulate_push(replace(scene_from_plan(plan, part), corner_index=pc.index,
                                pressure=hub, part_pose=start))
    off = abs(math.degrees(float(wrap_angle(out.final_pose.theta - plan.final_pose.theta))))
    assert not out.success and off > 45.0
    # The ladder sees it (erratically over the radius: disc-3, -7, -12 and -20 do, the
    # corner supports and the other discs do not); the plan is refused.
    checked = verify_plan(plan, part)
    assert not checked.ok and checked.verified is not None
    assert checked.verified.pressure_models[-1] == DISC_SUPPORTS
    corner = len(hull_tripods(part.outline, part.com)) + \
        len([m for m in CORNER_MODELS if m not in DISC_LADDER])
    assert checked.verified.pushes == 16 * (len(PRESSURE_FAMILY) + len(DISC_LADDER)) + \
        8 * corner
    assert f"the {DISC_SUPPORTS}" in checked.warnings[-1]
