"""What the explorer page is set to: the files its pickers list, the one address it binds,
how many pushes its animation, checks and report make, the capture-set grid it looks up,
what its verdict says, and the Dash import that names the ``explore`` extra.

Lengths on the page are millimetres, angles degrees; the library works in radians.
"""

from __future__ import annotations

import math
import re
from typing import Any

from ..errors import MissingExtraError

#: The files the part picker lists and the upload takes (through ``load_part_spec``).
PART_SUFFIXES = (".yaml", ".yml", ".json", ".dxf", ".svg", ".stl", ".obj", ".ply")
#: The files the tool picker lists.
TOOL_SUFFIXES = (".yaml", ".yml", ".json")
#: The only address the page binds.
HOST = "127.0.0.1"
#: Starts the animation pushes (the nominal pose and seeded draws from the set).
ANIMATION_STARTS = 5
#: Frames of the animation (the push resampled evenly along the tool's travel).
ANIMATION_FRAMES = 40
#: MuJoCo pushes of the "check in MuJoCo" button (about a second each).
MUJOCO_TRIALS = 4
#: Own-simulator pushes of the downloaded report's Monte Carlo section.
REPORT_TRIALS = 32
#: The grid of ``pushplan capture`` (5 mm, 5°) and its clearance: a capture set stored
#: with these options is drawn on the capture map.
CAPTURE_RESOLUTION = (5.0, math.radians(5.0))
CAPTURE_CLEARANCE = 5.0
#: The simulated pushes' tool speed (mm/s, as the command line's).
SIM_SPEED = 10.0

#: What the page's plan rests on (docs/planning.md's tiers), by the plan's status.
VERDICT = {
    "ok": "analytic: the paper's stage-2 region (eqs. 2–7) holds the uncertainty set; stage "
          "3 is not proven and the plan is not checked in a simulator (pushplan plan checks "
          "it, as the button below does; the animation and the MuJoCo check push it)",
    "no-plan": "none: the paper's stage-2 region (eqs. 2–7) of no corner holds the "
               "uncertainty set; shown is the best corner, which tolerates the uncertainty "
               "scale below (pushplan plan tries the capture sets too)",
}


def _dash() -> Any:
    try:
        import dash
    except ImportError:  # pragma: no cover - the extra is installed in the tests
        raise MissingExtraError("explore", "dash") from None
    return dash


#: The characters a stored upload's or a download's file name and a table row's element id
#: keep; runs of any other are replaced.
_SAFE_NAME = re.compile(r"[^A-Za-z0-9._-]+")
