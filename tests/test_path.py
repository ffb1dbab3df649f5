"""``pushplan plan --path``: the robot's path, checked by plain geometry on the file read back.

Nothing here calls :mod:`pushplan.path`: the part's outline comes from its file, the poses
and finger positions from the path file, and every check is a point-to-segment distance or a
cross product written out below.
"""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest
import yaml

from pushplan.cli import main
from pushplan.io import load_part
from tests.conftest import EXAMPLES

PARTS = EXAMPLES / "parts"
TOOLS = EXAMPLES / "tools"
TOL = 1e-6

CASES = [
    # part, tool, pose, uncertainty, extra options
    ("paper-alpha90-row5.yaml", "paper-tool.yaml", "200,100,10", "2,2,5", ["--target-deg", "0"]),
    ("l-bracket.yaml", "round-fingers.json", "150,-40,-20", "1,1,3", []),
    ("trapezoid-plate.yaml", "round-fingers.json", "0,0,30", "1.5,1,4", []),
    ("paper-alpha60-row2.yaml", "paper-tool.yaml", "50,50,0", "1,1,3", ["--target-deg", "0"]),
]


def _outline(part_file):
    """The outline in the file's own vertex order, and the centre of mass (body frame)."""
    doc = yaml.safe_load((PARTS / part_file).read_text())
    return np.array(doc["outline_mm"], dtype=float), np.array(load_part(PARTS / part_file).com)


def _tool_fingers(tool_file):
    path = TOOLS / tool_file
    doc = json.loads(path.read_text()) if path.suffix == ".json" else yaml.safe_load(
        path.read_text())
    if "spread_mm" in doc:
        s = doc["spread_mm"]
        return np.array([-s / 2, 0.0]), np.array([s / 2, 0.0]), doc["finger_radius_mm"]
    return (np.array(doc["finger_n_mm"], float), np.array(doc["finger_m_mm"], float),
            doc["finger_radius_mm"])


def _place(points, pose):
    th = math.radians(pose["theta_deg"])
    c, s = math.cos(th), math.sin(th)
    p = np.asarray(points, dtype=float)
    return np.stack([c * p[..., 0] - s * p[..., 1] + pose["x_mm"],
                     s * p[..., 0] + c * p[..., 1] + pose["y_mm"]], axis=-1)


def _seg(p, a, b):
    """Distance from p to the segment ab, and the foot's parameter along ab (unclamped)."""
    ab = b - a
    t = float(np.dot(p - a, ab) / np.dot(ab, ab))
    foot = a + min(max(t, 0.0), 1.0) * ab
    return float(np.hypot(*(p - foot))), t


def _line_dist(p, a, b):
    ab = b - a
    return abs(float(ab[0] * (p - a)[1] - ab[1] * (p - a)[0])) / float(np.hypot(*ab))


def _side(p, a, b):
    ab = b - a
    return float(np.sign(ab[0] * (p - a)[1] - ab[1] * (p - a)[0]))


def _outline_distance(p, poly):
    return min(_seg(p, poly[i], poly[(i + 1) % len(poly)])[0] for i in range(len(poly)))


def _inside(p, poly):
    """Even-odd ray casting."""
    x, y = p
    hit = False
    for i in range(len(poly)):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % len(poly)]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            hit = not hit
    return hit


def _on_facet(finger, facet, poly, com, r):
    """The finger's disc touches the facet from outside, within the facet's length."""
    a, b = poly[facet[0]], poly[facet[1]]
    dist, t = _seg(finger, a, b)
    assert _line_dist(finger, a, b) == pytest.approx(r, abs=TOL)
    assert -TOL <= t <= 1 + TOL, f"the contact lies off the facet (t = {t:.4f})"
    assert dist == pytest.approx(r, abs=TOL)
    if r > 0:  # outside: on the other side of the facet line than the centre of mass
        assert _side(finger, a, b) == -_side(com, a, b)
        assert not _inside(finger, poly)
    # Nowhere inside the part's outline.
    assert _outline_distance(finger, poly) >= r - TOL


def _run(folder, case, fmt="json", extra=()):
    """Run ``pushplan plan --path``; return the path file and the plan's JSON file."""
    part, tool, pose, unc, opts = case
    out = folder / f"path.{fmt}"
    plan = folder / f"plan-{fmt}.json"
    argv = ["plan", "--analytic", "--no-verify",
            str(PARTS / part), "--tool", str(TOOLS / tool), "--pose", pose,
            "--uncertainty", unc, *opts, "--path", str(out), "--json", "-o", str(plan),
            *extra]
    assert main(argv) == 0
    return out, plan


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """Each case planned once, its path written as JSON: {part file: (path, plan)}."""
    out = {}
    for case in CASES:
        folder = tmp_path_factory.mktemp(case[0].split(".")[0])
        p, plan = _run(folder, case)
        out[case[0]] = (json.loads(p.read_text()), json.loads(plan.read_text()))
    return out


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_fingers_on_the_facets(written, case):
    data, plan = written[case[0]]
    assert data["schema_version"] == 1 and data["corner_index"] == plan["corner_index"]
    body, com_b = _outline(case[0])
    n0, m0, r = _tool_fingers(case[1])
    assert data["finger_radius_mm"] == r
    wp = {w["name"]: w for w in data["waypoints"]}
    assert list(wp) == ["transit-start", "above-approach", "approach", "first-contact",
                        "end-of-push", "retreat", "lift", "above-pre-grasp", "pre-grasp",
                        "grasp"]
    facets = {"N": data["n_facet"], "M": data["m_facet"]}
    corner = data["corner_index"]
    assert facets["N"][0] == facets["M"][0] == corner
    nv = len(body)
    assert {facets["N"][1], facets["M"][1]} == {(corner + 1) % nv, (corner - 1) % nv}
    # On the push the fingers follow the tool pose: finger = tool pose applied to the tool
    # file's finger. At the grasp the gripper opens and closes: the tool's N -> M axis lies
    # along the fingers' line and the fingers' midpoint is the tool's.
    for w in data["waypoints"]:
        if w["t_s"] is not None:
            assert np.allclose(_place(n0, w["tool"]), w["finger_n_mm"], atol=TOL)
            assert np.allclose(_place(m0, w["tool"]), w["finger_m_mm"], atol=TOL)
        else:
            mid = _place(0.5 * (n0 + m0), w["tool"])
            pn, pm = np.array(w["finger_n_mm"]), np.array(w["finger_m_mm"])
            assert np.allclose(mid, 0.5 * (pn + pm), atol=TOL)
            axis = _place(m0, w["tool"]) - _place(n0, w["tool"])
            assert abs(axis[0] * (pm - pn)[1] - axis[1] * (pm - pn)[0]) < TOL * 1e3
            assert np.dot(axis, pm - pn) > 0
    # First contact at the nominal pose: the first finger touches its own facet, the other
    # finger is still free.
    start = _place(body, data["start_pose"])
    com0 = _place(com_b, data["start_pose"])
    first = data["first_contact"]["finger"]
    other = "M" if first == "N" else "N"
    fc = wp["first-contact"]
    _on_facet(np.array(fc[f"finger_{first.lower()}_mm"]), facets[first], start, com0, r)
    assert _outline_distance(np.array(fc[f"finger_{other.lower()}_mm"]), start) > r + 1e-3
    # End of the push, at the predicted final pose (the plan's): both fingers on their facets.
    assert data["final_pose"] == pytest.approx(plan["final_pose"])
    final = _place(body, data["final_pose"])
    com_f = _place(com_b, data["final_pose"])
    end = wp["end-of-push"]
    for f in "NM":
        _on_facet(np.array(end[f"finger_{f.lower()}_mm"]), facets[f], final, com_f, r)
    # Retreat: both fingers free of the part by a gap.
    for f in "nm":
        assert _outline_distance(np.array(wp["retreat"][f"finger_{f}_mm"]), final) > r + 1e-3
    # The grasp: the closed fingers touch the outline from outside on a line through the CoM;
    # the open fingers are free.
    g = wp["grasp"]
    fn, fm = np.array(g["finger_n_mm"]), np.array(g["finger_m_mm"])
    for p in (fn, fm):
        assert _outline_distance(p, final) == pytest.approx(r, abs=TOL)
        assert not _inside(p, final) or r == 0
    assert _line_dist(com_f, fn, fm) == pytest.approx(0.0, abs=TOL)
    t_com = float(np.dot(com_f - fn, fm - fn) / np.dot(fm - fn, fm - fn))
    assert 0.0 < t_com < 1.0  # the CoM lies between the fingers
    for p in (np.array(wp["pre-grasp"]["finger_n_mm"]), np.array(wp["pre-grasp"]["finger_m_mm"])):
        assert _outline_distance(p, final) > r + 1e-3


@pytest.mark.parametrize("case", CASES[:2], ids=[c[0] for c in CASES[:2]])
def test_approach_has_its_clearance_for_every_pose(written, case):
    """From the approach the fingers travel ``clearance`` without touching any pose of the
    uncertainty box (brute force: small steps, corners and centre of the box)."""
    data, _ = written[case[0]]
    body, _ = _outline(case[0])
    r = data["finger_radius_mm"]
    ex, ey, et = (float(v) for v in case[3].split(","))
    x, y, th = (float(v) for v in case[2].split(","))
    a = next(w for w in data["waypoints"] if w["name"] == "approach")
    fc = next(w for w in data["waypoints"] if w["name"] == "first-contact")
    psi = math.radians(data["push_direction_deg"])
    v = np.array([math.cos(psi), math.sin(psi)])
    clearance = data["clearance_mm"]
    assert fc["travel_mm"] - a["travel_mm"] >= clearance - TOL
    for dx in (-ex, 0, ex):
        for dy in (-ey, 0, ey):
            for dth in np.linspace(-et, et, 7):
                poly = _place(body, {"x_mm": x + dx, "y_mm": y + dy, "theta_deg": th + dth})
                for s in np.linspace(0.0, clearance, 41):
                    for f in ("finger_n_mm", "finger_m_mm"):
                        p = np.array(a[f]) + s * v
                        assert _outline_distance(p, poly) >= r - TOL
                        assert not _inside(p, poly) or s == clearance


def test_csv_matches_json_and_wiggle_profile(tmp_path):
    case = CASES[0]
    wig = ["--wiggle-amplitude-mm", "0.5", "--wiggle-frequency-hz", "4", "--speed-mm-s", "20"]
    j, _ = _run(tmp_path, case, "json", wig)
    c, _ = _run(tmp_path, case, "csv", wig)
    data = json.loads(j.read_text())
    with c.open() as fh:
        lines = fh.read().splitlines()
    # The header names the part, the tool, the status and the version that wrote the file.
    assert lines[0].startswith("# pushplan ") and "part: paper-alpha90-row5" in lines[0]
    assert "tool: paper-tool" in lines[0] and "status: ok" in lines[0]
    rows = list(csv.DictReader(line for line in lines if not line.startswith("#")))
    assert list(rows[0]) == ["kind", "name", "t_s", "travel_mm", "z_mm", "tool_x_mm",
                             "tool_y_mm", "tool_theta_deg", "qx", "qy", "qz", "qw",
                             "finger_n_x_mm", "finger_n_y_mm", "finger_m_x_mm",
                             "finger_m_y_mm", "opening_mm"]
    way = [r for r in rows if r["kind"] == "waypoint"]
    assert [r["name"] for r in way] == [w["name"] for w in data["waypoints"]]
    for r, w in zip(way, data["waypoints"], strict=True):
        assert float(r["tool_x_mm"]) == pytest.approx(w["tool"]["x_mm"])
        assert float(r["finger_m_y_mm"]) == pytest.approx(w["finger_m_mm"][1])
        # The quaternion turns about z by the tool's angle: (0, 0, sin θ/2, cos θ/2).
        half = math.radians(float(r["tool_theta_deg"])) / 2
        q = [float(r[k]) for k in ("qx", "qy", "qz", "qw")]
        assert q == pytest.approx([0.0, 0.0, math.sin(half), math.cos(half)], abs=1e-6)
    assert way[-1]["t_s"] == ""  # the grasp has no time on the push
    # The profile: z = A + A sin(2π f t) (the push height defaults to the amplitude, so the
    # finger tips never go below the support), the tool moving at the speed, >= 16 samples
    # a period.
    prof = [r for r in rows if r["kind"] == "profile"]
    assert len(prof) == len(data["profile"]) > 0
    t = np.array([float(r["t_s"]) for r in prof])
    z = np.array([float(r["z_mm"]) for r in prof])
    s = np.array([float(r["travel_mm"]) for r in prof])
    # (the CSV holds 6 decimals)
    assert np.allclose(z, 0.5 + 0.5 * np.sin(2 * math.pi * 4 * t), atol=1e-5)
    assert z.min() >= 0.0
    assert np.allclose(np.diff(s) / np.diff(t), 20.0, rtol=1e-3)
    pj = np.array([[p["t_s"], p["travel_mm"], p["z_mm"]] for p in data["profile"]])
    assert np.allclose(pj[:, 2], 0.5 + 0.5 * np.sin(2 * math.pi * 4 * pj[:, 0]), atol=1e-12)
    assert np.max(np.diff(t)) <= 1 / 4 / 16 + 1e-9
    end = next(w for w in data["waypoints"] if w["name"] == "end-of-push")
    assert t[-1] == pytest.approx(end["t_s"]) and s[-1] == pytest.approx(end["travel_mm"])
    assert data["wiggle"]["amplitude_mm"] == 0.5 and data["speed_mm_s"] == 20


@pytest.mark.parametrize("extra, field", [
    (["--path", "x.txt"], "--path"),
    (["--wiggle-amplitude-mm", "1"], "--wiggle-amplitude-mm"),
    (["--path", "p.json", "--wiggle-frequency-hz", "3"], "--wiggle-amplitude-mm"),
    (["--path", "p.json", "--wiggle-amplitude-mm", "-1", "--wiggle-frequency-hz", "3"],
     "--wiggle-amplitude-mm"),
    (["--path", "p.json", "--speed-mm-s", "0"], "--speed-mm-s"),
    (["--path", "p.json", "--clearance-mm", "x"], "--clearance-mm"),
])
def test_bad_path_options(tmp_path, monkeypatch, capsys, extra, field):
    monkeypatch.chdir(tmp_path)
    part, tool, pose, unc, _ = CASES[0]
    assert main(["plan", "--analytic", "--no-verify",
                 str(PARTS / part), "--tool", str(TOOLS / tool), "--pose", pose,
                 "--uncertainty", unc, *extra]) == 2
    err = capsys.readouterr().err
    assert field in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "p.json").exists()


def test_path_refuses_to_overwrite(tmp_path, capsys):
    out = tmp_path / "p.json"
    out.write_text("mine")
    part, tool, pose, unc, _ = CASES[0]
    argv = ["plan", "--analytic", "--no-verify",
            str(PARTS / part), "--tool", str(TOOLS / tool), "--pose", pose,
            "--uncertainty", unc, "--path", str(out)]
    assert main(argv) == 2
    assert "--force" in capsys.readouterr().err and out.read_text() == "mine"
    assert main([*argv, "--force"]) == 0
    assert json.loads(out.read_text())["schema_version"] == 1


@pytest.mark.mujoco
def test_mujoco_push_ends_where_the_path_says(tmp_path):
    """Physics check: MuJoCo pushes the plan's nominal scene (frictionless fingers, so the
    rest is unique) and the part ends with its two facets on the path's end-of-push fingers."""
    from pushplan.plan_io import load_plan
    from pushplan.sim.mujoco import MujocoSettings, run_push
    from pushplan.sim.plan_scene import scene_from_plan

    case = ("paper-alpha90-row5.yaml", "paper-tool.yaml", "200,100,10", "2,2,5",
            ["--target-deg", "0", "--mu-contact", "0"])
    out, plan_file = _run(tmp_path, case)
    data = json.loads(out.read_text())
    plan = load_plan(plan_file)
    part = load_part(PARTS / case[0])
    sim = run_push(scene_from_plan(plan, part), MujocoSettings(speed=50.0))
    assert sim.success
    pose = {"x_mm": sim.final_pose.x, "y_mm": sim.final_pose.y,
            "theta_deg": math.degrees(sim.final_pose.theta)}
    assert pose["theta_deg"] == pytest.approx(data["final_pose"]["theta_deg"], abs=0.1)
    body, _ = _outline(case[0])
    final = _place(body, pose)
    end = next(w for w in data["waypoints"] if w["name"] == "end-of-push")
    for f, facet in (("n", data["n_facet"]), ("m", data["m_facet"])):
        a, b = final[facet[0]], final[facet[1]]
        p = np.array(end[f"finger_{f}_mm"])
        assert _line_dist(p, a, b) < 0.5  # MuJoCo's soft contacts: a fraction of a mm
        assert 0.0 <= _seg(p, a, b)[1] <= 1.0
