"""docs/reading-a-plan.md explains every status the planner writes and every row of the
``plan`` table (issue 17). The statuses are read from the planner's source (every string it
gives a candidate corner as its status) and from the status enums, not from a list kept
here; the rows from a table ``pushplan plan`` prints."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pushplan.planning
from pushplan.mechanics.stage3 import Stage3Status
from pushplan.planning import PlanStatus

DOC = Path(__file__).resolve().parents[1] / "docs" / "reading-a-plan.md"


def _planner_statuses() -> set[str]:
    """Every string constant the planner assigns to a status: ``_Candidate(..., status)``,
    ``x.status = ...`` (also in a tuple assignment and through ``a if c else b``)."""
    tree = ast.parse(Path(pushplan.planning.__file__).read_text(encoding="utf-8"))

    def constants(node: ast.AST) -> set[str]:
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            return {node.value}
        if isinstance(node, ast.IfExp):
            return constants(node.body) | constants(node.orelse)
        return set()

    found: set[str] = set()
    for node in ast.walk(tree):
        if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id == "_Candidate" and len(node.args) >= 4):
            found |= constants(node.args[3])
        if isinstance(node, ast.Assign):
            for target in node.targets:
                pairs = [(target, node.value)]
                if isinstance(target, ast.Tuple) and isinstance(node.value, ast.Tuple):
                    pairs = list(zip(target.elts, node.value.elts, strict=True))
                for t, v in pairs:
                    if isinstance(t, ast.Attribute) and t.attr == "status":
                        found |= constants(v)
    return found


def _documented_statuses() -> set[str]:
    text = DOC.read_text(encoding="utf-8")
    table = text.split("### Statuses", 1)[1]
    return set(re.findall(r"^\| `([a-z-]+)` \|", table, flags=re.MULTILINE))


def test_the_planner_source_yields_the_statuses_the_issue_names():
    # A check of the reader above: issue 17 names these.
    assert {"ok", "no-plan", "no-region", "facet-too-short", "rest-at-facet-end",
            "approach-blocked", "not-evaluated"} <= _planner_statuses()


def test_every_corner_status_is_explained():
    stage3 = {s.value for s in Stage3Status} - {Stage3Status.STABLE.value}
    wanted = _planner_statuses() | stage3 | {"com-outside-wedge"}
    missing = wanted - _documented_statuses()
    assert not missing, missing


def test_both_plan_statuses_are_explained():
    text = DOC.read_text(encoding="utf-8")
    for status in PlanStatus:
        assert f"`{status.value}`" in text


def test_every_row_of_the_plan_table_is_explained(capsys):
    from pushplan.cli import main
    from tests.conftest import EXAMPLES

    assert main(["plan", str(EXAMPLES / "parts" / "trapezoid-plate.yaml"), "--tool",
                 str(EXAMPLES / "tools" / "paper-tool.yaml"), "--pose", "300,200,30",
                 "--uncertainty", "2,2,5", "--target-deg", "0", "--analytic",
                 "--no-verify"]) == 0
    printed = capsys.readouterr().out
    head = printed.split("\ncorners (best first):", 1)[0]
    rows = [line.split("  ")[0].strip() for line in head.splitlines() if line.strip()]
    assert len(rows) >= 14 and rows[0] == "status"
    text = DOC.read_text(encoding="utf-8")
    explained = set(re.findall(r"\*\*([^*]+)\*\*", text))
    missing = [r for r in rows + ["corners (best first)"] if r not in explained]
    assert not missing, missing
