"""Stage 3 (eqs. 10–15) against an independent geometric model and brute force."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pushplan import (
    Corner,
    DomainEnd,
    Stage3Result,
    Stage3Status,
    Tool,
    analyze_stage3,
    com_height,
    final_orientation,
    push_direction,
    vertex_position,
)
from pushplan.geometry import cross2
from pushplan.mechanics.stage3 import stationary_orientations, trig_coefficients
from tests._independent import brute_force_minimum, independent_com_height, random_case


def test_vertex_position_puts_both_fingers_on_their_facets(rng):
    # Eqs. (10)-(11): N lies on the facet at angle ϑ+α from C, M on the facet at angle ϑ.
    for _ in range(200):
        alpha, _, n, m = random_case(rng)
        th = rng.uniform(0, math.pi / 2)
        c = vertex_position(th, alpha, n, m)
        um = np.array([math.cos(th), math.sin(th)])
        un = np.array([math.cos(th + alpha), math.sin(th + alpha)])
        assert abs(cross2(um, m - c)) < 1e-9 * (1 + np.linalg.norm(m - c))
        assert abs(cross2(un, n - c)) < 1e-9 * (1 + np.linalg.norm(n - c))


def test_com_height_equals_geometric_construction(rng):
    for _ in range(200):
        alpha, com, n, m = random_case(rng)
        th = rng.uniform(0.01, math.pi / 2 - 0.01, size=7)
        np.testing.assert_allclose(com_height(th, alpha, com, n, m),
                                   independent_com_height(th, alpha, com, n, m), atol=1e-8)


def test_trig_polynomial_expansion_equals_eq13(rng):
    for _ in range(200):
        alpha, com, n, m = random_case(rng)
        k = trig_coefficients(alpha, com, n, m)
        th = rng.uniform(-math.pi, math.pi, size=9)
        poly = (k[0] * np.sin(th) + k[1] * np.cos(th) + k[2] * np.sin(2 * th)
                + k[3] * np.cos(2 * th) + k[4])
        np.testing.assert_allclose(poly, independent_com_height(th, alpha, com, n, m),
                                   atol=1e-8)


def test_stationary_points_are_zeros_of_the_derivative(rng):
    for _ in range(200):
        alpha, com, n, m = random_case(rng)
        roots = stationary_orientations(trig_coefficients(alpha, com, n, m))
        for r in roots[np.isfinite(roots)]:
            h = 1e-6
            der = (independent_com_height(np.array(r + h), alpha, com, n, m)
                   - independent_com_height(np.array(r - h), alpha, com, n, m)) / (2 * h)
            assert abs(der) < 1e-5 * (1 + np.linalg.norm(com) + np.linalg.norm(m - n))


def test_final_orientation_matches_brute_force_on_1000_random_cases(rng):
    # Issue 2: ϑ_f agrees with a dense brute-force minimisation of (13) over the domain to
    # 1e-6 rad, and Brent's method agrees with the closed form.
    stable = 0
    for _ in range(1000):
        alpha, com, n, m = random_case(rng)
        tool = Tool(tuple(n), tuple(m))
        corner = Corner(alpha, tuple(com))
        r = analyze_stage3(corner, tool)
        if r.status is Stage3Status.EMPTY_DOMAIN:
            continue
        lo, hi = r.domain
        x, fx = brute_force_minimum(alpha, com, n, m, lo, hi)
        f_lo = float(independent_com_height(np.array(lo), alpha, com, n, m))
        f_hi = float(independent_com_height(np.array(hi), alpha, com, n, m))
        interior = (x - lo > 1e-5 and hi - x > 1e-5 and fx < min(f_lo, f_hi) - 1e-9)
        if interior:
            stable += 1
            assert r.status is Stage3Status.STABLE
            assert abs(r.theta_f - x) < 1e-6
            b = analyze_stage3(corner, tool, method="brent")
            assert b.status is Stage3Status.STABLE
            assert abs(b.theta_f - r.theta_f) < 1e-7
            assert r.depth == pytest.approx(min(f_lo, f_hi) - fx, abs=1e-6)
            assert r.com[1] == pytest.approx(fx, abs=1e-7)
        elif r.status is Stage3Status.NO_MINIMUM:
            expected = DomainEnd.LOW if f_lo <= f_hi else DomainEnd.HIGH
            assert r.falls_at is expected
        assert r.symmetry == pytest.approx(abs(f_hi - f_lo), abs=1e-8)
    assert stable > 400


def test_at_most_one_interior_minimum_in_0_to_pi_over_2(rng):
    # §II-A: "at most one minimum could occur over the interval (0, π/2)".
    for _ in range(2000):
        alpha, com, n, m = random_case(rng)
        th = np.linspace(0, math.pi / 2, 4001)
        f = independent_com_height(th, alpha, com, n, m)
        interior_minima = np.sum((f[1:-1] < f[:-2]) & (f[1:-1] < f[2:]))
        assert interior_minima <= 1


def test_batch_equals_scalar(rng):
    cases = [random_case(rng) for _ in range(300)]
    alpha = np.array([c[0] for c in cases])
    com = np.array([c[1] for c in cases])
    n = np.array([c[2] for c in cases])
    m = np.array([c[3] for c in cases])
    batch = final_orientation(alpha, com, n, m)
    for i, (a, t, nn, mm) in enumerate(cases):
        r = analyze_stage3(Corner(a, tuple(t)), Tool(tuple(nn), tuple(mm)))
        if r.stable:
            assert batch[i] == pytest.approx(r.theta_f, abs=1e-12)
        else:
            assert math.isnan(batch[i])


def test_moving_both_fingers_together_keeps_theta_f(rng):
    for _ in range(300):
        alpha, com, n, m = random_case(rng)
        corner, tool = Corner(alpha, tuple(com)), Tool(tuple(n), tuple(m))
        r0 = analyze_stage3(corner, tool)
        r1 = analyze_stage3(corner, tool.translated(rng.uniform(-100, 100, size=2)))
        assert r0.status is r1.status
        if r0.stable:
            assert r1.theta_f == pytest.approx(r0.theta_f, abs=1e-9)
            assert r1.depth == pytest.approx(r0.depth, abs=1e-7)


def test_mirroring_the_corner_mirrors_the_answer(rng):
    # Mirror x -> -x: the N facet becomes the M facet, fingers swap, ϑ_f' = π − α − ϑ_f.
    for _ in range(300):
        alpha, com, n, m = random_case(rng)
        corner, tool = Corner(alpha, tuple(com)), Tool(tuple(n), tuple(m))
        r0 = analyze_stage3(corner, tool)
        mt = Tool((-m[0], m[1]), (-n[0], n[1]))
        r1 = analyze_stage3(corner.mirrored(), mt)
        assert r0.status is r1.status
        if r0.stable:
            assert r1.theta_f == pytest.approx(math.pi - alpha - r0.theta_f, abs=1e-9)
            assert r1.vertex[0] == pytest.approx(-r0.vertex[0], abs=1e-7)
            assert r1.com[1] == pytest.approx(r0.com[1], abs=1e-7)


@pytest.mark.parametrize("k", [1e-3, 0.5, 7.0, 2500.0])
def test_scaling_all_lengths_keeps_theta_f(rng, k):
    for _ in range(200):
        alpha, com, n, m = random_case(rng)
        r0 = analyze_stage3(Corner(alpha, tuple(com)), Tool(tuple(n), tuple(m)))
        r1 = analyze_stage3(Corner(alpha, tuple(com * k)), Tool(tuple(n * k), tuple(m * k)))
        assert r0.status is r1.status
        if r0.stable:
            assert r1.theta_f == pytest.approx(r0.theta_f, abs=1e-9)
            assert r1.depth == pytest.approx(r0.depth * k, rel=1e-6)


def test_symmetric_corner_and_level_tool_give_d_zero():
    # §II-B and Fig. 8: a CoM on the bisector with M_y = N_y gives d = 0 and ϑ_f = π/2 − α/2.
    alpha = math.radians(90)
    com = (30.0, 30.0)
    r = analyze_stage3(Corner(alpha, com), Tool((-30.0, 0.0), (30.0, 0.0)))
    assert r.stable
    assert r.symmetry == pytest.approx(0.0, abs=1e-9)
    assert r.theta_f == pytest.approx(math.pi / 4, abs=1e-9)
    assert r.domain == pytest.approx((0.0, math.pi / 2))


def test_fig9_like_failure_reports_the_end():
    # Fig. 9: a CoM far along one facet and a narrow tool: ᴳT_y is monotonic, no minimum.
    r = analyze_stage3(Corner(math.radians(90), (120.0, 5.0)), Tool((-10.0, 0.0), (10.0, 0.0)))
    assert r.status is Stage3Status.NO_MINIMUM
    th = np.linspace(*r.domain, 2001)
    f = independent_com_height(th, r.alpha, np.array(r.com_part), np.array(r.finger_n),
                               np.array(r.finger_m))
    end = DomainEnd.LOW if f[0] < f[-1] else DomainEnd.HIGH
    assert r.falls_at is end
    assert np.all(np.diff(f) < 0) or np.all(np.diff(f) > 0)


def test_degenerate_and_empty_statuses():
    c = Corner(math.radians(90), (30.0, 30.0))
    assert analyze_stage3(c, Tool((1.0, 2.0), (1.0, 2.0))).status is Stage3Status.DEGENERATE_TOOL
    assert analyze_stage3(c, Tool((5.0, 0.0), (-5.0, 0.0))).status is \
        Stage3Status.DEGENERATE_TOOL
    # α = 120°, β = −70°: ϑ_l = max(β, −30°, 0) = 0 > ϑ_h = min(π − α + β, ...) = −10°.
    c120 = Corner(math.radians(120), (10.0, 40.0))
    t = Tool((-30.0, 0.0), (30.0, 0.0)).with_rotation(math.radians(-70))
    assert analyze_stage3(c120, t).status is Stage3Status.EMPTY_DOMAIN


def test_push_direction_gives_the_target_orientation():
    # §III: ψ = ω − ϑ_f + π/2; the part then lies at ψ − π/2 + ϑ_f = ω in the world.
    for omega in (0.0, 0.3, -2.0):
        for th in (0.2, 1.1):
            psi = float(push_direction(th, omega))
            assert psi - math.pi / 2 + th == pytest.approx(omega)


def test_result_json_round_trip(rng):
    for _ in range(50):
        alpha, com, n, m = random_case(rng)
        r = analyze_stage3(Corner(alpha, tuple(com)), Tool(tuple(n), tuple(m)))
        back = Stage3Result.from_dict(r.to_dict())
        assert back.status is r.status
        for a, b in zip(back.to_dict().values(), r.to_dict().values(), strict=True):
            assert a == b


def test_ferrari_roots_equal_companion_eigenvalues(rng):
    # Two closed forms of the stationary points: Ferrari (real quartic in tan half-angle)
    # and the eigenvalues of the complex companion matrix (docs/theory.md).
    cases = [random_case(rng) for _ in range(3000)]
    # Degenerate ones: a CoM on the bisector with level fingers (stationary at π/4 exactly).
    cases += [(math.pi / 2, np.array([30.0, 30.0]), np.array([-30.0, 0.0]),
               np.array([30.0, 0.0]))]
    cases += [(math.radians(60), np.array([40.0, 40 * math.tan(math.radians(30))]),
               np.array([-20.0, 5.0]), np.array([20.0, 5.0]))]
    k = np.array([trig_coefficients(*c) for c in cases])
    a = np.sort(np.nan_to_num(stationary_orientations(k), nan=9.0), axis=-1)
    b = np.sort(np.nan_to_num(stationary_orientations(k, method="eig"), nan=9.0), axis=-1)
    np.testing.assert_allclose(a, b, atol=1e-9)


def test_batch_across_blocks_matches_brute_force(rng):
    from pushplan.mechanics import stage3

    count = 2 * stage3._BLOCK + 123
    cases = [random_case(rng) for _ in range(count)]
    alpha = np.array([c[0] for c in cases])
    com = np.array([c[1] for c in cases])
    n = np.array([c[2] for c in cases])
    m = np.array([c[3] for c in cases])
    theta = final_orientation(alpha, com, n, m).reshape(count)
    for i in rng.choice(count, size=150, replace=False):
        lo, hi = (float(v) for v in stage3.orientation_domain(alpha[i], n[i], m[i]))
        if not hi > lo:
            assert math.isnan(theta[i])
            continue
        x, fx = brute_force_minimum(alpha[i], com[i], n[i], m[i], lo, hi, iterations=80)
        ends = [float(independent_com_height(np.array(t), alpha[i], com[i], n[i], m[i]))
                for t in (lo, hi)]
        if x - lo > 1e-5 and hi - x > 1e-5 and fx < min(ends) - 1e-9:
            assert theta[i] == pytest.approx(x, abs=1e-6)
        elif x - lo < 1e-7 or hi - x < 1e-7:
            assert math.isnan(theta[i])


def test_many_pairs_at_once_match_brute_force_and_flag_degenerate_tools(rng):
    # analyze_stage3_many (the planner's tool-rotation search) evaluates all pairs in one
    # closed form: each stable ϑ_f is the dense brute-force minimum of the independent
    # geometric model, and the degenerate tools among them (fingers together or in the
    # wrong order) are reported as such without disturbing their neighbours.
    from pushplan.mechanics.stage3 import analyze_stage3_many

    corners, tools, degenerate = [], [], []
    for i in range(200):
        a, t, n, m = random_case(rng)
        corners.append(Corner(a, tuple(t)))
        bad = i % 17 == 0
        tools.append(Tool(tuple(n), tuple(n if i % 34 == 0 else 2 * n - m) if bad else tuple(m)))
        degenerate.append(bad)
    many = analyze_stage3_many(corners, tools)
    stable = 0
    for c, tool, r, bad in zip(corners, tools, many, degenerate, strict=True):
        if bad:
            assert r.status is Stage3Status.DEGENERATE_TOOL
            continue
        assert r.status is not Stage3Status.DEGENERATE_TOOL
        if r.stable:
            stable += 1
            lo, hi = r.domain
            x, _ = brute_force_minimum(c.alpha, np.array(c.com), tool.n, tool.m, lo, hi)
            assert r.theta_f == pytest.approx(x, abs=1e-6)
    assert stable > 60


def test_stable_final_orientations_of_many_rotations_match_brute_force(rng):
    # The planner's search for a rest clear of the facets' ends asks one corner's ϑ_f for
    # ~200 tool rotations at once: each finite value is the dense brute-force minimum of the
    # independent geometric model (an interior minimum below both domain ends), and NaN
    # falls only where the brute force finds the minimum at a domain end or the tool is
    # degenerate (fingers in the wrong order after the rotation).
    from pushplan.mechanics import stage3
    from pushplan.mechanics.stage3 import stable_final_orientations

    checked = interior = 0
    for _ in range(12):
        a, t, n, m = random_case(rng)
        corner = Corner(a, tuple(t))
        gammas = rng.uniform(-1.5, 1.5, 200)
        ns = np.stack([n[0] * np.cos(gammas) - n[1] * np.sin(gammas),
                       n[0] * np.sin(gammas) + n[1] * np.cos(gammas)], -1)
        ms = np.stack([m[0] * np.cos(gammas) - m[1] * np.sin(gammas),
                       m[0] * np.sin(gammas) + m[1] * np.cos(gammas)], -1)
        theta = stable_final_orientations(corner, ns, ms)
        for k in rng.choice(200, size=15, replace=False):
            checked += 1
            if ms[k, 0] - ns[k, 0] <= 0:
                assert math.isnan(theta[k])
                continue
            lo, hi = (float(v) for v in stage3.orientation_domain(a, ns[k], ms[k]))
            if not hi > lo:
                assert math.isnan(theta[k])
                continue
            x, fx = brute_force_minimum(a, t, ns[k], ms[k], lo, hi, iterations=80)
            ends = [float(independent_com_height(np.array(v), a, t, ns[k], ms[k]))
                    for v in (lo, hi)]
            if x - lo > 1e-5 and hi - x > 1e-5 and fx < min(ends) - 1e-9:
                interior += 1
                assert theta[k] == pytest.approx(x, abs=1e-6)
            elif x - lo < 1e-7 or hi - x < 1e-7:
                assert math.isnan(theta[k])
    assert checked == 180 and interior > 30
