"""The core commands: analyze, tool-rotation, reproduce table1; bad input exits 2."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from pushplan.cli import main
from pushplan.reference import TABLE_I
from tests._independent import brute_force_minimum, independent_com_height
from tests.conftest import EXAMPLES

ROW5 = ["--alpha-deg", "90", "--com", "39.6,30.2", "--finger-n=-28.5,-2.5",
        "--finger-m=29.4,-2.5"]


def run_json(capsys, argv):
    assert main(argv + ["--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_analyze_json_keys_and_values(capsys):
    data = run_json(capsys, ["analyze", *ROW5, "--gamma-deg", "14.8", "--target-deg", "10"])
    for key in ("status", "theta_f_deg", "domain_deg", "d", "gamma_deg", "push_direction_deg",
                "vertex_mm", "com_mm"):
        assert key in data
    assert data["status"] == "stable"
    g = math.radians(14.8)
    rot = np.array([[math.cos(g), -math.sin(g)], [math.sin(g), math.cos(g)]])
    n, m = rot @ np.array([-28.5, -2.5]), rot @ np.array([29.4, -2.5])
    lo, hi = (math.radians(x) for x in data["domain_deg"])
    # eq. (14) with β = atan((M_y − N_y)/(M_x − N_x)) = γ for level fingers.
    assert lo == pytest.approx(g, abs=1e-12)
    assert hi == pytest.approx(math.pi / 2)
    x, fx = brute_force_minimum(math.pi / 2, np.array([39.6, 30.2]), n, m, lo, hi)
    assert math.radians(data["theta_f_deg"]) == pytest.approx(x, abs=1e-6)
    assert data["com_mm"][1] == pytest.approx(fx, abs=1e-6)
    # §III: ψ = ω − ϑ_f + π/2
    assert data["push_direction_deg"] == pytest.approx(10 - data["theta_f_deg"] + 90)
    # The vertex lies on both facet lines through the fingers.
    th = x
    c = np.array(data["vertex_mm"])
    um = np.array([math.cos(th), math.sin(th)])
    assert abs(um[0] * (m - c)[1] - um[1] * (m - c)[0]) < 1e-6


def test_analyze_table_is_readable(capsys):
    assert main(["analyze", *ROW5]) == 0
    out = capsys.readouterr().out
    assert "stable" in out and "final orientation" in out and "deg" in out


def test_tool_rotation_json(capsys):
    data = run_json(capsys, ["tool-rotation", *ROW5])
    # Table I, row 5: γ = 14.8°.
    assert abs(data["gamma_deg"] - 14.8) < 1.2
    assert data["d"] < 1e-9
    assert math.isfinite(data["theta_f_deg"])


def test_reproduce_table1_json(capsys):
    data = run_json(capsys, ["reproduce", "table1"])
    rows = data["rows"]
    assert len(rows) == 9
    for row, ref in zip(rows, TABLE_I, strict=True):
        assert row["alpha_deg"] == ref.alpha_deg
        assert row["com_mm"] == [ref.eta_mm, ref.xi_mm]
        assert row["gamma_paper_deg"] == ref.gamma_deg
        for key in ("gamma_deg", "theta_f_deg"):
            assert key in row
        if ref.alpha_deg < 120:
            assert abs(row["gamma_deg"] - ref.gamma_deg) <= 1.2


def test_output_file_is_not_overwritten_without_force(tmp_path, capsys):
    out = tmp_path / "t.json"
    out.write_text("mine")
    assert main(["reproduce", "table1", "--json", "-o", str(out)]) == 2
    assert out.read_text() == "mine"
    assert "--force" in capsys.readouterr().err
    assert main(["reproduce", "table1", "--json", "-o", str(out), "--force"]) == 0
    assert json.loads(out.read_text())["rows"]


def test_analyze_plot_writes_png(tmp_path):
    png = tmp_path / "fig8.png"
    assert main(["analyze", *ROW5, "--plot", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_analyze_plot_of_a_failure_draws_fig_9(tmp_path, capsys):
    png = tmp_path / "fig9.png"
    argv = ["analyze", "--alpha-deg", "90", "--com", "120,5", "--finger-n=-10,0",
            "--finger-m=10,0", "--plot", str(png), "--json"]
    data = run_json(capsys, argv[:-1])
    assert data["status"] == "no-minimum" and data["falls_at"] == "low"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The drawing's ᴳT_y(ϑ) (panel b) is the independent geometric model's, and rises over
    # the whole domain: Fig. 9's failure, the part falls out at ϑ_l.
    from pushplan import Corner, Tool, analyze_stage3
    from pushplan.plotting import plot_stage3

    r = analyze_stage3(Corner(math.pi / 2, (120.0, 5.0)), Tool((-10.0, 0.0), (10.0, 0.0)))
    line = plot_stage3(r).axes[1].lines[0]
    th = np.radians(np.asarray(line.get_xdata(), dtype=float))
    y = np.asarray(line.get_ydata(), dtype=float)
    ref = independent_com_height(th, math.pi / 2, np.array([120.0, 5.0]),
                                 np.array([-10.0, 0.0]), np.array([10.0, 0.0]))
    np.testing.assert_allclose(y, ref, atol=1e-9)
    assert np.all(np.diff(y) > 0) and th[0] == pytest.approx(0.0, abs=1e-12)


BAD = [
    (["--alpha-deg", "0"], "--alpha-deg", "strictly between 0 and 180"),
    (["--alpha-deg", "180"], "--alpha-deg", "strictly between 0 and 180"),
    (["--alpha-deg", "-30"], "--alpha-deg", "strictly between 0 and 180"),
    (["--alpha-deg", "nan"], "--alpha-deg", "finite"),
    (["--alpha-deg", "ninety"], "--alpha-deg", "a number"),
    (["--com", "nan,3"], "--com", "finite"),
    (["--com=-5,3"], "--com", "inside the corner's wedge"),
    (["--com", "5,-3"], "--com", "inside the corner's wedge"),
    (["--com", "5"], "--com", "2 comma-separated numbers"),
    (["--finger-m=-28.5,-2.5"], "--finger-m", "different from N"),
    (["--finger-n=1,2,3"], "--finger-n", "2 comma-separated numbers"),
    (["--finger-m=inf,0"], "--finger-m", "finite"),
]


@pytest.mark.parametrize("change,field,expected", BAD, ids=[b[1] + ":" + b[0][-1] for b in BAD])
def test_bad_input_one_line_exit_2(capsys, change, field, expected):
    argv = list(ROW5)
    for item in change:
        key = item.split("=")[0]
        if key in argv:
            i = argv.index(key)
            del argv[i:i + 2]
        argv = [a for a in argv if not a.startswith(key + "=")]
    argv = ["analyze", *argv, *change]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert field in err and expected in err
    assert "Traceback" not in err


def test_bad_gamma_and_missing_option(capsys):
    assert main(["analyze", *ROW5, "--gamma-deg", "x"]) == 2
    assert "--gamma-deg" in capsys.readouterr().err
    assert main(["analyze", "--alpha-deg", "90"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "required" in err


def test_console_script_exit_status_and_no_traceback():
    proc = subprocess.run([sys.executable, "-m", "pushplan", "analyze", "--alpha-deg", "200",
                           "--com", "1,1", "--finger-n=-1,0", "--finger-m=1,0"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert "--alpha-deg" in proc.stderr


def test_help_imports_neither_matplotlib_nor_mujoco():
    # Issue 6, item 3: start-up stays light (nor numba: only a simulation imports it).
    code = ("import sys; from pushplan.cli import main\n"
            "assert main(['--help']) == 0\n"
            "main(['analyze', '--alpha-deg', '90', '--com', '39.6,30.2', '--finger-n=-28.5,-2.5',"
            " '--finger-m=29.4,-2.5'])\n"
            "assert 'matplotlib' not in sys.modules, 'matplotlib'\n"
            "assert 'mujoco' not in sys.modules, 'mujoco'\n"
            "assert 'numba' not in sys.modules, 'numba'\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_plan_of_a_valid_part_file_imports_neither_pydantic_nor_scipy(tmp_path):
    # Issue 6: a whole `pushplan plan` within 0.2 s leaves no room for pydantic's set-up
    # (about 0.14 s; the fast path of pushplan.io accepts valid files) nor for scipy.
    code = ("import sys; from pushplan.cli import main\n"
            "assert main(['plan', '--analytic', '--no-verify',"
            f" {str(EXAMPLES / 'parts' / 'paper-alpha90-row5.yaml')!r},"
            f" '--tool', {str(EXAMPLES / 'tools' / 'paper-tool.yaml')!r},"
            " '--pose', '100,50,10', '--uncertainty', '2,2,5', '--json']) == 0\n"
            "bad = [m for m in ('pydantic', 'scipy', 'matplotlib', 'mujoco', 'ezdxf', 'trimesh',"
            " 'svgelements', 'shapely', 'numba') if m in sys.modules]\n"
            "assert not bad, bad\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr


def test_the_command_table_names_every_subcommand():
    # main() registers only the module of the command given (start-up time); the table it
    # uses must name each subcommand the modules register, with the module that does.
    import argparse

    from pushplan.cli import COMMANDS, build_parser

    def choices(parser: argparse.ArgumentParser) -> set[str]:
        sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        return set(sub.choices)

    assert choices(build_parser()) == set(COMMANDS)
    for command, module in COMMANDS.items():
        assert command in choices(build_parser(command)), (command, module)


def test_the_package_names_load_on_first_use():
    # Issue 6: the console script's start-up settings (pushplan.cli.entry) take effect
    # before numpy and the mechanics load, which needs an `import pushplan.cli` without
    # them; every name of __all__ is one the package can load.
    import pushplan

    assert set(pushplan.__all__) == set(pushplan._EXPORTS) | {"__version__"}
    for name in pushplan.__all__:
        assert getattr(pushplan, name) is not None
    code = ("import sys; from pushplan.cli import entry\n"
            "assert 'numpy' not in sys.modules, 'numpy'\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
