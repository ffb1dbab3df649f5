# ruff: noqa: E501  (the catalogue is a table: one case per line)
"""The catalogue of bad inputs: every one gives one line, exit status 2, no traceback and
writes nothing.

Each row of ``CASES`` is one bad input: the command line (with placeholders for the files
it needs), the exact fragment its one-line message must contain (the field or option and
what was expected), and the content of the file it reads, if any. Adding a case is one line;
adding a command is a new argument tuple like ``PLAN`` below. Plan files have no command that reads them yet: their rows run
:func:`pushplan.plan_io.load_plan` (``args[0] == "load_plan"``) until ``validate PLAN`` exists.

Placeholders, filled per test in a fresh folder: ``{part}``, ``{tool}`` the example part and
tool; ``{file}`` the row's own file; ``{dir}`` the folder; ``{out}`` ``{dir}/out.json``;
``{missing}`` a path in a folder that does not exist. ``existing`` names files made (with
the content ``precious``) before the run; they must stay as they were.

Already covered elsewhere (not repeated here): ``tests/cli/test_core_commands.py`` (12 bad
options of ``analyze``), ``tests/test_io.py`` with ``tests/data/bad`` (17 bad part and tool
files) and ``tests/test_cli_plan.py`` (5 bad options of ``plan``).
"""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import pytest

from pushplan.cli import main
from pushplan.errors import FileFormatError
from pushplan.io import MAX_FILE_BYTES, MAX_VERTICES
from pushplan.plan_io import load_plan
from tests.conftest import EXAMPLES

PART = str(EXAMPLES / "parts" / "paper-alpha90-row5.yaml")
TOOL = str(EXAMPLES / "tools" / "paper-tool.yaml")
ROUND = str(EXAMPLES / "tools" / "round-fingers.json")  # 4 mm fingers, 60 mm apart

ANALYZE = ("analyze", "--alpha-deg", "90", "--com", "39.6,30.2", "--finger-n=-28.5,-2.5",
           "--finger-m=29.4,-2.5")
ROTATION = ("tool-rotation", *ANALYZE[1:])
# argparse keeps the last of a repeated option: a row overrides one by appending it.
PLAN = ("plan", "{part}", "--tool", "{tool}", "--pose", "0,0,0", "--uncertainty", "1,1,3",
        "--analytic", "--no-verify")
PLAN_PART = ("plan", "{file}", *PLAN[2:])
REPORT = ("report", *PLAN[1:], "-o", "{dir}/report.html", "--mujoco-trials", "0")
SIMULATE = ("simulate", *PLAN[1:])
VALIDATE = ("validate", *PLAN[1:])
FIGURES = ("figures", "--out", "{dir}/figs")
PLAN_TOOL = (*PLAN, "--tool", "{file}")
LOAD_PLAN = ("load_plan", "{file}")

SQUARE = "name: plate\noutline_mm: [[0, 0], [50, 0], [50, 40], [0, 40]]\n"
BODY = SQUARE + "mass:\n  body: {mass_g: 20}\n"


def _polygon(n: int) -> str:
    import math

    pts = ", ".join(f"[{50 * math.cos(2 * math.pi * k / n):.4f}, "
                    f"{50 * math.sin(2 * math.pi * k / n):.4f}]" for k in range(n))
    return f"name: fine\noutline_mm: [{pts}]\ncom_mm: [0, 0]\n"


@lru_cache(maxsize=1)
def _plan_document() -> str:
    from pushplan.io import load_part
    from pushplan.planning import plan_push, plan_to_json
    from pushplan.tool import Tool

    part = load_part(PART)
    plan = plan_push(part, Tool((-28.5, -2.5), (29.4, -2.5)), (10, 20, 0.2), (2, 2, 0.1),
                     mu_contact=0.3, target=0.0)
    return json.dumps(plan_to_json(plan))


def plan_file(change: Callable[[dict[str, Any]], Any]) -> Callable[[], str]:
    """A plan file: a valid plan's JSON with ``change`` applied to the parsed document."""
    def make() -> str:
        data = json.loads(_plan_document())
        change(data)
        return json.dumps(data)
    return make


def _drop(key: str) -> Callable[[dict[str, Any]], Any]:
    return lambda d: d["plan"].pop(key)


def _set(**kw: Any) -> Callable[[dict[str, Any]], Any]:
    return lambda d: d["plan"].update(copy.deepcopy(kw))


@dataclass(frozen=True)
class Case:
    """One bad input. ``file`` is text, bytes, or a function giving the text."""

    id: str
    args: tuple[str, ...]
    fragment: str
    file: str | bytes | Callable[[], str] | None = None
    suffix: str = ".yaml"
    existing: tuple[str, ...] = ()


C = Case
CASES: list[Case] = [
    # ---- analyze / tool-rotation / reproduce / the parser
    C("analyze-gamma-inf", (*ANALYZE, "--gamma-deg", "inf"), "--gamma-deg: expected a finite number"),
    C("analyze-target-inf", (*ANALYZE, "--target-deg", "inf"), "--target-deg: expected a finite number"),
    C("analyze-target-text", (*ANALYZE, "--target-deg", "north"), "--target-deg: expected a number, got 'north'"),
    C("analyze-method", (*ANALYZE, "--method", "newton"), "argument --method: invalid choice: 'newton'"),
    C("analyze-com-on-m-facet", (*ANALYZE, "--com", "40,0"), "--com: expected a centre of mass strictly inside the corner's wedge"),
    C("analyze-com-on-n-facet", (*ANALYZE, "--com", "0,40"), "--com: expected a centre of mass strictly inside the corner's wedge"),
    C("analyze-com-at-vertex", (*ANALYZE, "--com", "0,0"), "--com: expected a centre of mass strictly inside the corner's wedge"),
    C("analyze-com-huge", (*ANALYZE, "--com", "1e200,1e200"), "--com: expected coordinates of magnitude at most 1e+100"),
    C("analyze-alpha-overflow", (*ANALYZE, "--alpha-deg", "1e400"), "--alpha-deg: expected a finite number"),
    C("analyze-alpha-empty", (*ANALYZE, "--alpha-deg", ""), "--alpha-deg: expected a number, got ''"),
    C("analyze-finger-text", (*ANALYZE, "--finger-n=a,b"), "--finger-n: expected 2 comma-separated numbers x,y"),
    C("analyze-fingers-swapped", (*ANALYZE, "--finger-n=29.4,-2.5", "--finger-m=-28.5,-2.5"), "--finger-m: expected the right finger M to the right of N"),
    C("analyze-output-missing-folder", (*ANALYZE, "-o", "{missing}"), "--output: expected a path in an existing folder"),
    C("analyze-output-is-folder", (*ANALYZE, "-o", "{dir}"), "--output: expected a file path, not a folder"),
    C("analyze-output-exists", (*ANALYZE, "--json", "-o", "{out}"), "--output: {out}: output file exists already; pass --force", existing=("out.json",)),
    C("analyze-plot-missing-folder", (*ANALYZE, "--plot", "{missing}"), "--plot: expected a path in an existing folder"),
    C("analyze-plot-format", (*ANALYZE, "-o", "{out}", "--plot", "{dir}/fig.xyz"), "--plot: expected a figure file ending in .avif, .eps"),
    C("analyze-plot-exists", (*ANALYZE, "-o", "{out}", "--plot", "{dir}/fig.png"), "--plot: {dir}/fig.png: output file exists already", existing=("fig.png",)),
    C("rotation-min-domain-90", (*ROTATION, "--min-domain-deg", "90"), "--min-domain-deg: expected an angle in [0, 90) degrees"),
    C("rotation-min-domain-negative", (*ROTATION, "--min-domain-deg=-1"), "--min-domain-deg: expected an angle in [0, 90) degrees"),
    C("rotation-min-domain-nan", (*ROTATION, "--min-domain-deg", "nan"), "--min-domain-deg: expected a finite number"),
    C("rotation-output-exists", (*ROTATION, "-o", "{out}"), "--output: {out}: output file exists already", existing=("out.json",)),
    C("reproduce-unknown", ("reproduce", "table2"), "argument what: invalid choice: 'table2'"),
    C("reproduce-output-missing-folder", ("reproduce", "table1", "-o", "{missing}"), "--output: expected a path in an existing folder"),
    C("no-command", (), "the following arguments are required: COMMAND"),
    C("analyze-negative-pair-needs-equals", (*ANALYZE, "--finger-n", "-28.5,-2.5"), "argument --finger-n: expected one argument; write --finger-n=-28.5,-2.5 for a value that starts with '-'"),
    C("rotation-negative-number-is-a-value", (*ROTATION, "--min-domain-deg", "-1"), "--min-domain-deg: expected an angle in [0, 90) degrees"),
    C("option-before-option-no-hint", (*PLAN, "--tool", "--json"), "argument --tool: expected one argument"),
    C("unknown-option", (*ANALYZE, "--bogus"), "unrecognized arguments: --bogus"),
    # ---- plan: options and outputs
    C("plan-pose-two-numbers", (*PLAN, "--pose", "1,2"), "--pose: expected 3 comma-separated numbers x,y,theta_deg"),
    C("plan-pose-text", (*PLAN, "--pose", "a,b,c"), "--pose: expected 3 comma-separated numbers x,y,theta_deg"),
    C("plan-pose-nan", (*PLAN, "--pose", "1,2,nan"), "--pose: expected 3 finite numbers x,y,theta_deg"),
    C("plan-uncertainty-needs-equals", (*PLAN, "--uncertainty", "-3,3,10"), "argument --uncertainty: expected one argument; write --uncertainty=-3,3,10 for a value that starts with '-'"),
    C("plan-pose-needs-equals", (*PLAN, "--pose", "-10,5,0"), "argument --pose: expected one argument; write --pose=-10,5,0 for a value that starts with '-'"),
    C("plan-uncertainty-negative-angle", (*PLAN, "--uncertainty", "1,1,-3"), "--uncertainty: expected three half-widths >= 0"),
    C("plan-uncertainty-90", (*PLAN, "--uncertainty", "1,1,90"), "--uncertainty: expected an orientation uncertainty below 90 degrees"),
    C("plan-uncertainty-inf", (*PLAN, "--uncertainty", "1,inf,3"), "--uncertainty: expected 3 finite numbers ex,ey,etheta_deg"),
    C("plan-uncertainty-two-numbers", (*PLAN, "--uncertainty", "1,1"), "--uncertainty: expected 3 comma-separated numbers ex,ey,etheta_deg"),
    C("plan-mu-nan", (*PLAN, "--mu-contact", "nan"), "--mu-contact: expected a finite number"),
    C("plan-mu-negative", (*PLAN, "--mu-contact=-1e-9"), "--mu-contact: expected a friction coefficient from 0 to 10"),
    C("plan-mu-absurd", (*PLAN, "--mu-contact", "30"), "--mu-contact: expected a friction coefficient from 0 to 10, got 30.0"),
    C("plan-target-inf", (*PLAN, "--target-deg", "inf"), "--target-deg: expected a finite number"),
    C("plan-target-text", (*PLAN, "--target-deg", "up"), "--target-deg: expected a number, got 'up'"),
    C("plan-corner-float", (*PLAN, "--corner", "1.5"), "--corner: expected a vertex index (an integer)"),
    C("plan-corner-negative", (*PLAN, "--corner=-1"), "--corner: expected a vertex index of the outline (0 to 3"),
    C("plan-part-missing", ("plan", "{missing}", *PLAN[2:]), "{missing}: expected an existing file"),
    C("plan-part-is-folder", ("plan", "{dir}", *PLAN[2:]), "{dir}: expected a file, not a folder"),
    C("plan-tool-is-a-part", (*PLAN, "--tool", "{part}"), "outline_mm: expected a known key (name, finger_n_mm, finger_m_mm"),
    C("plan-output-needs-equals", (*PLAN, "-o", "-2.json"), "argument -o/--output: expected one argument; write --output=-2.json for a value that starts with '-'"),
    C("plan-output-missing-folder", (*PLAN, "-o", "{missing}"), "--output: expected a path in an existing folder"),
    C("plan-output-exists", (*PLAN, "--json", "-o", "{out}"), "--output: {out}: output file exists already", existing=("out.json",)),
    C("plan-plot-is-a-file", (*PLAN, "--plot", "{out}", "--force"), "--plot: expected a folder, got '", existing=("out.json",)),
    C("plan-plot-in-missing-folder", (*PLAN, "--plot", "{dir}/a/b"), "--plot: expected a folder in an existing folder"),
    C("plan-plot-exists-output-new", (*PLAN, "-o", "{out}", "--plot", "{dir}/plots"), "--plot: {dir}/plots/fig4-capture-region.png: output file exists already", existing=("plots/fig4-capture-region.png",)),
    C("path-suffix", (*PLAN, "--path", "{dir}/path.txt"), "--path: expected a file name ending in .json or .csv"),
    C("path-missing-folder", (*PLAN, "--path", "{missing}.json"), "--path: expected a path in an existing folder"),
    C("path-exists", (*PLAN, "--path", "{out}"), "--path: {out}: output file exists already", existing=("out.json",)),
    C("path-speed-zero", (*PLAN, "--path", "{out}", "--speed-mm-s", "0"), "--speed-mm-s: expected a speed > 0"),
    C("path-clearance-negative", (*PLAN, "--path", "{out}", "--clearance-mm=-1"), "--clearance-mm: expected a clearance > 0"),
    C("path-wiggle-without-path", (*PLAN, "--wiggle-amplitude-mm", "1"), "--wiggle-amplitude-mm: expected --path FILE as well"),
    C("path-wiggle-frequency-negative", (*PLAN, "--path", "{out}", "--wiggle-amplitude-mm", "1", "--wiggle-frequency-hz=-2"), "--wiggle-frequency-hz: expected a frequency > 0"),
    C("path-wiggle-inf", (*PLAN, "--path", "{out}", "--wiggle-amplitude-mm", "inf", "--wiggle-frequency-hz", "2"), "--wiggle-amplitude-mm: expected a finite number"),
    C("path-workspace-below-transit", (*PLAN, "--path", "{out}", "--workspace-mm=-1000,1000,-1000,1000,0,5"), "--workspace-mm: expected a box that holds the transit-start finger (z = 45)"),
    C("path-workspace-order", (*PLAN, "--path", "{out}", "--workspace-mm=0,1,0,1,5,1"), "--workspace-mm: expected x0 < x1, y0 < y1 and z0 < z1"),
    C("path-workspace-count", (*PLAN, "--path", "{out}", "--workspace-mm", "1,2,3"), "--workspace-mm: expected 6 comma-separated numbers x0,x1,y0,y1,z0,z1"),
    C("path-push-height-below-wiggle", (*PLAN, "--path", "{out}", "--push-height-mm", "0.5", "--wiggle-amplitude-mm", "1", "--wiggle-frequency-hz", "2"), "--push-height-mm: expected a height >= the wiggle's amplitude 1 (the fingers must not go below the support)"),
    C("path-transit-below-part", (*PLAN, "--path", "{out}", "--part-height-mm", "5", "--transit-height-mm", "6"), "--transit-height-mm: expected a height >= the part's height + the clearance (15)"),
    C("path-part-height-negative", (*PLAN, "--path", "{out}", "--part-height-mm=-1"), "--part-height-mm: expected a height >= 0 (above the support)"),
    C("path-approach-above-transit", (*PLAN, "--path", "{out}", "--approach-height-mm", "500"), "--approach-height-mm: expected a height between the push height 0 and the transit height 45"),
    # ---- simulate and validate
    C("simulate-trials-zero", (*SIMULATE, "--trials", "0"), "--trials: expected an integer from 1 to 1000000, got '0'"),
    C("simulate-trials-negative", (*SIMULATE, "--trials=-5"), "--trials: expected an integer from 1 to 1000000, got '-5'"),
    C("simulate-trials-nan", (*SIMULATE, "--trials", "nan"), "--trials: expected an integer, got 'nan'"),
    C("simulate-trials-huge", (*SIMULATE, "--trials", "1000001"), "--trials: expected an integer from 1 to 1000000, got '1000001'"),
    C("simulate-trials-exponent", (*SIMULATE, "--trials", "1e3"), "--trials: expected an integer, got '1e3'"),
    C("simulate-trials-fraction", (*SIMULATE, "--trials", "2.5"), "--trials: expected an integer, got '2.5'"),
    C("simulate-pressure-unknown", (*SIMULATE, "--pressure", "flat"), "argument --pressure: invalid choice: 'flat' (choose from 'uniform', 'com', 'random')"),
    C("simulate-pressure-points", (*SIMULATE, "--pressure", "points"), "argument --pressure: invalid choice: 'points'"),
    C("simulate-wiggle-value", (*SIMULATE, "--wiggle=2"), "argument --wiggle: ignored explicit argument '2'"),
    C("simulate-seed-negative", (*SIMULATE, "--seed=-1"), "--seed: expected an integer from 0 to 4294967295, got '-1'"),
    C("simulate-seed-huge", (*SIMULATE, "--seed", "4294967296"), "--seed: expected an integer from 0 to 4294967295, got '4294967296'"),
    C("simulate-seed-text", (*SIMULATE, "--seed", "lucky"), "--seed: expected an integer, got 'lucky'"),
    C("simulate-pose-needs-equals", (*SIMULATE, "--pose", "-1,0,0"), "argument --pose: expected one argument; write --pose=-1,0,0 for a value that starts with '-'"),
    C("validate-uncertainty-needs-equals", (*VALIDATE, "--uncertainty", "-1e-3,1,3"), "argument --uncertainty: expected one argument; write --uncertainty=-1e-3,1,3 for a value that starts with '-'"),
    C("simulate-output-missing-folder", (*SIMULATE, "-o", "{missing}"), "--output: expected a path in an existing folder"),
    C("simulate-output-exists", (*SIMULATE, "--json", "-o", "{out}"), "--output: {out}: output file exists already; pass --force", existing=("out.json",)),
    C("simulate-output-is-folder", (*SIMULATE, "-o", "{dir}"), "--output: expected a file path, not a folder"),
    C("validate-engine-unknown", (*VALIDATE, "--engine", "bullet"), "argument --engine: invalid choice: 'bullet' (choose from 'mujoco')"),
    C("validate-trials-zero", (*VALIDATE, "--trials", "0"), "--trials: expected an integer from 1 to 1000000, got '0'"),
    C("validate-trials-inf", (*VALIDATE, "--trials", "inf"), "--trials: expected an integer, got 'inf'"),
    C("validate-seed-fraction", (*VALIDATE, "--seed", "1.5"), "--seed: expected an integer, got '1.5'"),
    C("validate-no-pressure", (*VALIDATE, "--pressure", "uniform"), "unrecognized arguments: --pressure uniform"),
    C("validate-output-exists", (*VALIDATE, "-o", "{out}"), "--output: {out}: output file exists already; pass --force", existing=("out.json",)),
    C("validate-output-missing-folder", (*VALIDATE, "--json", "-o", "{missing}"), "--output: expected a path in an existing folder"),
    # ---- report and figures
    C("report-trials-negative", (*REPORT, "--trials=-1"), "--trials: expected an integer from 1 to 1000000, got '-1'"),
    C("report-trials-zero", (*REPORT, "--trials", "0"), "--trials: expected an integer from 1 to 1000000, got '0'"),
    C("report-trials-huge", (*REPORT, "--trials", "10000000"), "--trials: expected an integer from 1 to 1000000, got '10000000'"),
    C("report-trials-text", (*REPORT, "--trials", "many"), "--trials: expected an integer, got 'many'"),
    C("report-mujoco-trials-negative", (*REPORT, "--mujoco-trials=-3"), "--mujoco-trials: expected an integer from 0 to 1000000, got '-3'"),
    C("report-mujoco-trials-huge", (*REPORT, "--mujoco-trials", "1000001"), "--mujoco-trials: expected an integer from 0 to 1000000, got '1000001'"),
    C("report-mujoco-trials-nan", (*REPORT, "--mujoco-trials", "nan"), "--mujoco-trials: expected an integer, got 'nan'"),
    C("report-seed-negative", (*REPORT, "--seed=-2"), "--seed: expected an integer from 0 to 4294967295, got '-2'"),
    C("report-seed-huge", (*REPORT, "--seed", "99999999999"), "--seed: expected an integer from 0 to 4294967295, got '99999999999'"),
    C("report-negative-number-is-a-value", (*REPORT, "--mu-contact", "-0.1"), "--mu-contact: expected a friction coefficient from 0 to 10"),
    C("report-pose-needs-equals", (*REPORT, "--pose", "-5,-5,0"), "argument --pose: expected one argument; write --pose=-5,-5,0 for a value that starts with '-'"),
    C("report-output-is-folder", (*REPORT, "-o", "{dir}"), "--output: expected a file path, not a folder"),
    C("report-seed-text", (*REPORT, "--seed", "x"), "--seed: expected an integer, got 'x'"),
    C("report-output-missing-folder", (*REPORT, "-o", "{missing}.html"), "--output: expected a path in an existing folder"),
    C("report-output-exists", (*REPORT, "-o", "{dir}/r.html"), "--output: {dir}/r.html: output file exists already", existing=("r.html",)),
    C("report-mu-absurd", (*REPORT, "--mu-contact", "50"), "--mu-contact: expected a friction coefficient from 0 to 10"),
    C("report-bad-part", ("report", "{file}", *REPORT[2:]), "com_mm: expected a centre of mass strictly inside the outline", SQUARE + "com_mm: [60, 20]\n"),
    C("figures-out-is-a-file", ("figures", "--out", "{out}"), "--out: expected a folder", existing=("out.json",)),
    C("figures-examples-missing", (*FIGURES, "--examples", "{missing}"), "--examples: expected a folder with parts/ and tools/"),
    C("figures-out-missing-folder", ("figures", "--out", "{missing}"), "--out: expected a path in an existing folder"),
    C("figures-output-exists", FIGURES, "--out: {dir}/figs/fig04-capture-region.png: output file exists already; pass --force", existing=("figs/fig04-capture-region.png",)),
    C("figures-json-exists", FIGURES, "--out: {dir}/figs/fig13-simple-push.json: output file exists already; pass --force", existing=("figs/fig13-simple-push.json",)),
    C("figures-out-missing", ("figures",), "the following arguments are required: --out"),
    C("figures-force-value", (*FIGURES, "--force=yes"), "argument --force: ignored explicit argument 'yes'"),
    # ---- part files (through pushplan plan)
    C("part-nan-vertex", PLAN_PART, "outline_mm.1.1: expected a finite number", SQUARE.replace("[50, 0]", "[50, .nan]") + "com_mm: [25, 20]\n"),
    C("part-inf-vertex", PLAN_PART, "outline_mm.2.0: expected a finite number", SQUARE.replace("[50, 40]", "[.inf, 40]") + "com_mm: [25, 20]\n"),
    C("part-nan-com", PLAN_PART, "com_mm.0: expected a finite number", SQUARE + "com_mm: [.nan, 20]\n"),
    C("part-json-nan", PLAN_PART, "expected valid JSON, got 'NaN is not JSON'", '{"name": "p", "outline_mm": [[0, 0], [50, 0], [50, 40]], "com_mm": [NaN, 1]}', ".json"),
    C("part-empty-bytes", PLAN_PART, "{file}: expected a non-empty file", b""),
    C("part-empty-json", PLAN_PART, "{file}: expected a non-empty file", " \n\t\n", ".json"),
    C("part-huge", PLAN_PART, f"{{file}}: expected a file of at most {MAX_FILE_BYTES} bytes", "# padding\n" * (MAX_FILE_BYTES // 10 + 1)),
    C("part-non-utf8", PLAN_PART, "{file}: expected a UTF-8 text file, got 'binary data'", b"\xff\xfe\x00n\x00a\x00m\x00e"),
    C("part-latin1", PLAN_PART, "{file}: expected a UTF-8 text file", "name: pi\xe8ce\n".encode("latin-1")),
    C("part-nul-byte", PLAN_PART, "expected valid YAML, got 'unacceptable character #x0000", "name: a\x00b\n"),
    C("part-duplicate-key", PLAN_PART, "line 4: expected each key once (a duplicate key), got 'com_mm'", SQUARE + "com_mm: [25, 20]\ncom_mm: [1, 1]\n"),
    C("part-duplicate-key-json", PLAN_PART, "expected each key once (a duplicate key), got 'com_mm'", '{"name": "p", "com_mm": [1, 1], "com_mm": [2, 2]}', ".json"),
    C("part-duplicate-vertex", PLAN_PART, "outline_mm[2]: expected a vertex different from the previous one", "name: p\noutline_mm: [[0, 0], [50, 0], [50, 0], [50, 40], [0, 40]]\ncom_mm: [25, 20]\n"),
    C("part-closing-vertex", PLAN_PART, "outline_mm[4]: expected a vertex different from vertex 0 (the outline closes by itself: leave out the repeated first vertex), got [0.0, 0.0]", "name: p\noutline_mm: [[0, 0], [50, 0], [50, 40], [0, 40], [0, 0]]\ncom_mm: [25, 20]\n"),
    C("part-closing-vertex-json", PLAN_PART, "outline_mm[3]: expected a vertex different from vertex 0", '{"name": "t", "outline_mm": [[0, 0], [50, 0], [0, 40], [0, 0]], "com_mm": [10, 10]}', ".json"),
    C("part-in-metres", PLAN_PART, "part: expected a part in millimetres like the tool (the part is 0.05 mm across, the fingers 57.9 mm apart: metres? give millimetres), got '0.05 mm across'", "name: p\noutline_mm: [[0, 0], [0.05, 0], [0.05, 0.04], [0, 0.04]]\ncom_mm: [0.025, 0.02]\n"),
    C("part-in-metres-round-fingers", (*PLAN_PART, "--tool", ROUND), "part: expected a part in millimetres like the tool (the part is 0.05 mm across, the fingers 60 mm apart: metres? give millimetres)", "name: p\noutline_mm: [[0, 0], [0.05, 0], [0.05, 0.04], [0, 0.04]]\ncom_mm: [0.025, 0.02]\n"),
    C("part-in-inches", PLAN_PART, "(the part is 1.97 mm across, the fingers 57.9 mm apart: centimetres or inches? give millimetres)", "name: p\noutline_mm: [[0, 0], [1.97, 0], [1.97, 1.57], [0, 1.57]]\ncom_mm: [0.98, 0.79]\n"),
    C("part-folds-back", PLAN_PART, "outline_mm[1]: expected a vertex where the outline does not fold back on itself", "name: p\noutline_mm: [[0, 0], [10, 0], [5, 0], [5, 5]]\ncom_mm: [5, 1]\n"),
    C("part-collinear", PLAN_PART, "outline_mm: expected a polygon with a non-zero area (the vertices lie on one line)", "name: p\noutline_mm: [[0, 0], [10, 0], [20, 0], [30, 0]]\ncom_mm: [10, 10]\n"),
    C("part-zero-area", PLAN_PART, "outline_mm: expected a polygon with a non-zero area", "name: p\noutline_mm: [[5, 5], [5, 5], [5, 5]]\ncom_mm: [5, 5]\n"),
    C("part-vertex-touches-edge", PLAN_PART, "outline_mm: expected a simple polygon (no edge may cross or touch another)", "name: p\noutline_mm: [[0, 0], [50, 0], [50, 40], [25, 0], [0, 40]]\ncom_mm: [10, 30]\n"),
    C("part-com-on-edge", PLAN_PART, "com_mm: expected a centre of mass strictly inside the outline, got [25.0, 0.0]", SQUARE + "com_mm: [25, 0]\n"),
    C("part-com-at-vertex", PLAN_PART, "com_mm: expected a centre of mass strictly inside the outline, got [50.0, 40.0]", SQUARE + "com_mm: [50, 40]\n"),
    C("part-com-in-notch", PLAN_PART, "com_mm: expected a centre of mass strictly inside the outline, got [50.0, 50.0]", "name: l\noutline_mm: [[0, 0], [80, 0], [80, 30], [30, 30], [30, 70], [0, 70]]\ncom_mm: [50, 50]\n"),
    C("part-weight-outside", PLAN_PART, "mass.weights[0]: expected a weight on the part", BODY + "  weights: [{position_mm: [100, 20], mass_g: 5}]\n"),
    C("part-weight-disc-over-edge", PLAN_PART, "mass.weights[0]: expected a weight on the part", BODY + "  weights: [{position_mm: [48, 20], mass_g: 5, radius_mm: 5}]\n"),
    C("part-hole-outside", PLAN_PART, "mass.holes[0]: expected a hole inside the outline (its whole disc)", BODY + "  holes: [{center_mm: [100, 20], radius_mm: 5}]\n"),
    C("part-hole-over-edge", PLAN_PART, "mass.holes[0]: expected a hole inside the outline (its whole disc)", BODY + "  holes: [{center_mm: [2, 20], radius_mm: 5}]\n"),
    C("part-holes-overlap", PLAN_PART, "mass.holes[1]: expected a hole that does not overlap hole 0", BODY + "  holes: [{center_mm: [20, 20], radius_mm: 5}, {center_mm: [22, 20], radius_mm: 5}]\n"),
    C("part-density-negative", PLAN_PART, "mass.body.areal_density_g_per_mm2: expected a number > 0", SQUARE + "mass:\n  body: {areal_density_g_per_mm2: -1}\n"),
    C("part-mass-overflow", PLAN_PART, "mass: expected masses and a density whose total and moments are finite numbers, got inf", SQUARE + "mass:\n  body: {areal_density_g_per_mm2: 1.7e308}\n"),
    C("part-weights-overflow", PLAN_PART, "mass: expected masses and a density whose total and moments are finite numbers", BODY + "  weights: [{position_mm: [25, 20], mass_g: 1.7e308}, {position_mm: [20, 20], mass_g: 1.7e308}]\n"),
    C("part-schema-version", PLAN_PART, "schema_version: expected schema version 1, got 2", SQUARE + "com_mm: [25, 20]\nschema_version: 2\n"),
    C("part-corner-negative", PLAN_PART, "corner: expected a number >= 0, got -1", SQUARE + "com_mm: [25, 20]\ncorner: -1\n"),
    C("part-corner-bool", PLAN_PART, "corner: expected an integer, got True", SQUARE + "com_mm: [25, 20]\ncorner: true\n"),
    C("part-name-empty", PLAN_PART, "name: expected a non-empty string", SQUARE.replace("plate", "''") + "com_mm: [25, 20]\n"),
    C("part-too-many-vertices", PLAN_PART, f"outline_mm: expected an outline of at most {MAX_VERTICES} vertices, got '{MAX_VERTICES + 1} vertices'", _polygon(MAX_VERTICES + 1)),
    C("part-huge-coordinates", PLAN_PART, "outline_mm: expected coordinates of magnitude at most 1e+100", "name: p\noutline_mm: [[0, 0], [1e300, 0], [1e300, 1e300]]\ncom_mm: [1e299, 1e298]\n"),
    C("part-vertex-3d", PLAN_PART, "outline_mm.0: expected fewer items, got [0, 0, 0]", "name: p\noutline_mm: [[0, 0, 0], [50, 0, 0], [50, 40, 0]]\ncom_mm: [1, 1]\n"),
    C("part-yaml-python-tag", PLAN_PART, "expected valid YAML, got \"could not determine a constructor for the tag", "name: p\noutline_mm: !!python/object:os.system [ls]\n"),
    C("part-yaml-date", PLAN_PART, "outline_mm: expected a list, got datetime.date(2021, 1, 1)", "name: p\noutline_mm: 2021-01-01\ncom_mm: [1, 1]\n"),
    C("part-yaml-deep", PLAN_PART, "expected valid YAML, got 'exceeded maximum nesting depth'", "a: " + "[" * 5000 + "]" * 5000 + "\n"),
    C("part-json-deep", PLAN_PART, "expected valid JSON, got 'maximum recursion depth exceeded", "[" * 100000 + "]" * 100000, ".json"),
    # ---- tool files (through pushplan plan --tool)
    C("tool-nan", PLAN_TOOL, "finger_n_mm.0: expected a finite number", "finger_n_mm: [.nan, 0]\nfinger_m_mm: [1, 0]\n"),
    C("tool-spread-text", PLAN_TOOL, "spread_mm: expected a number, got 'wide'", "spread_mm: wide\n"),
    C("tool-spread-huge", PLAN_TOOL, "spread_mm: expected coordinates of magnitude at most 1e+100", "spread_mm: 1e300\n"),
    C("tool-rotation-with-fingers", PLAN_TOOL, "expected rotation_deg only with spread_mm", "finger_n_mm: [-1, 0]\nfinger_m_mm: [1, 0]\nrotation_deg: 10\n"),
    C("tool-rotation-swaps-fingers", PLAN_TOOL, "rotation_deg: expected the right finger M to the right of the left finger N", "spread_mm: 50\nrotation_deg: 180\n"),
    C("tool-coincident-fingers", PLAN_TOOL, "finger_m_mm: expected the right finger M to the right of the left finger N", "finger_n_mm: [0, 0]\nfinger_m_mm: [0, 0]\n"),
    C("tool-mu-negative", PLAN_TOOL, "mu_contact: expected a number >= 0.0, got -0.1", "spread_mm: 50\nmu_contact: -0.1\n"),
    C("tool-mu-absurd", PLAN_TOOL, "mu_contact: expected a number <= 10.0, got 50", "spread_mm: 50\nmu_contact: 50\n"),
    C("tool-mu-bool", PLAN_TOOL, "mu_contact: expected a number, got True", "spread_mm: 50\nmu_contact: true\n"),
    C("tool-radius-overlap", PLAN_TOOL, "finger_radius_mm: expected a radius of at most half the finger distance (25)", "spread_mm: 50\nfinger_radius_mm: 30\n"),
    C("tool-radius-larger-than-part", PLAN_TOOL, "{file}: finger_radius_mm: expected fingers small enough to touch both facets of a corner", "spread_mm: 1000\nfinger_radius_mm: 400\n"),
    C("tool-far-wider-than-part", PLAN_TOOL, "part: expected a part in millimetres like the tool (the part is 100 mm across, the fingers 2000 mm apart: centimetres or inches? give millimetres)", "spread_mm: 2000\nfinger_radius_mm: 500\n"),
    C("tool-schema-version", PLAN_TOOL, "schema_version: expected schema version 1, got 3", "spread_mm: 50\nschema_version: 3\n"),
    C("tool-duplicate-key", PLAN_TOOL, "line 2: expected each key once (a duplicate key), got 'spread_mm'", "spread_mm: 50\nspread_mm: 60\n"),
    C("tool-empty", PLAN_TOOL, "{file}: expected a non-empty file", "# nothing\n"),
    # ---- plan files (load_plan until a command reads them)
    C("plan-file-schema-top", LOAD_PLAN, "schema_version: expected schema version 1, got 2", plan_file(lambda d: d.update(schema_version=2)), ".json"),
    C("plan-file-schema-inner", LOAD_PLAN, "schema_version: expected schema version 1, got 7", plan_file(_set(schema_version=7)), ".json"),
    C("plan-file-nan-literal", LOAD_PLAN, "expected valid JSON, got 'NaN is not JSON'", lambda: _plan_document().replace('"scale": ', '"scale": NaN, "x": ', 1), ".json"),
    C("plan-file-psi-null", LOAD_PLAN, "psi: expected finite numbers, got None", plan_file(_set(psi=None)), ".json"),
    C("plan-file-start-null", LOAD_PLAN, "tool_start: expected finite numbers", plan_file(lambda d: d["plan"]["tool_start"].update(x=None)), ".json"),
    C("plan-file-list", LOAD_PLAN, "expected a plan (a JSON object), got 'list'", "[1, 2]", ".json"),
    C("plan-file-inner-list", LOAD_PLAN, "plan: expected a plan (a JSON object), got 'list'", plan_file(lambda d: d.update(plan=[])), ".json"),
    C("plan-file-missing-field", LOAD_PLAN, "psi: expected a value (missing field)", plan_file(_drop("psi")), ".json"),
    C("plan-file-status", LOAD_PLAN, "status: expected one of ['ok', 'no-plan'], got 'maybe'", plan_file(_set(status="maybe")), ".json"),
    C("plan-file-path-short", LOAD_PLAN, "path_start: expected a list of 2 items, got [1]", plan_file(_set(path_start=[1])), ".json"),
    C("plan-file-angle-text", LOAD_PLAN, "gamma: expected a number, got 'left'", plan_file(_set(gamma="left")), ".json"),
    C("plan-file-yaml", LOAD_PLAN, "line 1: expected valid JSON", "status: ok\n", ".json"),
    C("plan-file-empty", LOAD_PLAN, "{file}: expected a non-empty file", b"", ".json"),
    C("plan-file-duplicate-key", LOAD_PLAN, "expected each key once (a duplicate key), got 'plan'", '{"plan": {}, "plan": {}}', ".json"),
]

#: Run also as a separate process (``python -m pushplan``): one of each kind.
SUBPROCESS = ("analyze-plot-format", "plan-mu-absurd", "plan-plot-exists-output-new",
              "part-duplicate-key", "part-non-utf8", "tool-radius-overlap",
              "plan-uncertainty-needs-equals", "part-in-metres")


def _materialise(case: Case, tmp: Path) -> tuple[list[str], dict[str, str]]:
    names = {"part": PART, "tool": TOOL, "dir": str(tmp), "out": str(tmp / "out.json"),
             "missing": str(tmp / "no-such-folder" / "out"),
             "file": str(tmp / f"input{case.suffix}")}
    for rel in case.existing:
        target = tmp / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text("precious")
    if case.file is not None:
        content = case.file() if callable(case.file) else case.file
        path = Path(names["file"])
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")
    return [a.format(**names) for a in case.args], names


def _snapshot(folder: Path) -> dict[str, bytes | None]:
    return {str(p.relative_to(folder)): (p.read_bytes() if p.is_file() else None)
            for p in sorted(folder.rglob("*"))}


def _check(case: Case, names: dict[str, str], status: int, out: str, err: str,
           before: dict[str, bytes | None], after: dict[str, bytes | None]) -> None:
    assert status == 2, (status, err)
    assert "Traceback" not in err and "Warning" not in err, err
    lines = err.splitlines()
    assert len(lines) == 1 and err.endswith("\n"), err
    assert case.fragment.format(**names) in lines[0], lines[0]
    assert out == "", out  # nothing printed
    assert after == before  # nothing written, existing files unchanged


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input(case: Case, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv, names = _materialise(case, tmp_path)
    before = _snapshot(tmp_path)
    if argv and argv[0] == "load_plan":
        try:
            load_plan(argv[1])
        except FileFormatError as exc:
            sys.stderr.write(f"pushplan: error: {exc}\n")
            status = 2
        else:
            status = 0
    else:
        status = main(argv)
    out, err = capsys.readouterr()
    _check(case, names, status, out, err, before, _snapshot(tmp_path))


@pytest.mark.parametrize("case", [c for c in CASES if c.id in SUBPROCESS], ids=SUBPROCESS)
def test_bad_input_in_a_process(case: Case, tmp_path: Path) -> None:
    argv, names = _materialise(case, tmp_path)
    before = _snapshot(tmp_path)
    proc = subprocess.run([sys.executable, "-m", "pushplan", *argv], capture_output=True,
                          text=True, timeout=120)
    _check(case, names, proc.returncode, proc.stdout, proc.stderr, before,
           _snapshot(tmp_path))


def test_catalogue_is_large_and_unique() -> None:
    ids = [c.id for c in CASES]
    assert len(set(ids)) == len(ids)
    assert len(CASES) >= 30
    assert set(SUBPROCESS) <= set(ids)
