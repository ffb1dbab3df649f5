"""``pushplan explore``: the page's pieces against independent computations, its options,
and the page itself in headless Chromium (selenium with Debian's chromium-driver).

The browser tests start the command as a user would (``python -m pushplan explore``) on a
free port, load the page in a fresh headless Chromium and check: it loads without a console
error and asks nothing of any other machine; a slider move changes the plan shown to the
plan :func:`pushplan.planning.plan_push` gives for the new value; an uploaded DXF drawing
appears with its vertices and its centroid; the animation plays; the MuJoCo check reports.
"""

from __future__ import annotations

import base64
import csv
import io
import json
import math
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

import numpy as np
import pytest

from pushplan.cli import main
from pushplan.geometry import Pose
from pushplan.io import load_part_spec, load_tool
from pushplan.planning import plan_push
from tests.conftest import EXAMPLES, ROOT

PART = EXAMPLES / "parts" / "paper-alpha90-row5.yaml"
TOOL = EXAMPLES / "tools" / "paper-tool.yaml"
#: The page's start values (the defaults of pushplan.explore.create_app): mm, mm, degrees.
POSE = (200.0, 100.0, 10.0)
UNCERTAINTY = (2.0, 2.0, 5.0)
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def _plan(ethe_deg: float = UNCERTAINTY[2], mu: float | None = None, part=PART):
    spec, tool = load_part_spec(part), load_tool(TOOL)
    return plan_push(spec.part, tool.tool, (POSE[0], POSE[1], math.radians(POSE[2])),
                     (UNCERTAINTY[0], UNCERTAINTY[1], math.radians(ethe_deg)),
                     mu_contact=tool.mu_contact if mu is None else mu, target=0.0,
                     corner=spec.corner), spec.part, tool


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


# --------------------------------------------------------------------------- options


@pytest.mark.parametrize("argv, field", [
    (["--port", "0"], "--port"),
    (["--port", "70000"], "--port"),
    (["--port", "http"], "--port"),
])
def test_bad_port_exits_2_with_one_line(capsys, argv, field):
    assert main(["explore", str(PART), "--tool", str(TOOL), *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and field in err and repr(argv[1]) in err


def test_missing_part_file_exits_2_with_one_line(capsys, tmp_path):
    missing = tmp_path / "no-such-part.yaml"
    assert main(["explore", str(missing), "--tool", str(TOOL)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(missing) in err and "an existing file" in err


def test_port_in_use_exits_2_and_no_part_without_examples(capsys, tmp_path, monkeypatch):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        assert main(["explore", str(PART), "--tool", str(TOOL), "--port", str(port)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--port" in err and "a free port" in err
    monkeypatch.chdir(tmp_path)  # no examples/ folder to pick from
    assert main(["explore", "--port", "8050"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "PART" in err and "examples/parts" in err


# --------------------------------------------------------------------------- the pieces


def test_uncertainty_band_holds_every_pose_of_the_set(rng):
    """The band of Fig. 4 against brute force: poses drawn from the box, the effective
    vertex taken to the tool's frame at the start by the poses' own transforms."""
    from shapely.geometry import Point, Polygon

    from pushplan.explore import uncertainty_band

    plan, part, _ = _plan()
    bx, by = uncertainty_band(plan, part, num=401)
    band = Polygon(np.column_stack([bx, by]))
    pc = part.corner(plan.corner_index, plan.finger_radius)
    ex, ey, et = plan.uncertainty
    u = rng.uniform(-1, 1, size=(400, 3))
    u[:8] = [[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)]
    g = plan.tool_start
    inv = Pose(0, 0, -g.theta)
    worst = 0.0
    for du in u:
        p = Pose(plan.pose.x + du[0] * ex, plan.pose.y + du[1] * ey, plan.pose.theta + du[2] * et)
        world = p.apply(np.asarray([pc.effective_vertex]))[0]
        cx = inv.apply(np.asarray([world - [g.x, g.y]]))[0][0]
        vt = math.degrees(p.theta + pc.frame.theta - g.theta)
        worst = max(worst, band.exterior.distance(Point(cx, vt)) if not
                    band.contains(Point(cx, vt)) else 0.0)
    assert worst < 1e-6
    # The band is no larger than the set: the corners of the box over a fine grid of θ
    # reach its extremes across the push.
    reach = []
    for th in plan.pose.theta + np.linspace(-et, et, 401):
        for sx in (-1, 1):
            for sy in (-1, 1):
                p = Pose(plan.pose.x + sx * ex, plan.pose.y + sy * ey, th)
                world = p.apply(np.asarray([pc.effective_vertex]))[0]
                reach.append(inv.apply(np.asarray([world - [g.x, g.y]]))[0][0])
    assert min(reach) == pytest.approx(band.bounds[0], abs=1e-9)
    assert max(reach) == pytest.approx(band.bounds[2], abs=1e-9)


def test_capture_map_band_inside_region_exactly_when_the_plan_is_ok():
    """Fig. 4 on the page: for an ok plan the drawn band lies inside the drawn region;
    at ε_θ = 15° (a no-plan) part of it lies outside."""
    from shapely.geometry import Point, Polygon
    from shapely.ops import unary_union

    from pushplan.explore import Explorer

    ex = Explorer([PART], [TOOL])
    for et, inside in ((UNCERTAINTY[2], True), (15.0, False)):
        plan, _, _ = _plan(et)
        assert plan.ok is inside
        fig = ex.capture_map(str(PART), str(TOOL), plan)
        traces = {t["name"]: t for t in fig["data"]}
        reg = traces[f"capture region, μ_c = {plan.mu_contact:g} (eqs. 2–7)"]
        pieces, cur = [], []
        for x, y in zip(reg["x"], reg["y"], strict=True):
            if x is None:
                pieces.append(Polygon(cur).buffer(0))
                cur = []
            else:
                cur.append((x, y))
        region = unary_union(pieces)
        band = traces["uncertainty band"]
        pts = [Point(x, y) for x, y in zip(band["x"], band["y"], strict=True)]
        outside = [p for p in pts if not region.buffer(1e-6).contains(p)]
        assert (not outside) is inside


def test_capture_map_draws_the_capture_set_that_pushplan_capture_stored(tmp_path,
                                                                        monkeypatch):
    """A capture set stored under the options of ``pushplan capture`` (5 mm, 5°, clearance
    5) is drawn: its key is the one CaptureCache.get reads (a hit, nothing computed), and
    each tier's cells are the starts the set marks, at its grid's (C_x, ϑ0)."""
    from pushplan.capture_set import CaptureSet
    from pushplan.explore import Explorer
    from pushplan.sim.capture import CaptureCache

    monkeypatch.setenv("PUSHPLAN_CACHE", str(tmp_path))
    plan, part, tool = _plan()
    grid_x, grid_t = (-20.0, -10.0, 0.0, 10.0), (0.5, 1.0, 1.5)
    tiers = {"analytic": ((0, 1, 1, 0), (0, 1, 1, 0), (0, 0, 1, 0)),
             "guaranteed": ((0, 1, 0, 0), (0, 0, 0, 0), (0, 0, 0, 0)),
             "simulated": ((1, 1, 1, 0), (0, 1, 1, 1), (0, 0, 1, 1))}
    made = CaptureSet(
        part_name=part.name, corner_index=plan.corner_index, alpha=plan.alpha,
        gamma=plan.gamma, finger_n=plan.finger_n, finger_m=plan.finger_m,
        finger_radius=plan.finger_radius, mu_contact=plan.mu_contact, clearance=5.0,
        theta_f=plan.theta_f, vertex_x=grid_x, theta=grid_t,
        **{k: tuple(tuple(bool(b) for b in row) for row in v) for k, v in tiers.items()},
        push_distance=tuple(tuple(math.nan for _ in grid_x) for _ in grid_t),
        pressure_models=("uniform",), rest_margin=0.05, settle_tolerance=1e-3, pushes=0)
    cache = CaptureCache()
    options = {"corner": plan.corner_index, "mu_contact": tool.mu_contact,
               "resolution": (5.0, math.radians(5.0)), "clearance": 5.0}
    (tmp_path / f"capture-{cache.key(part, tool.tool, options)}.json").write_text(
        json.dumps(made.to_dict()))
    assert cache.get(part, tool.tool, **options) == made and cache.hits == 1
    fig = Explorer([PART], [TOOL]).capture_map(str(PART), str(TOOL), plan)
    drawn = {t["name"].split(" tier")[0]: set(zip(t["x"], t["y"], strict=True))
             for t in fig["data"] if " tier (" in t["name"]}
    for name, rows in tiers.items():
        want = {(grid_x[j], math.degrees(grid_t[i])) for i, row in enumerate(rows)
                for j, b in enumerate(row) if b}
        assert drawn[name] == want
        assert f"{name} tier ({len(want)} starts)" in [t["name"] for t in fig["data"]]


def _centres(trace: dict) -> np.ndarray:
    """The finger centres of the animation's finger trace: the points (point fingers) or
    the means of the two rings, split at None (round fingers), shape (2, 2)."""
    x, y = trace["x"], trace["y"]
    if None not in x:
        return np.column_stack([x, y])
    cut = x.index(None)
    rings = [np.column_stack([x[:cut], y[:cut]]), np.column_stack([x[cut + 1:], y[cut + 1:]])]
    return np.array([r[:-1].mean(axis=0) for r in rings])  # the ring repeats its first point


@pytest.mark.parametrize("part, tool", [
    (PART, TOOL),
    (EXAMPLES / "parts" / "trapezoid-plate.yaml", EXAMPLES / "tools" / "round-fingers.json"),
])
def test_animation_follows_the_tool_and_never_enters_a_finger(part, tool):
    """The animation's frames: the fingers advance along ψ in even steps to the push
    distance, the parts start at the drawn starts, and no finger ever overlaps a part by
    more than 0.05 mm (the simulator's contact condition, checked with shapely; round
    fingers: the disc, its centre at least r from the outline)."""
    from shapely.geometry import Point, Polygon

    from pushplan.explore import ANIMATION_FRAMES, push_animation

    spec, ts = load_part_spec(part), load_tool(tool)
    plan = plan_push(spec.part, ts.tool, (POSE[0], POSE[1], math.radians(POSE[2])),
                     (UNCERTAINTY[0], UNCERTAINTY[1], math.radians(UNCERTAINTY[2])),
                     mu_contact=ts.mu_contact or 0.0, target=0.0, corner=spec.corner)
    r = plan.finger_radius
    assert (r > 0) is (tool != TOOL)
    anim = push_animation(plan, spec.part, starts=3, frames=12)
    assert len(anim.frames) == 12 and ANIMATION_FRAMES >= 12
    fingers = str(len(anim.figure["data"]) - 1)
    centres = np.array([_centres(f[fingers]) for f in anim.frames])
    assert np.allclose(centres[0], plan.fingers_world(0.0), atol=1e-9)
    step = plan.push_distance / 11 * np.array([math.cos(plan.psi), math.sin(plan.psi)])
    assert np.allclose(np.diff(centres, axis=0), step, atol=1e-6)
    starts = [t for t in anim.figure["data"] if t.get("legendgroup") != "pushes"][:3]
    moving = [k for k, t in enumerate(anim.figure["data"]) if t.get("legendgroup") == "pushes"]
    assert len(moving) == 3
    holes = spec.part.holes
    for k, idx in enumerate(moving):
        assert anim.frames[0][str(idx)]["x"] == starts[k]["x"]
        for f, frame in enumerate(anim.frames):
            x, y = frame[str(idx)]["x"], frame[str(idx)]["y"]
            # The outline, then each hole after a None; a hole's centre keeps its distance
            # from the first vertex (the part moves rigidly).
            cuts = [i for i, v in enumerate(x) if v is None] + [len(x)]
            assert len(cuts) - 1 == len(holes)
            poly = Polygon(np.column_stack([x[:cuts[0]], y[:cuts[0]]]))
            v0 = np.array([x[0], y[0]])
            for (centre, radius), a, b in zip(holes, cuts[:-1], cuts[1:], strict=True):
                ring = np.column_stack([x[a + 1:b], y[a + 1:b]])[:-1]
                want = np.linalg.norm(np.asarray(centre) - spec.part.vertices[0])
                assert np.linalg.norm(ring.mean(axis=0) - v0) == pytest.approx(want, abs=1e-6)
                assert np.linalg.norm(ring - ring.mean(axis=0), axis=1) == pytest.approx(
                    radius, abs=1e-9)
            for c in centres[f]:
                p = Point(*c)
                gap = -poly.exterior.distance(p) if poly.contains(p) else poly.distance(p)
                assert gap - r > -0.05  # mm
    assert anim.summary.startswith("own simulator: 3 of 3 pushes ended")


def test_downloads_carry_the_plan(tmp_path):
    """The three downloads: the plan JSON's numbers are plan_push's for the page's values;
    the path CSV's push runs from the plan's tool start to its end; the report names the
    part and its status."""
    from pushplan._serialize import _plain
    from pushplan.explore import Explorer, downloads

    plan, part, tool = _plan()
    ex = Explorer([PART], [TOOL])
    store = {"plan": _plain(plan.to_dict()), "part": str(PART), "tool": str(TOOL)}
    name, text = downloads(ex, store, "get-plan")
    data = json.loads(text)
    assert name == "paper-alpha90-row5-plan.json"
    assert data["status"] == "ok"
    assert data["push_direction_deg"] == pytest.approx(math.degrees(plan.psi), abs=1e-9)
    assert data["tool_start_mm"][:2] == pytest.approx([plan.tool_start.x, plan.tool_start.y])
    name, text = downloads(ex, store, "get-path")
    rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith("#")]
    header, body = rows[0], rows[1:]
    assert name.endswith("-path.csv")
    col = {k: header.index(k) for k in ("name", "travel_mm", "tool_x_mm", "tool_y_mm")}
    push = {r[col["name"]]: r for r in body
            if r[col["name"]] in ("approach", "first-contact", "end-of-push")}
    assert len(push) == 3
    end = push["end-of-push"]
    assert [float(end[col["tool_x_mm"]]), float(end[col["tool_y_mm"]])] == pytest.approx(
        plan.path_end, abs=1e-5)
    assert float(end[col["travel_mm"]]) == pytest.approx(plan.push_distance, abs=1e-5)
    # Every move of the push lies on G's straight path, travel along ψ from its start.
    v = np.array([math.cos(plan.psi), math.sin(plan.psi)])
    for r in push.values():
        at = np.asarray(plan.path_start) + float(r[col["travel_mm"]]) * v
        assert [float(r[col["tool_x_mm"]]), float(r[col["tool_y_mm"]])] == pytest.approx(
            at, abs=1e-5)
    name, text = downloads(ex, store, "get-report")
    assert name.endswith("-report.html") and "paper-alpha90-row5" in text
    assert text.lstrip().startswith("<!DOCTYPE html>")


def test_upload_reads_through_load_part_spec_and_names_the_upload(tmp_path):
    from pushplan.errors import PushplanError
    from pushplan.explore import Explorer

    ex = Explorer([PART], [TOOL])
    good = "data:application/x-yaml;base64," + base64.b64encode(PART.read_bytes()).decode()
    key = ex.upload("part", "my part.yaml", good)
    assert ex.parts[key] == "my_part.yaml (uploaded)"
    assert ex.part(key).part.outline == load_part_spec(PART).part.outline
    bad = "data:text/plain;base64," + base64.b64encode(b"name: x\noutline_mm: 3\n").decode()
    with pytest.raises(PushplanError) as err:
        ex.upload("part", "broken.yaml", bad)
    assert "broken.yaml" in str(err.value) and "pushplan-explore-" not in str(err.value)
    assert "\n" not in str(err.value)
    with pytest.raises(PushplanError, match="a file ending in"):
        ex.upload("part", "notes.txt", good)
    ex.close()


def test_a_part_file_changed_on_disk_is_read_again(tmp_path):
    """Edit the part file while the page runs: the next replan plans the new outline (and
    Fig. 4's region, cached per file, is computed again: its vertex angle follows)."""
    from pushplan.explore import Explorer

    path = tmp_path / "plate.yaml"
    path.write_text("name: plate\noutline_mm: [[0, 0], [100, 0], [100, 80], [0, 80]]\n"
                    "com_mm: [40, 30]\n")
    ex = Explorer([path], [TOOL])
    args = (str(path), str(TOOL), POSE, UNCERTAINTY, 0.0, 0.0)
    first = ex.replan(*args)
    ex.capture_map(str(path), str(TOOL), first)
    assert math.degrees(first.alpha) == pytest.approx(90.0)
    # A corner of 75°: the vertex at (100, 0) moved, angle from the edges' directions.
    path.write_text("name: plate\noutline_mm: [[0, 0], [100, 0], [121.436, 80], [0, 80]]\n"
                    "com_mm: [40, 30]\ncorner: 1\n")
    os.utime(path, ns=(time.time_ns(), time.time_ns() + 10**9))
    second = ex.replan(*args)
    fig = ex.capture_map(str(path), str(TOOL), second)
    e1, e2 = np.array([121.436 - 100, 80.0]), np.array([-100.0, 0.0])
    alpha = math.degrees(math.acos(e1 @ e2 / np.linalg.norm(e1) / np.linalg.norm(e2)))
    assert second.corner_index == 1
    assert math.degrees(second.alpha) == pytest.approx(alpha, abs=1e-3)
    assert f"α = {alpha:.1f}°" in fig["layout"]["title"]["text"]


# --------------------------------------------------------------------------- the page


def _start(port: int, *extra: str) -> subprocess.Popen[str]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "pushplan", "explore", str(PART), "--tool", str(TOOL),
         "--port", str(port), *extra], cwd=ROOT, stdout=subprocess.PIPE,
        stderr=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    line = proc.stdout.readline()
    assert line == f"pushplan explore: http://127.0.0.1:{port}/ (Ctrl-C stops it)\n", (
        line + proc.stderr.read() if proc.stderr else "")
    return proc


def test_ctrl_c_stops_the_page_with_status_130():
    proc = _start(_free_port())
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 130
    assert err == "pushplan: interrupted\n"  # one line, no traceback


@pytest.fixture(scope="module")
def page():
    """The running command and a headless Chromium on its page."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    os.environ.setdefault("SE_AVOID_STATS", "true")
    port = _free_port()
    proc = _start(port)
    profile = tempfile.mkdtemp(prefix="pushplan-selenium-")
    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/bin/chromium"
    for flag in [*FLAGS, f"--user-data-dir={profile}", "--window-size=1500,1100"]:
        opts.add_argument(flag)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
    driver.set_page_load_timeout(60)
    url = f"http://127.0.0.1:{port}/"
    driver.get(url)
    try:
        yield driver, url
    finally:
        driver.quit()
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=30)
        import shutil

        shutil.rmtree(profile, ignore_errors=True)


def _wait(predicate, timeout: float = 90.0, what: str = ""):
    end = time.monotonic() + timeout
    last = None
    while time.monotonic() < end:
        try:
            last = predicate()
            if last:
                return last
        except Exception as exc:  # the element may not be there yet
            last = exc
        time.sleep(0.1)
    raise AssertionError(f"timed out waiting for {what}: {last!r}")


def _cell(driver, label: str) -> str:
    return driver.execute_script(
        "const r = [...document.querySelectorAll('#plan-rows tr')].find("
        "t => t.querySelector('th').textContent === arguments[0]);"
        "return r ? r.querySelector('td').textContent : null;", label)


def _number(text: str) -> float:
    return float(text.split()[0].lstrip("±").rstrip("°"))


@pytest.mark.browser
def test_page_loads_with_the_plan(page):
    driver, url = page
    plan, _, _ = _plan()
    _wait(lambda: _cell(driver, "status"), what="the plan table")
    assert driver.title == "pushplan explore"
    assert _cell(driver, "status") == "ok"
    assert _number(_cell(driver, "lateral margin")) == pytest.approx(plan.margin, abs=0.006)
    assert _number(_cell(driver, "push direction ψ")) == pytest.approx(
        math.degrees(plan.psi), abs=0.006)
    assert "analytic" in driver.find_element("id", "verdict").text
    assert "4 vertices" in driver.find_element("id", "part-info").text
    legend = _wait(lambda: driver.execute_script(
        "const g = document.querySelector('#capture-map .js-plotly-plot');"
        "return g && g.data ? g.data.map(t => t.name) : null;"), what="the capture map")
    assert "uncertainty band" in legend
    _quiet_and_local(driver, url)


@pytest.mark.browser
def test_animation_plays(page):
    driver, url = page

    def fingers():
        return driver.execute_script(
            "const g = document.querySelector('#animation .js-plotly-plot');"
            "return g && g.data ? JSON.stringify(g.data[g.data.length - 1].x) : null;")

    _wait(lambda: driver.find_element("id", "anim-summary").text, what="the animation")
    seen_frames = {driver.find_element("id", "anim-frame").text}
    seen_data = {fingers()}
    end = time.monotonic() + 5
    while time.monotonic() < end and (len(seen_frames) < 3 or len(seen_data) < 3):
        time.sleep(0.2)
        seen_frames.add(driver.find_element("id", "anim-frame").text)
        seen_data.add(fingers())
    assert len(seen_frames) >= 3 and len(seen_data) >= 3
    assert "pushes ended with the corner between the fingers" in driver.find_element(
        "id", "anim-summary").text
    _quiet_and_local(driver, url)


@pytest.mark.browser
@pytest.mark.mujoco
def test_mujoco_check_reports_progress_and_result(page):
    """The MuJoCo button on the start plan of Table I row 5 (Fig. 11's class does not hold
    over every orientation it may enter stage 3 at without the paper's stage-2 premise, so
    `may-fail`; its check in the own simulator passed): the progress bar counts the pushes
    and every push ends with the corner between the fingers, as that check predicts."""
    from pushplan.explore import MUJOCO_TRIALS

    driver, url = page
    _wait(lambda: _cell(driver, "part") == "paper-alpha90-row5", what="row 5's plan")
    assert _cell(driver, "guarantee (Fig. 11)") == "may-fail"
    driver.find_element("id", "mujoco").click()
    result = _wait(lambda: (t := driver.find_element("id", "check-result").text)
                   .startswith("MuJoCo:") and t, timeout=150, what="the MuJoCo result")
    assert result.startswith(f"MuJoCo: {MUJOCO_TRIALS} of {MUJOCO_TRIALS} pushes ended with "
                             "the corner between the fingers")
    assert driver.find_element("id", "check-progress").get_attribute("value") == str(
        MUJOCO_TRIALS)
    _quiet_and_local(driver, url)


@pytest.mark.browser
def test_own_simulator_check_passes_the_row5_plan(page):
    """The own-simulator check (pushplan plan's): the box's 8 corners and VERIFY_SAMPLES
    draws under every pressure of the family, the corners on each hull tripod and corner
    model, and, the plan being `may-fail` (Fig. 11 over every orientation it may enter
    stage 3 at), every pose on the disc ladder: all end as planned for row 5's plan."""
    from pushplan.io import load_part
    from pushplan.sim.pressure import PRESSURE_FAMILY, hull_tripods
    from pushplan.sim.verify import (
        CORNER_MODELS,
        CORNER_SUPPORTS,
        DISC_LADDER,
        DISC_SUPPORTS,
        VERIFY_SAMPLES,
    )

    driver, url = page
    _wait(lambda: _cell(driver, "guarantee (Fig. 11)") == "may-fail", what="row 5's plan")
    driver.find_element("id", "check-own").click()
    result = _wait(lambda: (t := driver.find_element("id", "check-result").text)
                   .startswith("own simulator") and t, timeout=150, what="the check's result")
    part = load_part(EXAMPLES / "parts" / "paper-alpha90-row5.yaml")
    # (The corner supports' discs are rungs of the ladder: pushed from every pose there.)
    corner = len(hull_tripods(part.outline, part.com)) + \
        len([m for m in CORNER_MODELS if m not in DISC_LADDER])
    n = (8 + VERIFY_SAMPLES) * (len(PRESSURE_FAMILY) + len(DISC_LADDER)) + 8 * corner
    names = ", ".join((*PRESSURE_FAMILY, CORNER_SUPPORTS, DISC_SUPPORTS))
    assert f": {n} of {n} pushes ended as planned under the support pressures {names};" \
        in result
    assert result.endswith(": passed")
    _quiet_and_local(driver, url)


@pytest.mark.browser
def test_slider_move_changes_the_plan(page):
    """One step of the ε_θ slider (arrow key: +0.5°) replans: the lateral margin shown is
    plan_push's at 5.5°, and not the one at 5°; the check of the plan before goes."""
    from selenium.webdriver.common.keys import Keys

    driver, url = page
    before, _, _ = _plan(5.0)
    after, _, _ = _plan(5.5)
    assert abs(before.margin - after.margin) > 0.01
    _wait(lambda: _cell(driver, "lateral margin"), what="the plan table")
    assert _number(_cell(driver, "lateral margin")) == pytest.approx(before.margin, abs=0.006)
    thumb = _wait(lambda: driver.find_elements("css selector", "#unc-theta [role=slider]"),
                  what="the ε_θ slider")[0]
    thumb.send_keys(Keys.ARROW_RIGHT)
    _wait(lambda: "±5.50°" in (_cell(driver, "uncertainty") or ""), what="ε_θ = 5.5°")
    _wait(lambda: abs(_number(_cell(driver, "lateral margin")) - after.margin) < 0.006,
          what="the new margin")
    assert _number(_cell(driver, "uncertainty scale")) == pytest.approx(after.scale, abs=0.006)
    # The last check was of the plan before the move: its result is gone.
    _wait(lambda: driver.find_element("id", "check-result").text == "", what="no result")
    _quiet_and_local(driver, url)


@pytest.mark.browser
def test_uploaded_dxf_appears(page, tmp_path):
    """A pentagon drawn with ezdxf (a closed LWPOLYLINE, millimetres) is uploaded: the page
    shows its five vertices and its centroid (the shoelace formula: a uniform plate)."""
    import ezdxf

    pts = [(0.0, 0.0), (90.0, 0.0), (110.0, 45.0), (50.0, 80.0), (-10.0, 40.0)]
    doc = ezdxf.new()
    doc.header["$INSUNITS"] = 4  # millimetres
    doc.modelspace().add_lwpolyline(pts, close=True)
    path = tmp_path / "pentagon-plate.dxf"
    doc.saveas(path)
    x, y = np.array(pts).T
    cross = x * np.roll(y, -1) - np.roll(x, -1) * y
    area = cross.sum() / 2
    cx = ((x + np.roll(x, -1)) * cross).sum() / (6 * area)
    cy = ((y + np.roll(y, -1)) * cross).sum() / (6 * area)
    driver, url = page
    # dcc.Upload's input comes with its script, loaded after the page.
    upload = _wait(lambda: driver.find_elements("css selector",
                                                "#part-upload input[type=file]"),
                   what="the upload field")[0]
    upload.send_keys(str(path))
    info = _wait(lambda: (t := driver.find_element("id", "part-info").text)
                 and "5 vertices" in t and t, what="the uploaded part")
    com = info.split("centre of mass (")[1].split(")")[0].split(",")
    assert [float(v) for v in com] == pytest.approx([cx, cy], abs=1e-3)
    name = load_part_spec(path).part.name
    assert info.startswith(f"{name}: 5 vertices")
    _wait(lambda: _cell(driver, "part") == name, what="the plan of the uploaded part")
    assert driver.find_element("id", "message").text == ""
    _quiet_and_local(driver, url)


def _quiet_and_local(driver, url: str) -> None:
    """Since the last call: no console message at all, and every request went to the page
    (the browser's own chrome:// pages, e.g. the new tab before the page, are no network)."""
    assert driver.get_log("browser") == []
    urls = []
    for entry in driver.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        if msg["method"] == "Network.requestWillBeSent":
            urls.append(msg["params"]["request"]["url"])
    local = (url, "data:", "blob:", "chrome:", "chrome-untrusted:", "about:")
    assert all(u.startswith(local) for u in urls), [u for u in urls if not u.startswith(local)]


@pytest.mark.browser
def test_no_console_errors_and_nothing_leaves_the_machine(page):
    """Every browser test ends with this check of its own requests and console (selenium
    hands out each log entry once); here also the page's script, link and image URLs."""
    driver, url = page
    _quiet_and_local(driver, url)
    refs = driver.execute_script(
        "return [...document.querySelectorAll('script[src], link[href], img[src]')]"
        ".map(e => e.src || e.href)")
    assert len(refs) > 5 and all(r.startswith(url) for r in refs), refs
