"""The planner: γ as eq. (16), world-frame numbers by an independent transformation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushplan.corner import Corner
from pushplan.errors import InputError
from pushplan.io import load_part_spec, load_tool
from pushplan.mechanics.guarantee import Guarantee, guaranteed_class, inner_margin
from pushplan.planning import PlanStatus, PushPlan, plan_push
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N
from pushplan.tool import Tool
from tests.conftest import EXAMPLES
from tests.mason import plan_obeys_mason

TOOL = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
PARTS = sorted((EXAMPLES / "parts").glob("*.yaml"))


def test_vectorised_gamma_roots_equal_scipy_brentq():
    # The vectorised Illinois iteration against scipy's Brent root finder on d(γ) of eq. (16),
    # with the CoM heights at the domain ends from independent geometry (tests/_independent).
    from scipy.optimize import brentq

    from pushplan.mechanics.stage3 import orientation_domain
    from pushplan.mechanics.symmetry import RotationStatus, best_tool_rotations
    from tests._independent import independent_com_height

    corners = [Corner(math.radians(r.alpha_deg), (r.eta_mm, r.xi_mm)) for r in TABLE_I]
    for c, fast in zip(corners, best_tool_rotations(corners, TOOL), strict=True):
        def d(x, c=c):
            t = TOOL.with_rotation(x)
            n, m = np.asarray(t.n), np.asarray(t.m)
            lo, hi = (float(v) for v in orientation_domain(c.alpha, n, m))
            h = independent_com_height(np.array([lo, hi]), c.alpha, np.asarray(c.com), n, m)
            return float(h[1] - h[0])

        for root in fast.candidates:
            exact = brentq(d, root - 1e-3, root + 1e-3, xtol=1e-14)
            assert root == pytest.approx(exact, abs=1e-10)
        # A balanced γ is one of the roots (§II-B); an unbalanced one has none to choose.
        if fast.status is RotationStatus.BALANCED:
            assert min(abs(fast.gamma - r) for r in fast.candidates) < 1e-12
            assert abs(d(fast.gamma)) < 1e-9
        else:
            assert fast.status is RotationStatus.UNBALANCED
    assert sum(r.status is RotationStatus.BALANCED
               for r in best_tool_rotations(corners, TOOL)) >= 6  # rows 1–6 (Table I)


def _rot(a):
    return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])


def _check_world(plan: PushPlan, part, pose, target):
    """Independent check with plain rotation matrices: the final pose puts the corner's two
    facets on the fingers at the tool's end position, at the required orientation."""
    outline = np.asarray(part.outline)
    i = [k for k, s in enumerate(part.source_index) if s == plan.corner_index][0]
    n = len(outline)
    fp = plan.final_pose
    world = outline @ _rot(fp.theta).T + [fp.x, fp.y]
    c, cm, cn = world[i], world[(i + 1) % n], world[(i - 1) % n]
    psi = plan.psi
    # The tool frame at the end: origin at path_end, x_G = (sin psi, -cos psi).
    g_rot = _rot(psi - math.pi / 2)
    fingers = np.array([plan.finger_n, plan.finger_m]) @ g_rot.T + plan.path_end
    assert np.allclose(plan.path_end, np.asarray(plan.path_start) + plan.push_distance
                       * np.array([math.cos(psi), math.sin(psi)]))
    r = plan.finger_radius
    for f, a, b in ((fingers[1], c, cm), (fingers[0], c, cn)):
        d = b - a
        # Signed distance of the finger centre from the facet line (outside positive) = r.
        dist = ((f - a)[0] * d[1] - (f - a)[1] * d[0]) / np.hypot(*d)
        assert dist == pytest.approx(r, abs=1e-6)
        s = np.dot(f - a, d) / np.dot(d, d)
        assert 0.0 <= s <= 1.0  # the contact lies on the facet
    # Orientation: the M facet's angle in the world is theta_f from x_G.
    ang = math.atan2(*(cm - c)[::-1])
    assert math.remainder(ang - (psi - math.pi / 2) - plan.theta_f, 2 * math.pi) == \
        pytest.approx(0.0, abs=1e-9)
    if target is not None:
        assert math.remainder(fp.theta - target, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    # The start: the nominal vertex in the tool's start frame is the plan's (C_x, theta_0).
    start = np.asarray(pose[:2]) + _rot(pose[2]) @ np.asarray(
        part.corner(plan.corner_index, plan.finger_radius).effective_vertex)
    local = _rot(psi - math.pi / 2).T @ (start - np.asarray(plan.path_start))
    assert local[0] == pytest.approx(plan.nominal[0], abs=1e-9)
    # Every part position in the set starts ahead of the fingers.
    ex, ey, et = plan.uncertainty
    for dth in np.linspace(-et, et, 9):
        for dx in (-ex, ex):
            for dy in (-ey, ey):
                w = outline @ _rot(pose[2] + dth).T + [pose[0] + dx, pose[1] + dy]
                y = (w - plan.path_start) @ np.array([math.cos(psi), math.sin(psi)])
                assert np.min(y) > max(plan.finger_n[1], plan.finger_m[1]) + r


@pytest.mark.parametrize("path", PARTS, ids=[p.stem for p in PARTS])
@pytest.mark.parametrize("target", [0.0, None], ids=["omega0", "free"])
def test_plan_for_every_example_part(path, target):
    spec = load_part_spec(path)
    tool = load_tool(EXAMPLES / "tools" / "paper-tool.yaml")
    # With omega = 0 the part must turn by 5 deg; free: the planner picks the turn.
    pose = (120.0, -40.0, math.radians(5.0 if target is not None else 25.0))
    unc = (1.0, 1.0, math.radians(3.0))
    plan = plan_push(spec.part, tool.tool, pose, unc, mu_contact=0.3, target=target,
                     corner=spec.corner)
    _check_world(plan, spec.part, pose, target)
    if target is None or plan.ok:
        assert plan.status is PlanStatus.OK, plan.ranking
        assert plan.scale >= 1.0 and plan.margin > 0
    else:
        # The alpha = 60 deg parts with the CoM far out (Table I rows 1, 3) leave the paper's
        # narrow tool too little room at the fixed turn; the plan says how much fits.
        assert 0 <= plan.scale < 1 and plan.tolerated[0] == pytest.approx(plan.scale * unc[0])
    assert math.isfinite(plan.push_distance) and plan.push_distance > 0
    assert PushPlan.from_dict(plan.to_dict()).final_pose == plan.final_pose


def test_whole_uncertainty_set_obeys_mason_rule():
    # Sample the world uncertainty box, map each pose independently to (C_x, theta), and
    # check it with the independent Mason implementation (finite facets).
    spec = load_part_spec(EXAMPLES / "parts" / "paper-alpha90-row5.yaml")
    pose = (50.0, 30.0, math.radians(-20.0))
    unc = (2.0, 1.5, math.radians(6.0))
    plan = plan_push(spec.part, TOOL, pose, unc, mu_contact=0.3, target=math.radians(10))
    assert plan.ok
    assert np.all(plan_obeys_mason(plan, spec.part, 0.3))


def test_no_plan_reports_the_tolerated_uncertainty():
    spec = load_part_spec(EXAMPLES / "parts" / "paper-alpha90-row5.yaml")
    plan = plan_push(spec.part, TOOL, (0, 0, 0), (15.0, 15.0, math.radians(30)), mu_contact=0.0,
                     target=0.0)
    assert plan.status is PlanStatus.NO_PLAN
    assert 0 < plan.scale < 1
    # At the tolerated uncertainty a plan exists.
    tol = plan.tolerated
    again = plan_push(spec.part, TOOL, (0, 0, 0), tuple(0.97 * t for t in tol), mu_contact=0.0,
                      target=0.0)
    assert again.ok


def test_guarantee_by_icr_half_planes():
    # Independent: the CoM on the inner sides of the two normal lines through the fingers.
    c = Corner(math.radians(90), (39.6, 30.2))
    n, m = TOOL.n, TOOL.m
    from pushplan.mechanics.stage3 import com_path, vertex_position

    th = np.radians(np.linspace(5, 85, 81))
    cv = vertex_position(th, c.alpha, n, m)
    t = com_path(th, c.alpha, c.com, n, m)
    # Normal through M is perpendicular to the M facet; the inner side contains C.
    dm = np.stack([np.cos(th), np.sin(th)], -1)
    dn = np.stack([np.cos(th + c.alpha), np.sin(th + c.alpha)], -1)
    side_m = np.sign(np.sum((t - m) * dm, -1)) == np.sign(np.sum((cv - m) * dm, -1))
    side_n = np.sign(np.sum((t - n) * dn, -1)) == np.sign(np.sum((cv - n) * dn, -1))
    assert np.array_equal(inner_margin(th, c, n, m) > 0, side_m & side_n)
    res = guaranteed_class(c, n, m)
    assert res.status is Guarantee.MAY_FAIL and res.leaves
    inside = guaranteed_class(c, n, m, (math.radians(38), math.radians(41)))
    assert inside.status is Guarantee.GUARANTEED


# A part in the wrong unit (issue 17): the paper's 90-degree part is a 100 x 80 mm rectangle
# (docs/parts.md); the paper's fingers are 57.9 mm apart (Table I: N_x = -28.5, M_x = 29.4),
# round-fingers.json's 60 mm (its spread_mm) with 4 mm fingers.
ROW5 = EXAMPLES / "parts" / "paper-alpha90-row5.yaml"


def _scaled(part, s):
    from pushplan.part import Part

    return Part([(s * x, s * y) for x, y in part.vertices], (s * part.com[0], s * part.com[1]))


@pytest.mark.parametrize("tool_file, apart", [("paper-tool.yaml", "57.9"),
                                              ("round-fingers.json", "60")])
def test_a_part_in_metres_is_named_not_the_finger_radius(tool_file, apart):
    part = _scaled(load_part_spec(ROW5).part, 1e-3)  # 100 mm written as 0.1
    tool = load_tool(EXAMPLES / "tools" / tool_file).tool
    with pytest.raises(InputError) as info:
        plan_push(part, tool, (0, 0, 0), (1e-3, 1e-3, 0.05))
    assert info.value.field == "part"
    assert str(info.value) == (
        "part: expected a part in millimetres like the tool (the part is 0.1 mm across, the "
        f"fingers {apart} mm apart: metres? give millimetres), got '0.1 mm across'")


def test_a_part_in_inches_gets_the_hint_too():
    part = _scaled(load_part_spec(ROW5).part, 1 / 25.4)  # 100 mm = 3.94 in
    with pytest.raises(InputError, match=r"the part is 3\.94 mm across, the fingers 57\.9 mm "
                                         r"apart: centimetres or inches\? give millimetres"):
        plan_push(part, TOOL, (0, 0, 0), (0.04, 0.04, 0.05))


@pytest.mark.parametrize("side, hint", [(4.0, True), (5.7, False), (30.0, False)])
def test_the_unit_hint_needs_a_part_a_tenth_of_the_finger_distance(side, hint):
    # A square's bounding-box diagonal is side * sqrt(2): 5.66 mm for 4 mm, at most a tenth
    # of 57.9 mm; 8.06 mm for 5.7 mm, more. Neither square can be held (both facets of a
    # corner are shorter than the fingers are apart): the other message then says why.
    from pushplan.part import Part

    square = Part([(0, 0), (side, 0), (side, side), (0, side)], (side / 2, side / 3))
    with pytest.raises(InputError) as info:
        plan_push(square, TOOL, (0, 0, 0), (0.1, 0.1, 0.01))
    assert ("give millimetres" in str(info.value)) is hint
    if not hint:
        assert "facet-too-short" in str(info.value)


def test_a_small_part_with_a_tool_of_its_size_plans_as_in_millimetres():
    # Quasi-static pushing is scale-free in length (docs/conventions.md): the hint must not
    # refuse a part and a tool given both in metres, whose plan has the same angles.
    mm = load_part_spec(ROW5).part
    s = 1e-3
    small = plan_push(_scaled(mm, s), Tool((-28.5 * s, -2.5 * s), (29.4 * s, -2.5 * s)),
                      (0, 0, 0), (s, s, math.radians(3)), target=0.0, clearance=5 * s,
                      settle_tolerance=1e-3)
    big = plan_push(mm, TOOL, (0, 0, 0), (1, 1, math.radians(3)), target=0.0)
    assert small.status is big.status is PlanStatus.OK
    assert small.corner_index == big.corner_index
    assert small.gamma == pytest.approx(big.gamma, abs=1e-9)
    assert small.psi == pytest.approx(big.psi, abs=1e-9)
