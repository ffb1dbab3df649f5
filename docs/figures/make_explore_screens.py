"""Draw docs/figures/explore-*.png: screenshots of ``pushplan explore`` in headless Chromium.

Run from the repository root: ``python docs/figures/make_explore_screens.py``. The page
is served in this process on a free port of 127.0.0.1 and opened in Debian's chromium
(selenium with chromium-driver), with the flags that keep it off the network.

- ``explore-page.png``: the whole page for Table I row 5's part and the paper's tool at
  the page's start values (pose 200 mm, 100 mm, 10°; ±2 mm, ±2 mm, ±5°; ω = 0), the
  animation paused half-way;
- ``explore-capture-map.png``: Fig. 4 with the uncertainty band at ε_θ = 10°;
- ``explore-mujoco.png``: the MuJoCo check and the downloads;
- ``explore-upload.png``: the example drawing ``examples/drawings/sheet-bracket.dxf``
  uploaded, back at ε_θ = 5°.
"""

from __future__ import annotations

import logging
import os
import shutil
import socket
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OUT = Path(__file__).resolve().parent
PART = ROOT / "examples" / "parts" / "paper-alpha90-row5.yaml"
TOOL = ROOT / "examples" / "tools" / "paper-tool.yaml"
DRAWING = ROOT / "examples" / "drawings" / "sheet-bracket.dxf"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


def _wait(predicate, timeout: float = 60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            if predicate():
                return
        except Exception:  # not on the page yet
            pass
        time.sleep(0.2)
    raise TimeoutError("the page did not show what was waited for")


def main() -> None:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.keys import Keys
    from werkzeug.serving import make_server

    from pushplan.cli.explore import example_files
    from pushplan.explore import PART_SUFFIXES, TOOL_SUFFIXES, Explorer, create_app

    os.environ.setdefault("SE_AVOID_STATS", "true")
    logging.getLogger("werkzeug").setLevel(logging.ERROR)
    explorer = Explorer(example_files(str(PART), PART.parent, PART_SUFFIXES, "PART"),
                        example_files(str(TOOL), TOOL.parent, TOOL_SUFFIXES, "--tool"))
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = make_server("127.0.0.1", port, create_app(explorer).server, threaded=True)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    profile = tempfile.mkdtemp(prefix="pushplan-screens-")
    opts = webdriver.ChromeOptions()
    opts.binary_location = "/usr/bin/chromium"
    for flag in [*FLAGS, f"--user-data-dir={profile}", "--window-size=1500,1300",
                 "--hide-scrollbars"]:
        opts.add_argument(flag)
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)
    try:
        driver.get(f"http://127.0.0.1:{port}/")
        frame = lambda: int(driver.find_element("id", "anim-frame").text or 0)  # noqa: E731
        _wait(lambda: driver.find_element("id", "anim-summary").text)
        _wait(lambda: frame() >= 20)
        driver.find_element("id", "play").click()  # pause half-way
        time.sleep(0.5)
        driver.execute_script("window.scrollTo(0, 0)")
        time.sleep(0.3)
        driver.save_screenshot(str(OUT / "explore-page.png"))
        driver.find_element("id", "mujoco").click()
        _wait(lambda: driver.find_element("id", "check-result").text.startswith("MuJoCo:"),
              timeout=120)
        driver.find_element("css selector", ".views .row:nth-child(2) > div:nth-child(2)"
                            ).screenshot(str(OUT / "explore-mujoco.png"))
        thumb = driver.find_element("css selector", "#unc-theta [role=slider]")
        for _ in range(10):  # 5° -> 10°
            thumb.send_keys(Keys.ARROW_RIGHT)
        _wait(lambda: "±10.00°" in driver.find_element("id", "plan-rows").text)
        time.sleep(1.0)
        driver.find_element("id", "capture-map").screenshot(
            str(OUT / "explore-capture-map.png"))
        if DRAWING.is_file():
            for _ in range(10):  # back to 5°
                thumb.send_keys(Keys.ARROW_LEFT)
            _wait(lambda: "±5.00°" in driver.find_element("id", "plan-rows").text)
            driver.find_element("id", "play").click()  # play again
            driver.find_element("css selector", "#part-upload input[type=file]").send_keys(
                str(DRAWING))
            _wait(lambda: "sheet-bracket" in driver.find_element("id", "part-info").text
                  and driver.find_element("id", "anim-summary").text)
            _wait(lambda: frame() >= 30)
            driver.find_element("id", "play").click()
            driver.execute_script("window.scrollTo(0, 0)")
            time.sleep(0.5)
            driver.save_screenshot(str(OUT / "explore-upload.png"))
    finally:
        driver.quit()
        server.shutdown()
        explorer.close()
        shutil.rmtree(profile, ignore_errors=True)
    for p in sorted(OUT.glob("explore-*.png")):
        print(p.relative_to(ROOT))


if __name__ == "__main__":
    main()
