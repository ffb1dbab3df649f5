"""``pushplan simulate`` and ``pushplan validate``: the plan's prediction against the engines."""

from __future__ import annotations

import json

import pytest

from pushplan.cli import main
from tests.conftest import EXAMPLES

BASE = ["--analytic", "--no-verify", str(EXAMPLES / "parts" / "paper-alpha90-row5.yaml"),
        "--tool",
        str(EXAMPLES / "tools" / "paper-tool.yaml"), "--pose", "200,100,10",
        "--uncertainty", "2,2,5", "--target-deg", "0", "--mu-contact", "0"]


def test_simulate_frictionless_lands_on_the_prediction(capsys):
    # Frictionless fingers: every push ends at the analytic orientation (§II-A), so the
    # world orientation equals the plan's final_pose.theta_deg (here ω = 0).
    assert main(["simulate", *BASE, "--trials", "24", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("trials", "success_rate", "theta_final_deg", "push_distance_mm",
                "entropy_bits"):
        assert key in d
    assert d["trials"] == 24
    assert d["success_rate"] == 1.0
    t = d["theta_final_deg"]
    assert abs(t["min"] - d["predicted_theta_deg"]) < 0.2
    assert abs(t["max"] - d["predicted_theta_deg"]) < 0.2
    assert d["push_distance_mm"]["median"] <= d["push_distance_mm"]["max"]
    assert d["entropy_bits"] > 5


@pytest.mark.mujoco
def test_validate_engines_agree_with_the_prediction(capsys):
    assert main(["validate", *BASE, "--trials", "3", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    pred = d["predicted_theta_deg"]
    for engine, tol in (("quasistatic", 0.2), ("mujoco", 1.0)):
        e = d[engine]
        assert e["success_rate"] == 1.0
        assert abs(e["theta_final_deg"]["mean"] - pred) < tol
        assert abs(e["theta_final_deg"]["max"] - e["theta_final_deg"]["min"]) < 2 * tol


@pytest.mark.parametrize("argv,fragment", [
    (["--trials", "0"], "--trials: expected an integer from 1"),
    (["--trials", "x"], "--trials: expected an integer"),
    (["--seed", "-1"], "--seed: expected an integer from 0"),
])
def test_bad_counts(capsys, argv, fragment):
    assert main(["simulate", *BASE, *argv]) == 2
    err = capsys.readouterr().err
    assert fragment in err and err.count("\n") == 1


def test_analyze_and_plan_report_the_rest_interval(capsys):
    # Eq. 17: the interval brackets ϑ_f, widens with μ_c, and collapses to ϑ_f at μ_c = 0.
    row5 = ["analyze", "--alpha-deg", "90", "--com", "39.6,30.2", "--finger-n=-28.5,-2.5",
            "--finger-m=29.4,-2.5", "--gamma-deg", "14.8", "--json"]
    widths = []
    for mu in ("0", "0.1", "0.3"):
        assert main([*row5, "--mu-contact", mu]) == 0
        d = json.loads(capsys.readouterr().out)
        lo, hi = d["friction_interval_deg"]
        assert lo <= d["theta_f_deg"] <= hi
        widths.append(hi - lo)
    assert widths[0] == 0.0 < widths[1] < widths[2]
    plan = BASE[:-1] + ["0.3"]
    assert main(["plan", *plan, "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    lo, hi = d["friction_interval_deg"]
    assert lo < d["theta_f_deg"] < hi
