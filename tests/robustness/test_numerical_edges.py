"""Numerical edge cases of stage 2 and the planner: a right answer or a clear status.

Stage 3's own edge cases are in ``tests/mechanics/test_edge_cases.py``. Here the capture
region (eqs. 2–7) is checked against the independent Mason rule of ``tests/mason.py`` and
the planner's output against plain-trigonometry checks (``tests/test_planning.py``), a
brute-force minimum of eq. (13) and Mason's rule over the whole uncertainty set. Where the
planner gives no plan, its reason is checked by brute force over the tool rotation γ.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushplan.corner import Corner
from pushplan.errors import InputError
from pushplan.mechanics.stage2 import MU_CONTACT_MAX, capture_region
from pushplan.mechanics.symmetry import MIN_DOMAIN
from pushplan.part import Part
from pushplan.planning import PlanStatus, PushPlan, default_clearance, plan_push
from pushplan.reference import TABLE_I, TABLE_I_FINGER_M, TABLE_I_FINGER_N
from pushplan.tool import Tool
from tests._independent import brute_force_minimum, independent_com_height
from tests.mason import plan_obeys_mason, valid_start
from tests.test_planning import _check_world
from tests.test_stage2 import _near_boundary

TOOL = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M)
ROW5 = TABLE_I[4]  # Balorda & Bajd 1994, Table I, row 5 (Fig. 4's example)
RECT = [(0.0, 0.0), (100.0, 0.0), (100.0, 80.0), (0.0, 80.0)]


# ----------------------------------------------------------------------------- stage 2

def _region_agrees_with_mason(corner: Corner, tool: Tool, mu: float, scale: float,
                              n: int = 3000, seed: int = 5) -> None:
    """The region and Mason's rule agree on random starts away from the region's boundary;
    the starts are drawn around the region (and past its orientation range) so both
    verdicts occur."""
    reg = capture_region(corner, tool, mu)
    lo, hi = reg.theta_range
    rng = np.random.default_rng(seed)
    th = rng.uniform(lo - 0.05, hi + 0.05, n)
    left, right = reg.bounds(np.clip(th, lo + 1e-9, hi - 1e-9))
    left = np.where(np.isfinite(left), left, tool.n[0])
    right = np.where(np.isfinite(right), right, tool.m[0])
    span = np.maximum(np.abs(right - left), 0.05 * scale)
    cx = rng.uniform(np.minimum(left, right) - span, np.maximum(left, right) + span)
    mason = valid_start(cx, th, corner.alpha, corner.com, tool.n, tool.m, mu,
                        height=1000.0 * scale)
    ours = reg.contains(cx, th)
    band = _near_boundary(reg, cx, th, dx=1e-6 * scale, dth=1e-7)
    assert not np.any((ours != mason) & ~band)
    assert np.sum(mason & ~band) > 10 and np.sum(~mason & ~band) > 10


def _wedge(alpha_deg: float, rho: float = 40.0, frac: float = 0.5) -> Corner:
    a = math.radians(alpha_deg)
    return Corner(a, (rho * math.cos(frac * a), rho * math.sin(frac * a)))


@pytest.mark.parametrize("mu", [0.0, 0.3])
@pytest.mark.parametrize("alpha_deg", [0.5, 2.0, 178.0, 179.5])
def test_region_for_alpha_close_to_0_and_180(alpha_deg, mu):
    _region_agrees_with_mason(_wedge(alpha_deg), TOOL, mu, 1.0)


@pytest.mark.parametrize("com", [(1e-3, 0.7e-3), (40.0, 1e-6), (1e-6, 40.0)],
                         ids=["near-vertex", "near-m-facet", "near-n-facet"])
def test_region_for_com_close_to_the_vertex_or_a_facet(com):
    _region_agrees_with_mason(Corner(math.radians(90), com), TOOL, 0.3, 1.0)


def test_region_for_fingers_almost_touching():
    # Fingers 1e-3 mm apart: the left bound passes the right one at every ϑ, so the region
    # is empty (a single-point push cannot be made safe, §II-B); Mason's rule agrees on a
    # dense grid of starts.
    corner = Corner(math.radians(ROW5.alpha_deg), (ROW5.eta_mm, ROW5.xi_mm))
    tool = Tool((-5e-4, 0.0), (5e-4, 0.0))
    reg = capture_region(corner, tool, 0.3)
    assert reg.max_width() == 0.0 and reg.area() == 0.0 and reg.polygons() == []
    lo, hi = reg.theta_range
    cx, th = np.meshgrid(np.linspace(-0.01, 0.01, 201), np.linspace(lo, hi, 200))
    assert not np.any(valid_start(cx, th, corner.alpha, corner.com, tool.n, tool.m, 0.3,
                                  height=1.0))
    assert not np.any(reg.contains(cx, th))


@pytest.mark.parametrize("k", [2.5e-5, 1e-3, 1e2, 1e4], ids=["1e-3mm", "micro", "1e4mm", "huge"])
def test_region_for_tiny_and_huge_parts(k):
    corner = Corner(math.radians(ROW5.alpha_deg), (ROW5.eta_mm * k, ROW5.xi_mm * k))
    tool = Tool((TOOL.finger_n[0] * k, TOOL.finger_n[1] * k),
                (TOOL.finger_m[0] * k, TOOL.finger_m[1] * k))
    _region_agrees_with_mason(corner, tool, 0.3, k)
    # Eqs. (2)–(7) are homogeneous in length: the bounds scale by k exactly.
    base = capture_region(Corner(math.radians(90), (ROW5.eta_mm, ROW5.xi_mm)), TOOL, 0.3)
    th = np.linspace(-0.2, 1.8, 101)
    for ours, ref in zip(capture_region(corner, tool, 0.3).bounds(th), base.bounds(th),
                         strict=True):
        np.testing.assert_allclose(ours, k * ref, rtol=1e-12, atol=1e-12 * k)


@pytest.mark.parametrize("mu", [0.0, 1.0, MU_CONTACT_MAX])
def test_region_for_zero_and_large_friction(mu):
    corner = Corner(math.radians(ROW5.alpha_deg), (ROW5.eta_mm, ROW5.xi_mm))
    _region_agrees_with_mason(corner, TOOL, mu, 1.0)
    # §II: friction only enlarges the region; eq. (7)'s range is (−atan μ, π − α + atan μ).
    lo, hi = capture_region(corner, TOOL, mu).theta_range
    assert (lo, hi) == pytest.approx((-math.atan(mu), math.pi / 2 + math.atan(mu)))


def test_friction_past_the_limit_is_an_error():
    corner = Corner(math.radians(90), (39.6, 30.2))
    for mu in (MU_CONTACT_MAX * (1 + 1e-12), 1e6, -1e-12, math.nan):
        with pytest.raises(InputError, match="mu_contact: expected"):
            capture_region(corner, TOOL, mu)


# ----------------------------------------------------------------------------- planner

def _domain(alpha: float, n: np.ndarray, m: np.ndarray) -> tuple[float, float]:
    """Eqs. (14)–(15) written out again."""
    beta = math.atan2(m[1] - n[1], m[0] - n[0])
    return (max(beta, math.pi / 2 - alpha, 0.0),
            min(math.pi - alpha + beta, math.pi - alpha, math.pi / 2))


def _no_gamma_holds(corner: Corner, tool: Tool) -> bool:
    """Brute force over γ: no rotation with a domain at least MIN_DOMAIN wide has an interior
    minimum of eq. (13) clear of both domain ends."""
    com = np.asarray(corner.com)
    for g in np.radians(np.linspace(-89.5, 89.5, 359)):
        t = tool.with_rotation(float(g))
        n, m = t.n, t.m
        lo, hi = _domain(corner.alpha, n, m)
        if hi - lo < MIN_DOMAIN:
            continue
        th = np.linspace(lo, hi, 4001)
        f = independent_com_height(th, corner.alpha, com, n, m)
        i = int(np.argmin(f))
        if 2 <= i <= th.size - 3 and f[i] < min(f[0], f[-1]) - 1e-9 * (1 + abs(f[i])):
            return False
    return True


def _check_plan(plan: PushPlan, part: Part, pose, target, mu: float) -> None:
    _check_world(plan, part, pose, target)
    # ϑ_f is the minimum of eq. (13) for the pushed (effective) corner and the fingers.
    pc = part.corner(plan.corner_index, plan.finger_radius)
    n, m = np.asarray(plan.finger_n), np.asarray(plan.finger_m)
    lo, hi = _domain(pc.alpha, n, m)
    x, _ = brute_force_minimum(pc.alpha, np.asarray(pc.corner.com), n, m, lo, hi)
    assert plan.theta_f == pytest.approx(x, abs=1e-6)
    if plan.status is PlanStatus.OK:
        assert plan.scale >= 1.0
        assert np.all(plan_obeys_mason(plan, part, mu))
    elif plan.scale == 0.0:
        assert plan.tolerated == (0.0, 0.0, 0.0)  # says that nothing fits
    else:
        # The tolerated set, strictly inside, obeys the rule.
        assert np.all(plan_obeys_mason(plan, part, mu, shrink=0.9 * plan.scale))


def _acute(alpha_deg: float, length: float = 1000.0) -> Part:
    a = math.radians(alpha_deg)
    return Part([(0, 0), (length, 0), (length * math.cos(a), length * math.sin(a))],
                (length / 3 * math.cos(a / 2), length / 3 * math.sin(a / 2)))


def _obtuse(alpha_deg: float) -> Part:
    """A pentagon whose vertex 1 has the interior angle alpha_deg (close to 180)."""
    half = math.radians(180.0 - alpha_deg) / 2
    return Part([(0, 0), (100, -100 * math.tan(half)), (200, 0), (200, 80), (0, 80)],
                (100, 40))


def _scaled(k: float) -> tuple[Part, Tool]:
    part = Part([(x * k, y * k) for x, y in RECT], (ROW5.eta_mm * k, ROW5.xi_mm * k))
    tool = Tool((TOOL.finger_n[0] * k, TOOL.finger_n[1] * k),
                (TOOL.finger_m[0] * k, TOOL.finger_m[1] * k))
    return part, tool


DEG3 = math.radians(3.0)
#: (id, part, tool, pose, uncertainty, μ_c, target, corner, planner keywords)
PLANS = [
    ("alpha-0.5", _acute(0.5), TOOL, (0, 0, 0.1), (1, 1, DEG3), 0.3, 0.0, 0, {}),
    ("alpha-2-small-tool", _acute(2.0), Tool((-2.5, 0), (2.5, 0)), (0, 0, 0.1), (1, 1, DEG3),
     0.3, 0.0, 0, {}),
    ("alpha-10", _acute(10.0), TOOL, (0, 0, 0.1), (1, 1, DEG3), 0.3, 0.0, 0, {}),
    ("alpha-179-forced", _obtuse(179.0), TOOL, (0, 0, 0.1), (1, 1, DEG3), 0.3, 0.0, 1, {}),
    ("alpha-179.999-any", _obtuse(179.999), TOOL, (0, 0, 0.1), (1, 1, DEG3), 0.3, 0.0, None,
     {}),
    ("com-near-vertex", Part(RECT, (1e-3, 1e-3)), TOOL, (5, 5, 0.1), (1, 1, DEG3), 0.3, 0.0, 0,
     {}),
    ("com-near-m-facet", Part(RECT, (50, 1e-6)), TOOL, (5, 5, 0.1), (1, 1, DEG3), 0.3, 0.0, 0,
     {}),
    ("com-near-n-facet", Part(RECT, (1e-4, 50)), TOOL, (5, 5, 0.1), (1, 1, DEG3), 0.3, 0.0, 0,
     {}),
    ("fingers-1e-3-apart", Part(RECT, (39.6, 30.2)), Tool((-5e-4, -2.5), (5e-4, -2.5)),
     (0, 0, 0.1), (1, 1, DEG3), 0.3, 0.0, 0, {}),
    ("micro-part", *_scaled(1e-3), (0, 0, 0.1), (1e-3, 1e-3, DEG3), 0.3, 0.0, 0, {}),
    ("micro-part-scaled-clearance", *_scaled(1e-3), (0, 0, 0.1), (1e-3, 1e-3, DEG3), 0.3, 0.0,
     0, {"clearance": 5e-3}),
    ("part-1e-3-mm", *_scaled(1e-5), (0, 0, 0.1), (1e-5, 1e-5, DEG3), 0.3, 0.0, 0, {}),
    ("part-1e-3-mm-scaled-clearance", *_scaled(1e-5), (0, 0, 0.1), (1e-5, 1e-5, DEG3), 0.3,
     0.0, 0, {"clearance": 5e-5}),
    ("huge-part", *_scaled(100.0), (3e4, -2e4, 0.1), (100, 100, DEG3), 0.3, 0.0, 0, {}),
    ("zero-uncertainty", Part(RECT, (39.6, 30.2)), TOOL, (0, 0, 0.1), (0, 0, 0), 0.3, 0.0,
     None, {}),
    ("zero-uncertainty-free", Part(RECT, (39.6, 30.2)), TOOL, (0, 0, 0.1), (0, 0, 0), 0.3, None,
     None, {}),
    ("mu-0", Part(RECT, (39.6, 30.2)), TOOL, (0, 0, 0.1), (1, 1, DEG3), 0.0, 0.0, 0, {}),
    ("mu-0-free", Part(RECT, (39.6, 30.2)), TOOL, (0, 0, 0.1), (1, 1, DEG3), 0.0, None, None,
     {}),
    ("mu-max", Part(RECT, (39.6, 30.2)), TOOL, (0, 0, 0.1), (1, 1, DEG3), MU_CONTACT_MAX, 0.0,
     0, {}),
    ("mu-max-free", Part(RECT, (39.6, 30.2)), TOOL, (0, 0, 0.1), (1, 1, DEG3), MU_CONTACT_MAX,
     None, None, {}),
]


@pytest.mark.parametrize("case", PLANS, ids=[c[0] for c in PLANS])
def test_planner_edge_case(case):
    _, part, tool, pose, unc, mu, target, corner, kw = case
    try:
        plan = plan_push(part, tool, pose, unc, mu_contact=mu, target=target, corner=corner,
                         **kw)
    except InputError as exc:
        # A clear refusal: it names the part and every corner's reason, and the reason is
        # true (brute force over γ: no rotation holds the corner).
        msg = str(exc)
        assert msg.startswith("part: expected a part with at least one corner that the tool "
                              "can hold (every corner: ")
        assert "\n" not in msg
        pcs = [part.corner(corner)] if corner is not None else part.corners()
        for pc in pcs:
            if f"{pc.source_index}: no-minimum" in msg:
                assert _no_gamma_holds(pc.corner, tool), pc.source_index
        return
    _check_plan(plan, part, pose, target, mu)


def test_planner_refusals_are_the_expected_ones():
    # The cases above that have no plan, by brute force over γ (no stable rest for any
    # rotation of the tool): a sliver of 0.5°, a corner of 179°, fingers 1e-3 mm apart.
    assert _no_gamma_holds(_acute(0.5).corner(0).corner, TOOL)
    assert _no_gamma_holds(_obtuse(179.0).corner(1).corner, TOOL)
    assert _no_gamma_holds(Part(RECT, (39.6, 30.2)).corner(0).corner,
                           Tool((-5e-4, -2.5), (5e-4, -2.5)))
    # ... and the brute force does find a rotation where the planner plans one.
    assert not _no_gamma_holds(Part(RECT, (39.6, 30.2)).corner(0).corner, TOOL)


def test_planner_default_clearance_scales_with_the_part():
    # The default start clearance is a fraction of the part's radius (docs/api.md): a
    # micro-part plans the same push scaled; an explicit clearance is taken as given.
    big = plan_push(*_scaled(1.0), (0, 0, 0.1), (1, 1, DEG3), mu_contact=0.3, target=0.0,
                    corner=0)
    small = plan_push(*_scaled(1e-3), (0, 0, 0.1), (1e-3, 1e-3, DEG3), mu_contact=0.3,
                      target=0.0, corner=0)
    assert small.push_distance == pytest.approx(1e-3 * big.push_distance, rel=1e-6)
    fixed = plan_push(*_scaled(1e-3), (0, 0, 0.1), (1e-3, 1e-3, DEG3), mu_contact=0.3,
                      target=0.0, corner=0, clearance=5.0)
    # Only the approach grows, by the difference of the clearances.
    gap = default_clearance(_scaled(1e-3)[0])
    assert fixed.push_distance - small.push_distance == pytest.approx(5.0 - gap, rel=1e-9)
