"""Monte Carlo over an uncertainty set, and the support pressure distributions."""

from __future__ import annotations

import io
import json
import math
from dataclasses import replace

import numpy as np
import pytest

from pushplan import Corner, Tool, analyze_stage3
from pushplan.errors import InputError
from pushplan.geometry import Pose
from pushplan.polygon import point_in_polygon
from pushplan.progress import Progress
from pushplan.sim.corner_scene import corner_scene
from pushplan.sim.montecarlo import (
    MonteCarloResult,
    Uncertainty,
    monte_carlo,
    part_entropy,
    sample_scenes,
)
from pushplan.sim.pressure import (
    HUB_RADIUS,
    PRESSURE_KINDS,
    fit_weights,
    make_pressure,
    point_pressure,
)
from pushplan.sim.scene import Wiggle

ROW5 = Corner(math.radians(90.0), (39.6, 30.2))  # Table I, row 5
TOOL5 = Tool((-28.5, -2.5), (29.4, -2.5), math.radians(14.8))
TOOL_POSE = Pose(250.0, -40.0, math.radians(-30.0))


def _nominal(**kw: object) -> object:
    return corner_scene(ROW5, TOOL5, math.radians(50.0), push_distance=200.0, clearance=15.0,
                        tool_pose=TOOL_POSE, **kw)  # type: ignore[arg-type]


def test_frictionless_run_lands_on_the_analytic_world_pose() -> None:
    sc = _nominal()
    r = monte_carlo(sc, (2.0, 2.0, math.radians(10.0)), trials=24, seed=3, workers=1)
    assert r.trials == 24 and r.valid == 24
    assert r.success_rate == 1.0 and r.settled_rate == 1.0
    # World orientation = the tool's world angle + ϑ_f (the paper's ω = ψ − π/2 + ϑ_f).
    expected = TOOL_POSE.theta + analyze_stage3(ROW5, TOOL5).theta_f
    for v in (r.theta_final.mean, r.theta_final.min, r.theta_final.max):
        assert v == pytest.approx(expected, abs=math.radians(0.2))
    assert r.theta_final.range < math.radians(0.05)
    # The CoM at rest is the analytic ᴳT(ϑ_f), moved with the tool to the end of the push.
    s3 = analyze_stage3(ROW5, TOOL5)
    com_end = TOOL_POSE.apply([s3.com[0], s3.com[1] + sc.push_distance])  # type: ignore
    assert r.x_final.mean == pytest.approx(com_end[0], abs=0.05)
    assert r.y_final.mean == pytest.approx(com_end[1], abs=0.05)
    assert 0 < r.push_distance.median <= r.push_distance.p99 <= r.push_distance.max
    assert r.push_distance.max < sc.push_distance  # type: ignore[attr-defined]


def test_entropy_definition() -> None:
    res = (0.1, 0.1, math.radians(0.1))
    unc = Uncertainty(2.0, 3.0, math.radians(10.0))
    r = monte_carlo(_nominal(), unc, trials=16, seed=5, workers=1, resolution=res)
    # H0 = log2 of the box over the cell: (4 / 0.1) (6 / 0.1) (20° / 0.1°).
    h0 = math.log2(40.0) + math.log2(60.0) + math.log2(200.0)
    assert r.entropy_initial_bits == pytest.approx(h0, rel=1e-12)
    assert r.entropy_bits == pytest.approx(r.entropy_initial_bits - r.entropy_final_bits)
    # The final poses agree to far better than a cell: at most a cell boundary apart.
    assert r.entropy_final_bits <= 1.0
    assert r.entropy_bound_bits <= r.entropy_bits + 1e-9
    assert r.entropy_bound_bits > h0 - 3.0


def test_part_entropy_counts_cells() -> None:
    # 8 poses in 4 distinct cells, two each: exactly 2 bits.
    cells = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    poses = np.repeat(cells, 2, axis=0) * 0.5 + 0.01
    assert part_entropy(poses, (0.5, 0.5, 0.5)) == pytest.approx(2.0)
    assert part_entropy(poses, (10.0, 10.0, 10.0)) == pytest.approx(0.0)


def test_workers_and_chunks_do_not_change_the_result() -> None:
    sc = _nominal(mu_contact=0.2)
    unc = (2.0, 2.0, math.radians(15.0))
    a = monte_carlo(sc, unc, trials=30, seed=11, workers=1, chunk_size=30)
    b = monte_carlo(sc, unc, trials=30, seed=11, workers=2, chunk_size=7)
    # The same pushes: equal up to the solver's tolerance (the batch composition only
    # changes the order of Newton's iterations).
    fa, fb = _flat(a.to_dict()), _flat(b.to_dict())
    assert fa.keys() == fb.keys()
    for k in fa:
        if isinstance(fa[k], float):
            assert fb[k] == pytest.approx(fa[k], rel=1e-9, abs=1e-9), k
        else:
            assert fb[k] == fa[k], k
    c = monte_carlo(sc, unc, trials=30, seed=12, workers=1)
    assert c.theta_final != a.theta_final


def _flat(d: dict[str, object], pre: str = "") -> dict[str, object]:
    out: dict[str, object] = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{pre}{k}."))
        else:
            out[f"{pre}{k}"] = v
    return out


def test_friction_spreads_and_wiggle_gathers() -> None:
    sc = _nominal(mu_contact=0.3)
    unc = (1.0, 1.0, math.radians(25.0))
    still = monte_carlo(sc, unc, trials=12, seed=2, workers=1)
    assert still.success_rate == 1.0
    assert still.theta_final.range > math.radians(5.0)
    longer = replace(sc, push_distance=350.0)  # type: ignore[type-var]
    wig = monte_carlo(longer, unc, trials=4, seed=2, workers=1, wiggle=Wiggle(2.0, 1.0))
    assert wig.success_rate == 1.0
    assert wig.theta_final.range < math.radians(0.5)
    assert wig.wiggle == Wiggle(2.0, 1.0) and still.wiggle is None


def test_invalid_starts_are_counted_not_simulated() -> None:
    # A y-uncertainty larger than the clearance puts some starts inside the fingers.
    r = monte_carlo(_nominal(), (0.5, 25.0, 0.0), trials=40, seed=1, workers=1)
    assert 0 < r.valid < r.trials
    assert r.success_rate == 1.0


def test_random_pressure_per_trial_is_reproducible() -> None:
    sc = _nominal()
    a = sample_scenes(sc, Uncertainty(1.0, 1.0, 0.1), 5, 9, pressure="random")  # type: ignore
    b = sample_scenes(sc, Uncertainty(1.0, 1.0, 0.1), 5, 9, pressure="random")  # type: ignore
    assert [s.pressure for s in a] == [s.pressure for s in b]
    assert len({s.pressure for s in a}) == 5
    r = monte_carlo(sc, (1.0, 1.0, 0.1), trials=6, seed=9, workers=1, pressure="random")
    assert r.pressure == "random" and r.success_rate == 1.0


def test_result_round_trip() -> None:
    r = monte_carlo(_nominal(), (1.0, 1.0, 0.1), trials=4, seed=0, workers=1,
                    wiggle=Wiggle(1.0, 2.0))
    back = MonteCarloResult.from_dict(json.loads(json.dumps(r.to_dict(), allow_nan=True)))
    assert back == r


def test_bad_input() -> None:
    sc = _nominal()
    with pytest.raises(InputError, match="uncertainty.theta"):
        monte_carlo(sc, (1.0, 1.0, -0.1), trials=2)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="trials"):
        monte_carlo(sc, (1.0, 1.0, 0.1), trials=0)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="pressure"):
        monte_carlo(sc, (1.0, 1.0, 0.1), trials=2, pressure="soft")  # type: ignore
    with pytest.raises(InputError, match="workers"):
        monte_carlo(sc, (1.0, 1.0, 0.1), trials=2, workers=0)  # type: ignore[arg-type]


def test_progress_bar_only_where_asked(capsys: pytest.CaptureFixture[str]) -> None:
    monte_carlo(_nominal(), (1.0, 1.0, 0.1), trials=2, seed=0, workers=1)  # type: ignore
    assert capsys.readouterr().err == ""  # stderr is not a terminal here
    buf = io.StringIO()
    with Progress(4, "sim", enabled=True, stream=buf) as bar:
        for _ in range(4):
            bar.advance()
    text = buf.getvalue()
    assert "sim [" in text and "4/4" in text and text.endswith("\n")


@pytest.mark.parametrize("kind", PRESSURE_KINDS)
def test_pressure_centroid_is_the_com(kind: str) -> None:
    outline = [(0.0, 0.0), (80.0, 0.0), (95.0, 40.0), (30.0, 70.0), (-10.0, 35.0)]
    for com in ((40.0, 30.0), (75.0, 8.0), (5.0, 33.0)):
        p = make_pressure(kind, outline, com, rng=np.random.default_rng(4))
        w = np.asarray(p.weights)
        pts = np.asarray(p.points)
        assert np.all(w > 0) and w.sum() == pytest.approx(1.0, abs=1e-12)
        assert np.abs(w @ pts - np.asarray(com)).max() < 1e-9
        assert p.kind == kind


def test_uniform_pressure_is_uniform_when_the_com_is_the_area_centroid() -> None:
    sq = [(0.0, 0.0), (60.0, 0.0), (60.0, 40.0), (0.0, 40.0)]
    p = make_pressure("uniform", sq, (30.0, 20.0))
    w = np.asarray(p.weights)
    assert np.ptp(w) < 1e-12
    # Three feet: the weights are the barycentric coordinates of the CoM.
    feet = point_pressure([(0.0, 0.0), (60.0, 0.0), (0.0, 40.0)], (15.0, 10.0))
    assert np.asarray(feet.weights) == pytest.approx([0.5, 0.25, 0.25])


def test_pressure_outside_the_support_is_rejected() -> None:
    with pytest.raises(InputError, match="pressure.com"):
        fit_weights([(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)], (1.0, 1.0))


def test_hub_pressure_lies_in_its_disc_inside_the_outline() -> None:
    outline = [(0.0, 0.0), (80.0, 0.0), (95.0, 40.0), (30.0, 70.0), (-10.0, 35.0)]
    com = np.array([40.0, 30.0])
    size = max(float(np.hypot(*(np.asarray(v) - com))) for v in outline)
    for seed in range(5):
        p = make_pressure("hub", outline, com, rng=np.random.default_rng(seed))
        pts, w = np.asarray(p.points), np.asarray(p.weights)
        # Every point within 0.1 L of the CoM (the disc), so the support's second moment
        # about the CoM is at most (0.1 L)^2: far below a uniform support's.
        assert np.hypot(*(pts - com).T).max() <= HUB_RADIUS * size + 1e-9
        assert w @ np.sum((pts - com) ** 2, axis=1) <= (HUB_RADIUS * size) ** 2
        assert np.all(point_in_polygon(pts, np.asarray(outline)))
    # A CoM in a notch of a non-convex outline: the disc grows until its points fit inside.
    notch = [(0.0, 0.0), (100.0, 0.0), (100.0, 60.0), (55.0, 60.0), (55.0, 10.0),
             (45.0, 10.0), (45.0, 60.0), (0.0, 60.0)]
    p = make_pressure("hub", notch, (50.0, 20.0), rng=np.random.default_rng(1))
    pts, w = np.asarray(p.points), np.asarray(p.weights)
    assert np.all(point_in_polygon(pts, np.asarray(notch)))
    assert np.abs(w @ pts - np.array([50.0, 20.0])).max() < 1e-9
