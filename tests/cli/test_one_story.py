"""One story in every output: ``plan``, ``simulate``, ``validate`` and ``report`` agree.

For every example part (the paper's tool for the paper's parts, the round fingers for the
others; μ_c from the tool files: 0.3 and 0.2), the four commands plan the same push. They
must give the same status and exit status (0 ok, 1 no-plan), the same predicted final
orientation with the same interval (eq. 17's rest interval with finger friction), and the
report's headline must say it in the same words. The interval is checked against physics
as well: where the plan is ``ok``, every push of the own simulator ends inside it (0.5° of
slack: the simulator's settle tolerance and its contact solve).
"""

from __future__ import annotations

import html
import json
import math
import re

import pytest

from pushplan.cli import main
from tests.conftest import EXAMPLES

PARTS = sorted((EXAMPLES / "parts").glob("*.yaml"))
#: Every example part at one pose, and Table I row 1 where the paper's method has no plan
#: (its stage-2 region is empty), so that a no-plan is told the same way too.
CASES = [(p, "200,100,10", "1,1,2", []) for p in PARTS] + [
    (EXAMPLES / "parts" / "paper-alpha60-row1.yaml", "0,0,0", "3,3,8",
     ["--target-deg", "10", "--mu-contact", "0"])]


def _tool(part):
    name = "paper-tool.yaml" if part.name.startswith("paper-") else "round-fingers.json"
    return EXAMPLES / "tools" / name


def _run(capsys, argv):
    code = main(argv)
    return code, capsys.readouterr().out


def _describe(fo):
    """The headline's wording, written out from the JSON numbers."""
    lo, hi = fo["interval_deg"]
    theta = fo["predicted_deg"]
    if abs(hi - lo) < 0.05:
        return f"{theta:.1f} deg"
    return f"between {lo:.1f} and {hi:.1f} deg ({fo['basis']}; {theta:.1f} deg frictionless)"


@pytest.mark.slow
@pytest.mark.mujoco
@pytest.mark.parametrize("part, pose, unc, extra", CASES,
                         ids=[c[0].stem + ("-no-plan" if c[3] else "") for c in CASES])
def test_every_output_tells_the_same_story(tmp_path, capsys, part, pose, unc, extra):
    base = [str(part), "--tool", str(_tool(part)), "--pose", pose, "--uncertainty", unc,
            *extra, "--analytic", "--no-verify"]
    code, out = _run(capsys, ["plan", *base, "--json"])
    plan = json.loads(out)
    assert code == (0 if plan["status"] == "ok" else 1)
    fo = plan["final_orientation"]
    assert fo["interval_deg"][0] <= fo["predicted_deg"] <= fo["interval_deg"][1]
    assert (fo["basis"] == "frictionless") == (plan["mu_contact"] == 0)
    code_s, out = _run(capsys, ["simulate", *base, "--trials", "4", "--json"])
    sim = json.loads(out)
    code_v, out = _run(capsys, ["validate", *base, "--trials", "1", "--json"])
    val = json.loads(out)
    for d, c in ((sim, code_s), (val, code_v)):
        assert c == code and d["plan_status"] == plan["status"]
        assert d["final_orientation"] == fo
    report = tmp_path / "r.html"
    code_r, _ = _run(capsys, ["report", *base, "--trials", "2", "--mujoco-trials", "0",
                              "-o", str(report)])
    assert code_r == code
    page = html.unescape(report.read_text())
    assert f"plan: {plan['status']}</span>" in page
    lead = re.findall(r'<p class="lead">(.*?)</p>', page)
    assert lead and _describe(fo) in lead[0]
    # The headline's simulation line counts the report's own pushes.
    assert "2 pushes" in lead[1] and "support pressure random" in lead[1]
    if plan["status"] == "ok" and sim["success_rate"] == 1.0:
        lo, hi = fo["interval_deg"]
        t = sim["theta_final_deg"]
        assert lo - 0.5 <= t["min"] and t["max"] <= hi + 0.5, (t, fo)
    assert math.isfinite(fo["predicted_deg"]) or plan["status"] != "ok"
    if extra:
        assert plan["status"] == "no-plan" and code == 1 and "No plan" in lead[0]
