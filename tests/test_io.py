"""Part, tool and plan files: round trips and every bad file's one-line message."""

from __future__ import annotations

import json
import math

import pytest

from pushplan.errors import FileFormatError
from pushplan.io import (
    ToolSpec,
    load_part,
    load_part_spec,
    load_tool,
    save_part,
    save_tool,
)
from pushplan.plan_io import load_plan, save_plan
from pushplan.planning import plan_push
from pushplan.tool import Tool
from tests.conftest import DATA, EXAMPLES

BAD = DATA / "bad"

#: (file, loader, the message's parts in order)
BAD_FILES = [
    ("self-intersecting.yaml", "part", ["outline_mm: expected a simple polygon", "cross"]),
    ("two-vertices.yaml", "part", ["outline_mm: expected a polygon with at least 3 vertices",
                                   "2 vertices"]),
    ("com-outside.yaml", "part", ["com_mm: expected a centre of mass strictly inside the "
                                  "outline", "[60.0, 10.0]"]),
    ("negative-mass.yaml", "part", ["mass.weights.0.mass_g: expected a number > 0", "-50"]),
    ("unknown-key.yaml", "part", ["colour: expected a known key (name, outline_mm", "'red'"]),
    ("missing-field.yaml", "part", ["outline_mm: expected a value (missing field)"]),
    ("number-as-text.yaml", "part", ["com_mm.0: expected a number", "'25'"]),
    ("empty.yaml", "part", ["expected a non-empty file"]),
    ("negative-radius-tool.yaml", "tool", ["finger_radius_mm: expected a number >= 0", "-1"]),
    ("non-convex-corner.yaml", "part", ["corner: expected a convex vertex", "3"]),
    ("com-and-mass.yaml", "part", ["expected exactly one of com_mm and mass"]),
    ("tool-no-fingers.yaml", "tool", ["expected finger_n_mm and finger_m_mm, or spread_mm"]),
    ("trailing-comma.json", "part", ["line 2: expected valid JSON"]),
    ("tool-fingers-swapped.yaml", "tool", ["finger_m_mm: expected the right finger M to the "
                                           "right of the left finger N"]),
    ("list-not-mapping.yaml", "part", ["expected a part description"]),
    ("tool-zero-spread.yaml", "tool", ["spread_mm: expected a number > 0"]),
    ("closed-outline.yaml", "part", ["outline_mm[4]: expected a vertex different from "
                                     "vertex 0", "[0.0, 0.0]"]),
]


@pytest.mark.parametrize("name, kind, parts", BAD_FILES, ids=[b[0] for b in BAD_FILES])
def test_bad_file_message(name, kind, parts):
    path = BAD / name
    loader = load_part if kind == "part" else load_tool
    with pytest.raises(FileFormatError) as info:
        loader(path)
    msg = str(info.value)
    assert msg.startswith(str(path) + ":")
    assert "\n" not in msg
    pos = 0
    for part in parts:
        k = msg.find(part, pos)
        assert k >= 0, (part, msg)
        pos = k + len(part)


def test_missing_file():
    with pytest.raises(FileFormatError, match="expected an existing file"):
        load_part(BAD / "no-such-file.yaml")


def test_part_round_trip_yaml_and_json(tmp_path):
    part = load_part(EXAMPLES / "parts" / "l-bracket.yaml")
    for suffix in (".yaml", ".json"):
        path = tmp_path / f"p{suffix}"
        save_part(part, path, corner=0)
        spec = load_part_spec(path)
        assert spec.part.outline == part.outline and spec.corner == 0
        assert spec.part.com == pytest.approx(part.com)
    with pytest.raises(FileExistsError):
        save_part(part, tmp_path / "p.json")


def test_tool_files():
    paper = load_tool(EXAMPLES / "tools" / "paper-tool.yaml")
    assert paper.tool.finger_n == (-28.5, -2.5) and paper.tool.finger_m == (29.4, -2.5)
    assert paper.mu_contact == 0.3
    spread = load_tool(EXAMPLES / "tools" / "round-fingers.json")
    assert spread.tool.spread == pytest.approx(60.0) and spread.tool.finger_radius == 4.0


def test_tool_spread_and_rotation(tmp_path):
    p = tmp_path / "t.yaml"
    p.write_text("spread_mm: 50\nrotation_deg: 30\n")
    t = load_tool(p).tool
    # Fingers at -+25 along the x axis turned by 30 degrees.
    assert t.finger_n == pytest.approx((-25 * math.cos(math.radians(30)),
                                        -25 * math.sin(math.radians(30))))
    save_tool(ToolSpec(t, "x", 0.1), tmp_path / "t2.json")
    assert load_tool(tmp_path / "t2.json").tool.finger_m == pytest.approx(t.finger_m)


def test_plan_round_trip(tmp_path):
    part = load_part(EXAMPLES / "parts" / "trapezoid-plate.yaml")
    plan = plan_push(part, Tool((-28.5, -2.5), (29.4, -2.5)), (10, 20, 0.2), (2, 2, 0.1),
                     mu_contact=0.3, target=0.0)
    path = tmp_path / "plan.json"
    save_plan(plan, path)
    back = load_plan(path)
    assert back == plan
    data = json.loads(path.read_text())
    assert data["corner_index"] == plan.corner_index
