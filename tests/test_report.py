"""``pushplan report``: one page per example part, opened in headless Chromium.

Each page must render without a console error, load every image (naturalWidth > 0), ask
for nothing but itself and its data: URIs, and carry the plan as JSON to download.
"""

from __future__ import annotations

import base64
import html
import json
import math
import re
from html.parser import HTMLParser
from pathlib import Path

import pytest

from pushplan.cli import main
from tests._cdp import Chromium
from tests.conftest import EXAMPLES

PARTS = sorted((EXAMPLES / "parts").glob("*.yaml"))
TOOL = EXAMPLES / "tools" / "paper-tool.yaml"
ROUND = EXAMPLES / "tools" / "round-fingers.json"


@pytest.fixture(scope="module")
def browser():
    b = Chromium()
    yield b
    b.close()


class _Refs(HTMLParser):
    """Every URL the page refers to, and its scripts."""

    def __init__(self) -> None:
        super().__init__()
        self.urls: list[tuple[str, str, str]] = []
        self.scripts = 0
        self.headings: list[str] = []
        self._h = False

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("src", "href") and v is not None:
                self.urls.append((tag, k, v))
        if tag == "script":
            self.scripts += 1
        self._h = tag == "h2"

    def handle_data(self, data):
        if self._h:
            self.headings.append(data)
            self._h = False


def _report(tmp_path: Path, part: Path, tool: Path = TOOL, extra=()) -> Path:
    out = tmp_path / f"{part.stem}.html"
    assert main(["report", "--analytic", "--no-verify",
                 str(part), "--tool", str(tool), "--pose", "100,50,0",
                 "--uncertainty", "1,1,2", "--trials", "4", "--mujoco-trials", "1",
                 "-o", str(out), *extra]) == 0
    return out


@pytest.mark.browser
@pytest.mark.parametrize("part", PARTS, ids=[p.stem for p in PARTS])
def test_report_renders_in_chromium(tmp_path, browser, part):
    out = _report(tmp_path, part)
    text = out.read_text(encoding="utf-8")
    refs = _Refs()
    refs.feed(text)
    # Self-contained: no script, no style sheet or image from elsewhere, links only inside
    # the page or data: URIs.
    assert refs.scripts == 0
    for tag, attr, url in refs.urls:
        assert url.startswith(("data:", "#")), (tag, attr, url[:60])
    assert {"The part and the tool", "The plan", "Monte Carlo simulation",
            "The plan as JSON"} <= set(refs.headings)
    assert any(h.startswith("Figures for corner") for h in refs.headings)
    browser.load(out.resolve().as_uri())
    images = browser.evaluate(
        "[...document.images].map(i => [i.complete, i.naturalWidth, i.naturalHeight, i.alt])")
    assert len(images) >= 4  # part and tool, push, Fig. 4, Fig. 8
    for complete, width, height, alt in images:
        assert complete and width > 0 and height > 0, alt
    assert browser.errors() == []
    assert all(u.startswith(("file:", "data:")) for u in browser.requests())
    # The plan to download: a data: URI holding the plan's JSON.
    href = browser.evaluate("document.querySelector('a[download]').href")
    assert href.startswith("data:application/json;base64,")
    plan = json.loads(base64.b64decode(href.split(",", 1)[1]))
    assert plan["schema_version"] == 1 and plan["part"] == part.stem
    cell = browser.evaluate(
        "[...document.querySelectorAll('table.plan tr')]"
        ".find(r => r.cells[0].textContent == 'pushed corner').cells[1].textContent")
    assert cell.startswith(f"vertex {plan['corner_index']} ")
    width = browser.evaluate("document.documentElement.scrollWidth")
    assert width <= 1100  # no horizontal scrolling at the window's width
    # The Monte Carlo table: 4 own pushes and one in MuJoCo, and the part entropy before the
    # push of a pose uniform on ±1 mm, ±1 mm, ±2° in cells of 0.1 mm, 0.1 mm, 0.1°:
    # log2(20·20·40).
    mc = browser.evaluate("[...document.querySelectorAll('table.mc tr')].map("
                          "r => [...r.cells].map(c => c.textContent))")
    head, rows = mc[0], {r[0]: dict(zip(mc[0], r, strict=True)) for r in mc[1:]}
    assert "entropy before" in head and {"quasistatic", "mujoco"} <= set(rows)
    assert rows["quasistatic"]["pushes"] == "4" and rows["mujoco"]["pushes"] == "1"
    for engine in ("quasistatic", "mujoco"):
        assert rows[engine]["entropy before"] == f"{math.log2(20 * 20 * 40):.1f} bits"
    assert len(images) >= 6  # and Fig. 11, the Monte Carlo plot


@pytest.mark.browser
def test_report_with_round_fingers_and_no_plan(tmp_path, browser):
    """A part whose uncertainty does not fit still gets its page, saying so; the command
    exits 1 (a no-plan) and the page has no robot path."""
    out = tmp_path / "r.html"
    assert main(["report", "--analytic", "--no-verify",
                 str(EXAMPLES / "parts" / "l-bracket.yaml"), "--tool", str(ROUND),
                 "--pose", "0,0,0", "--uncertainty", "20,20,40", "--trials", "4",
                 "--mujoco-trials", "1", "-o", str(out)]) == 1
    assert "No robot path: the plan is no-plan" in out.read_text()
    browser.load(out.resolve().as_uri())
    assert browser.errors() == []
    badge = browser.evaluate("document.querySelector('.badge').textContent")
    assert badge == "plan: no-plan"
    assert "tolerates" in browser.evaluate("document.querySelector('p.lead').textContent")


def test_report_refuses_to_overwrite_and_bad_options(tmp_path, capsys):
    out = tmp_path / "r.html"
    out.write_text("mine")
    part = EXAMPLES / "parts" / "paper-alpha90-row5.yaml"
    base = ["report", "--analytic", "--no-verify",
            str(part), "--tool", str(TOOL), "--pose", "0,0,0", "--uncertainty",
            "1,1,2"]
    assert main([*base, "-o", str(out)]) == 2
    assert "--force" in capsys.readouterr().err and out.read_text() == "mine"
    for bad, field in ((["--trials", "0"], "--trials"), (["--trials", "x"], "--trials"),
                       (["--seed", "-1"], "--seed"), (["--mu-contact", "-1"], "--mu-contact"),
                       (["--mujoco-trials", "-2"], "--mujoco-trials")):
        assert main([*base, "-o", str(tmp_path / "n.html"), *bad]) == 2
        err = capsys.readouterr().err
        assert field in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "n.html").exists()


# --- A plan that rests on a capture set ------------------------------------------------

ROW5 = EXAMPLES / "parts" / "paper-alpha90-row5.yaml"
#: The push the capture-set tests plan (as `pushplan report` options and in the library's
#: units): Table I row 5, target 0°, a coarse 10 mm × 10° grid, μ_c = 0.
CAPTURE_ARGS = ["--pose", "100,50,10", "--uncertainty", "1,1,3", "--target-deg", "0",
                "--resolution", "10,10", "--mu-contact", "0", "--capture-sets", "--no-verify"]


@pytest.fixture(scope="module")
def capture_plan(tmp_path_factory):
    """One capture-set plan of row 5 (its set computed once, in a cache of this module)."""
    from pushplan.io import load_part, load_tool
    from pushplan.sim.capture import CaptureCache
    from pushplan.sim.verify import plan_checked

    folder = tmp_path_factory.mktemp("capture-cache")
    part, tool = load_part(ROW5), load_tool(TOOL).tool
    plan = plan_checked(part, tool, (100.0, 50.0, math.radians(10.0)),
                        (1.0, 1.0, math.radians(3.0)), mu_contact=0.0, target=0.0,
                        clearance=5.0, resolution=(10.0, math.radians(10.0)),
                        cache=CaptureCache(folder), verify=False, paper_first=False,
                        progress=False)
    assert plan.capture.value in ("guaranteed", "simulated")
    return folder, part, tool, plan


def _captions(text):
    return [html.unescape(c) for c in re.findall(r"<figcaption>(.*?)</figcaption>", text, re.S)]


def test_a_capture_set_plan_shows_its_tiers_with_the_tier_and_scale(capture_plan):
    """The report of a plan in a capture set draws that set (read from the cache the plan
    filled, not computed again) with a caption naming the plan's tier and its scale; an
    analytic plan keeps the eqs. 2-7 figure alone."""
    from pushplan.planning import plan_push
    from pushplan.report import plan_capture_set, report_html
    from pushplan.sim.capture import CaptureCache

    folder, part, tool, plan = capture_plan
    cache = CaptureCache(folder)
    cs = plan_capture_set(plan, part, tool, resolution=(10.0, math.radians(10.0)),
                          clearance=5.0, cache=cache)
    assert (cache.hits, cache.misses) == (1, 0)
    assert cs.corner_index == plan.corner_index and cs.gamma == pytest.approx(plan.gamma)
    text = report_html(plan, part, tool, trials=2, mujoco_trials=0, capture_set=cs)
    assert 'alt="Fig. 4 capture set tiers"' in text and 'alt="Fig. 4 capture region"' in text
    tier = plan.capture.value
    scale = dict(plan.tier_scales)[tier]
    assert scale >= 1.0
    cap = next(c for c in _captions(text) if c.startswith("Fig. 4 with the capture set"))
    assert f"rests on the {tier} tier: the set fits it {scale:.2f} times over" in cap
    assert "Figs. 13 and 14" in cap  # a 90° corner
    analytic = plan_push(part, tool, (100.0, 50.0, math.radians(10.0)),
                         (1.0, 1.0, math.radians(3.0)), target=0.0)
    assert plan_capture_set(analytic, part, tool) is None
    text = report_html(analytic, part, tool, trials=2, mujoco_trials=0)
    assert "capture set tiers" not in text and 'alt="Fig. 4 capture region"' in text


def test_report_command_draws_the_capture_set_of_its_plan(capture_plan, tmp_path, monkeypatch):
    """`pushplan report --capture-sets` with the fixture's options: the page has the tiers
    figure, its PNG decodes, and the set came from the cache (no second file in it)."""
    folder, _, _, plan = capture_plan
    monkeypatch.setenv("PUSHPLAN_CACHE", str(folder))
    before = sorted(p.name for p in folder.glob("capture-*.json"))
    out = tmp_path / "r.html"
    assert main(["report", str(ROW5), "--tool", str(TOOL), *CAPTURE_ARGS, "--trials", "2",
                 "--mujoco-trials", "0", "-o", str(out)]) == 0
    assert sorted(p.name for p in folder.glob("capture-*.json")) == before
    text = out.read_text(encoding="utf-8")
    img = re.search(r'<img alt="Fig. 4 capture set tiers" src="data:image/png;base64,([^"]+)"',
                    text)
    assert img and base64.b64decode(img.group(1))[:8] == b"\x89PNG\r\n\x1a\n"
    cap = next(c for c in _captions(text) if c.startswith("Fig. 4 with the capture set"))
    assert f"rests on the {plan.capture.value} tier" in cap
