"""The robot path is safe to run: checked by shapely's geometry on the path file read back.

Nothing here calls :mod:`pushplan.path`. The robot moves linearly between waypoints (the
tool's position, height and angle, the shorter way round, and each finger's place in the
tool's frame, so a gripper opening on the way is covered). For every segment of the path
that is not a contact on purpose (the push from the approach to its end, the release to
the retreat, the grasp closing), the region each finger's disc sweeps is built with
shapely (the union of the hulls of consecutive discs) and compared with the part:

* before the push, with every pose of a 3 × 3 × 7 grid over the uncertainty box (its
  corners, edge midpoints and centre in x, y, at 7 orientations);
* after the push, with the part at the predicted final pose.

A segment is safe if the swept discs keep the clearance from the part in the plane, or if
the finger tips stay at least the clearance above the part's height. Every turn of the tool
must happen at the transit height, above the part, and no finger tip ever goes below the
support (z ≥ 0), the wiggle profile included.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml
from shapely import affinity
from shapely.geometry import LineString, MultiPoint, Point, Polygon
from shapely.ops import unary_union

from pushplan.cli import main
from pushplan.io import load_part
from tests.conftest import EXAMPLES

PARTS = EXAMPLES / "parts"
TOOLS = EXAMPLES / "tools"
#: The segments where the fingers touch the part on purpose.
CONTACT = {("approach", "first-contact"), ("first-contact", "end-of-push"),
           ("end-of-push", "retreat"), ("pre-grasp", "grasp")}
CASES = [
    # part, tool, pose, uncertainty, options
    ("paper-alpha90-row5.yaml", "paper-tool.yaml", "200,100,10", "2,2,5",
     ["--target-deg", "0"]),
    ("l-bracket.yaml", "round-fingers.json", "150,-40,-20", "1,1,3", []),
    ("trapezoid-plate.yaml", "round-fingers.json", "250,120,15", "2,2,5",
     ["--target-deg", "0", "--wiggle-amplitude-mm", "1", "--wiggle-frequency-hz", "2"]),
    ("paper-alpha60-row2.yaml", "paper-tool.yaml", "50,50,0", "1,1,3",
     ["--target-deg", "0", "--mu-contact", "0.3", "--part-height-mm", "6",
      "--clearance-mm", "4"]),
]


def _body(part_file):
    doc = yaml.safe_load((PARTS / part_file).read_text())
    return np.array(doc["outline_mm"], dtype=float)


def _placed(body, x, y, theta_deg):
    poly = Polygon(body)
    return affinity.translate(affinity.rotate(poly, theta_deg, origin=(0, 0)), x, y)


def _plan_path(tmp_path, case):
    part, tool, pose, unc, opts = case
    out = tmp_path / "path.json"
    argv = ["plan", "--analytic", "--no-verify", str(PARTS / part), "--tool",
            str(TOOLS / tool), f"--pose={pose}", f"--uncertainty={unc}", *opts,
            "--path", str(out), "--json", "-o", str(tmp_path / "plan.json")]
    assert main(argv) == 0
    return json.loads(out.read_text())


def _local(w, key):
    """A finger's place in the tool's frame at waypoint ``w``."""
    th = math.radians(w["tool"]["theta_deg"])
    d = np.array(w[key]) - np.array([w["tool"]["x_mm"], w["tool"]["y_mm"]])
    return np.array([math.cos(th) * d[0] + math.sin(th) * d[1],
                     -math.sin(th) * d[0] + math.cos(th) * d[1]])


def _swept(a, b, key, r, steps=400):
    """The region a finger's disc sweeps from waypoint a to b (linear motion)."""
    ta, tb = math.radians(a["tool"]["theta_deg"]), math.radians(b["tool"]["theta_deg"])
    turn = (tb - ta + math.pi) % (2 * math.pi) - math.pi
    la, lb = _local(a, key), _local(b, key)
    pts = []
    for u in np.linspace(0.0, 1.0, steps):
        th = ta + u * turn
        loc = la + u * (lb - la)
        x = a["tool"]["x_mm"] + u * (b["tool"]["x_mm"] - a["tool"]["x_mm"])
        y = a["tool"]["y_mm"] + u * (b["tool"]["y_mm"] - a["tool"]["y_mm"])
        pts.append((x + math.cos(th) * loc[0] - math.sin(th) * loc[1],
                    y + math.sin(th) * loc[0] + math.cos(th) * loc[1]))
    if r == 0:
        return LineString(pts) if len({tuple(np.round(p, 9)) for p in pts}) > 1 else Point(pts[0])
    discs = [Point(p).buffer(r, 64) for p in pts]
    return unary_union([MultiPoint([]).union(d0).union(d1).convex_hull
                        for d0, d1 in zip(discs[:-1], discs[1:], strict=True)])


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_every_move_off_the_push_keeps_the_clearance(tmp_path, case):
    data = _plan_path(tmp_path, case)
    body = _body(case[0])
    r = data["finger_radius_mm"]
    clearance = data["clearance_mm"]
    heights = data["heights_mm"]
    part_h = heights["part"]
    x, y, th = (float(v) for v in case[2].split(","))
    ex, ey, et = (float(v) for v in case[3].split(","))
    before = unary_union([_placed(body, x + dx, y + dy, th + dt)
                          for dx in (-ex, 0, ex) for dy in (-ey, 0, ey)
                          for dt in np.linspace(-et, et, 7)])
    fp = data["final_pose"]
    after = _placed(body, fp["x_mm"], fp["y_mm"], fp["theta_deg"])
    wps = data["waypoints"]
    pushed = False
    checked = 0
    for a, b in zip(wps[:-1], wps[1:], strict=True):
        pushed = pushed or a["name"] == "end-of-push"
        if (a["name"], b["name"]) in CONTACT:
            continue
        obstacle = after if pushed else before
        low = min(a["z_mm"], b["z_mm"])
        turn = abs((b["tool"]["theta_deg"] - a["tool"]["theta_deg"] + 180) % 360 - 180)
        if turn > 1e-6:  # the tool turns only at the transit height, above the part
            assert low >= part_h + clearance - 1e-9, (a["name"], b["name"], low)
            assert a["z_mm"] == b["z_mm"] == heights["transit"]
        for key in ("finger_n_mm", "finger_m_mm"):
            gap = _swept(a, b, key, r).distance(obstacle)
            assert gap >= clearance - 1e-6 or low >= part_h + clearance - 1e-9, (
                a["name"], b["name"], key, gap, low)
        checked += 1
    # transit-start → above-approach → approach; retreat → lift → above-pre-grasp →
    # pre-grasp: every move off the push.
    assert checked == 5
    # Never below the support: waypoints and the wiggle profile.
    assert min(w["z_mm"] for w in wps) >= 0.0
    assert all(p["z_mm"] >= 0.0 for p in data["profile"])
    # The approach and the pre-grasp are reached from above (the tool comes straight down).
    for name, above in (("approach", "above-approach"), ("pre-grasp", "above-pre-grasp")):
        w, u = next(w for w in wps if w["name"] == name), next(w for w in wps
                                                               if w["name"] == above)
        assert w["tool"] == u["tool"] and u["z_mm"] > w["z_mm"]


def test_wiggle_stays_above_the_support(tmp_path):
    """z = push height + A sin(2π f t) with the push height at least A (default A)."""
    data = _plan_path(tmp_path, CASES[2])
    z = np.array([p["z_mm"] for p in data["profile"]])
    t = np.array([p["t_s"] for p in data["profile"]])
    assert np.allclose(z, 1.0 + np.sin(2 * math.pi * 2.0 * t), atol=1e-9)
    assert z.min() >= 0.0 and z.min() < 1e-3  # it does reach down to the support


def test_no_plan_writes_no_path(tmp_path, capsys):
    """A ``no-plan`` exits 1 and writes no path; ``--force-path`` writes one that says so.
    (Table I row 1, whose stage-2 region is empty: the paper's method finds no plan.)"""
    out = tmp_path / "p.csv"
    argv = ["plan", "--analytic", "--no-verify", str(PARTS / "paper-alpha60-row1.yaml"),
            "--tool", str(TOOLS / "paper-tool.yaml"), "--pose", "0,0,0", "--uncertainty",
            "3,3,8", "--target-deg", "10", "--mu-contact", "0", "--path", str(out)]
    assert main(argv) == 1
    assert "no-plan" in capsys.readouterr().out and not out.exists()
    assert main([*argv, "--force-path"]) == 1
    head = [line for line in out.read_text().splitlines() if line.startswith("#")]
    assert "status: no-plan" in head[0] and "part: paper-alpha60-row1" in head[0]
    assert any("capture region is empty" in line for line in head[1:])


@pytest.mark.parametrize("extra, field", [
    (["--workspace-mm=0,400,0,300,0,20"], "--workspace-mm"),  # z below the transit height
    (["--workspace-mm=0,400,0,300,5,1"], "--workspace-mm"),
    (["--push-height-mm", "1", "--wiggle-amplitude-mm", "2", "--wiggle-frequency-hz", "1"],
     "--push-height-mm"),  # the wiggle would go below the support
    (["--part-height-mm", "5", "--transit-height-mm", "8"], "--transit-height-mm"),
    (["--part-height-mm", "-1"], "--part-height-mm"),
])
def test_bad_path_heights_and_workspace(tmp_path, capsys, extra, field):
    out = tmp_path / "p.json"
    part, tool, pose, unc, opts = CASES[0]
    assert main(["plan", "--analytic", "--no-verify", str(PARTS / part), "--tool",
                 str(TOOLS / tool), "--pose", pose, "--uncertainty", unc, *opts,
                 "--path", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("pushplan plan: error: " + field) and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_path_in_metres_scales(tmp_path):
    """The defaults scale with the part: the same plate in metres gives the path in mm / 1000
    (the path module's defaults are fractions of the part's size, not millimetres)."""
    from pushplan.part import Part
    from pushplan.path import robot_path
    from pushplan.planning import plan_push
    from pushplan.tool import Tool

    body = _body("paper-alpha90-row5.yaml")
    com = np.array(load_part(PARTS / "paper-alpha90-row5.yaml").com)
    paths = []
    for k in (1.0, 1e-3):
        part = Part([tuple(p) for p in body * k], tuple(com * k))
        tool = Tool((-28.5 * k, -2.5 * k), (29.4 * k, -2.5 * k))
        plan = plan_push(part, tool, (200 * k, 100 * k, 0.17), (2 * k, 2 * k, 0.09),
                         target=0.0, clearance=5.0 * k)
        paths.append(robot_path(plan, part))
    mm, m = paths
    assert m.clearance == pytest.approx(mm.clearance * 1e-3)
    for a, b in zip(mm.waypoints, m.waypoints, strict=True):
        assert a.name == b.name and b.z == pytest.approx(a.z * 1e-3, abs=1e-12)
        assert b.finger_n == pytest.approx(tuple(v * 1e-3 for v in a.finger_n), rel=1e-6)
