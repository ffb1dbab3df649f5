"""``pushplan plan`` end to end."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pushplan.cli import main
from tests._independent import independent_com_height
from tests.conftest import DATA, EXAMPLES

PART = str(EXAMPLES / "parts" / "paper-alpha90-row5.yaml")
TOOL = str(EXAMPLES / "tools" / "paper-tool.yaml")
KEYS = {"corner_index", "alpha_deg", "gamma_deg", "push_direction_deg", "tool_start_mm",
        "push_distance_mm", "final_pose", "theta_f_deg", "margin", "status", "guarantee",
        "corners"}


def test_json_keys(capsys):
    assert main(["plan", "--analytic", "--no-verify",
                 PART, "--tool", TOOL, "--pose", "100,50,10", "--uncertainty", "2,2,5",
                 "--target-deg", "0", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert KEYS <= set(data)
    assert data["status"] in ("ok", "no-plan") and data["guarantee"] in ("guaranteed",
                                                                         "may-fail")
    assert set(data["final_pose"]) == {"x_mm", "y_mm", "theta_deg"}
    assert data["final_pose"]["theta_deg"] == pytest.approx(0.0, abs=1e-9)
    assert len(data["tool_start_mm"]) == 2 and data["corners"][0]["corner_index"] == 0


def test_table_and_plots(tmp_path, capsys):
    out = tmp_path / "plots"
    assert main(["plan", "--analytic", "--no-verify",
                 PART, "--tool", TOOL, "--pose", "0,0,0", "--uncertainty", "1,1,3",
                 "--plot", str(out)]) == 0
    assert "push direction" in capsys.readouterr().out
    names = sorted(p.name for p in out.iterdir())
    assert names == ["fig4-capture-region.png", "fig8-stage3.png", "push-world.png"]
    assert all((out / n).read_bytes()[:4] == b"\x89PNG" for n in names)
    # What the Fig. 8 the plan draws shows: panel (b)'s ᴳT_y(ϑ) is the independent geometric
    # model's for the plan's corner and fingers, with its minimum at the plan's ϑ_f.
    from pushplan.io import load_part_spec, load_tool
    from pushplan.planning import plan_push
    from pushplan.plotting import plan_figures

    spec, tool = load_part_spec(PART), load_tool(TOOL)
    plan = plan_push(spec.part, tool.tool, (0.0, 0.0, 0.0), (1.0, 1.0, math.radians(3)),
                     mu_contact=tool.mu_contact or 0.0)
    line = plan_figures(plan, spec.part, tool.tool)["fig8-stage3"].axes[1].lines[0]
    th = np.radians(np.asarray(line.get_xdata(), dtype=float))
    pc = spec.part.corner(plan.corner_index)
    ref = independent_com_height(th, pc.alpha, np.asarray(pc.corner.com),
                                 np.asarray(plan.finger_n), np.asarray(plan.finger_m))
    np.testing.assert_allclose(np.asarray(line.get_ydata(), dtype=float), ref, atol=1e-9)
    assert th[int(np.argmin(ref))] == pytest.approx(plan.theta_f, abs=np.ptp(th) / 100)
    # Refuses to overwrite without --force.
    assert main(["plan", "--analytic", "--no-verify",
                 PART, "--tool", TOOL, "--pose", "0,0,0", "--uncertainty", "1,1,3",
                 "--plot", str(out)]) == 2
    assert "--force" in capsys.readouterr().err


@pytest.mark.parametrize("bad", sorted((DATA / "bad").iterdir()), ids=lambda p: p.name)
def test_bad_files_exit_2_without_traceback(bad):
    args = ["plan", PART, "--tool", str(bad)] if "tool" in bad.name else \
        ["plan", str(bad), "--tool", TOOL]
    exe = str(Path(sys.executable).parent / "pushplan")
    proc = subprocess.run([exe, *args, "--pose", "0,0,0",
                           "--uncertainty", "1,1,1"], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and str(bad) in lines[0]


@pytest.mark.parametrize("args, field", [
    (["--pose", "0,0"], "--pose"),
    (["--uncertainty", "1,-1,2"], "--uncertainty"),
    (["--mu-contact", "-0.1"], "--mu-contact"),
    (["--corner", "x"], "--corner"),
    (["--corner", "9"], "--corner"),
])
def test_bad_options(args, field, capsys):
    base = {"--pose": "0,0,0", "--uncertainty": "1,1,1"}
    opts = dict(zip(args[::2], args[1::2], strict=True))
    argv = ["plan", "--analytic", "--no-verify", PART, "--tool", TOOL]
    for k, v in {**base, **opts}.items():
        argv += [f"{k}={v}"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert field in err and len(err.strip().splitlines()) == 1
