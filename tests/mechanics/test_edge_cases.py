"""Numerical edge cases of stage 3: a correct answer (brute force) or a clear status."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushplan import Corner, InputError, Stage3Status, Tool, analyze_stage3, best_tool_rotation
from tests._independent import brute_force_minimum, independent_com_height


def check_against_brute_force(corner: Corner, tool: Tool) -> Stage3Status:
    """The result is either right (brute force) or a status saying why there is none."""
    r = analyze_stage3(corner, tool)
    if r.status in (Stage3Status.DEGENERATE_TOOL, Stage3Status.EMPTY_DOMAIN):
        assert math.isnan(r.theta_f)
        return r.status
    lo, hi = r.domain
    com, n, m = np.array(corner.com), np.array(r.finger_n), np.array(r.finger_m)
    x, fx = brute_force_minimum(corner.alpha, com, n, m, lo, hi)
    ends = [float(independent_com_height(np.array(t), corner.alpha, com, n, m))
            for t in (lo, hi)]
    scale = 1e-9 * (1 + float(np.hypot(*com)) + float(np.hypot(*(m - n))))
    if r.stable:
        assert abs(r.theta_f - x) < 1e-6
        assert r.com[1] == pytest.approx(fx, abs=1e-6 * (1 + abs(fx)))
    else:
        # No interior minimum: the brute-force minimum is at an end or not below the ends.
        assert min(x - lo, hi - x) < 1e-5 or fx >= min(ends) - scale * 1e3
    return r.status


@pytest.mark.parametrize("alpha_deg", [1e-4, 0.01, 0.5, 179.5, 179.99, 179.9999])
def test_alpha_close_to_0_and_180(alpha_deg):
    a = math.radians(alpha_deg)
    com = (40.0 * math.cos(a / 2), 40.0 * math.sin(a / 2))
    check_against_brute_force(Corner(a, com), Tool((-30.0, 0.0), (30.0, 0.0)))


def test_alpha_at_the_limits_is_rejected():
    for a in (0.0, math.pi, -0.1, 4.0):
        with pytest.raises(InputError, match="alpha"):
            Corner(a, (1.0, 1.0))


@pytest.mark.parametrize("rho", [1e-9, 1e-6, 1e-3])
def test_com_close_to_the_vertex(rho):
    a = math.radians(90)
    check_against_brute_force(Corner(a, (rho, rho * 0.7)), Tool((-30.0, 0.0), (30.0, 0.0)))


@pytest.mark.parametrize("xi", [1e-9, 1e-6, 1e-3])
def test_com_close_to_a_facet(xi):
    for a_deg in (60, 90, 120):
        check_against_brute_force(Corner(math.radians(a_deg), (40.0, xi)),
                                  Tool((-28.5, -2.5), (29.4, -2.5)))


def test_com_on_the_facet_is_rejected():
    with pytest.raises(InputError, match="inside the corner's wedge"):
        Corner(math.radians(90), (40.0, 0.0))
    with pytest.raises(InputError, match="inside the corner's wedge"):
        Corner(math.radians(90), (0.0, 40.0))


@pytest.mark.parametrize("gap", [1e-12, 1e-9, 1e-6, 1e-3])
def test_fingers_almost_touching(gap):
    c = Corner(math.radians(90), (39.6, 30.2))
    status = check_against_brute_force(c, Tool((-gap / 2, 0.0), (gap / 2, 0.0)))
    assert status in (Stage3Status.STABLE, Stage3Status.NO_MINIMUM,
                      Stage3Status.DEGENERATE_TOOL)


def test_coincident_fingers_are_degenerate():
    c = Corner(math.radians(90), (39.6, 30.2))
    r = analyze_stage3(c, Tool((3.0, 4.0), (3.0, 4.0)))
    assert r.status is Stage3Status.DEGENERATE_TOOL


@pytest.mark.parametrize("alpha_deg", [120.0, 150.0])
def test_gamma_near_the_collapse_of_the_domain(alpha_deg):
    # For α > 90° the domain (0, π − α + β) closes as β → −(π − α) (eqs. 14–15).
    a = math.radians(alpha_deg)
    c = Corner(a, (10.0, 40.0))
    limit = -(math.pi - a)
    for eps in (1e-3, 1e-6, 1e-9, 0.0, -1e-9, -1e-6):
        t = Tool((-30.0, 0.0), (30.0, 0.0)).with_rotation(limit + eps)
        status = check_against_brute_force(c, t)
        if eps < 0:
            assert status is Stage3Status.EMPTY_DOMAIN


def test_best_rotation_ignores_collapsed_domains():
    # Table I, row 8: the only zero of d is at γ = −59.6° where the domain is 0.4° wide.
    c = Corner(math.radians(120), (0.2, 59.1))
    r = best_tool_rotation(c, Tool((-28.5, -2.5), (29.4, -2.5)))
    lo, hi = r.stage3.domain
    assert hi - lo >= r.min_domain - 1e-12
    assert r.status.value == "unbalanced"
