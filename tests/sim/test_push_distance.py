"""The plan's push distance from simulation (issue 4, item 4; the paper's §IV open problem).

The distance, fed back into the simulator from every drawn initial pose (the worst among
them included), leaves the part within 0.1° of the orientation a much longer push gives.
"""

from __future__ import annotations

import math
from dataclasses import replace

import pytest
from tests.conftest import EXAMPLES

from pushplan.io import load_part_spec, load_tool
from pushplan.planning import plan_push
from pushplan.sim.montecarlo import Uncertainty, sample_scenes
from pushplan.sim.plan_scene import scene_from_plan, simulated_push_distance
from pushplan.sim.quasistatic import simulate_pushes


@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_simulated_distance_settles_every_drawn_pose(mu):
    spec = load_part_spec(EXAMPLES / "parts" / "paper-alpha90-row5.yaml")
    tool = load_tool(EXAMPLES / "tools" / "paper-tool.yaml").tool
    plan = plan_push(spec.part, tool, (200.0, 100.0, math.radians(10)),
                     (2.0, 2.0, math.radians(5)), mu_contact=mu, target=0.0)
    trials = 16
    new, worst = simulated_push_distance(plan, spec.part, trials=trials, seed=3, workers=1,
                                         progress=False)
    # The stated margins: 10 % of the worst settle distance and a tenth of the part's
    # radius (the same as the capture sets' and the verification's distances).
    assert new.push_distance == pytest.approx(worst * 1.1 + 0.1 * spec.part.radius())
    assert new.push_distance_source == "monte-carlo"
    assert new.push_distance_bound == plan.push_distance
    assert new.push_distance < plan.push_distance  # tighter than the analytic bound
    # The tool's end moves along ψ with the distance; the predicted orientation stays.
    assert math.hypot(new.path_end[0] - new.path_start[0],
                      new.path_end[1] - new.path_start[1]) == pytest.approx(new.push_distance)
    assert new.final_pose.theta == plan.final_pose.theta
    base = scene_from_plan(new, spec.part)
    unc = Uncertainty(*plan.uncertainty)
    short = simulate_pushes(sample_scenes(base, unc, trials, 3, pressure="random"),
                            record=False)
    far = replace(base, push_distance=2 * new.push_distance + 50.0)
    long = simulate_pushes(sample_scenes(far, unc, trials, 3, pressure="random"), record=False)
    for a, b in zip(short, long, strict=True):
        assert a.success and b.success
        assert abs(math.degrees(a.final_pose.theta - b.final_pose.theta)) < 0.1
    if mu == 0.0:
        for a in short:
            assert abs(math.degrees(a.final_pose.theta - plan.final_pose.theta)) < 0.1
