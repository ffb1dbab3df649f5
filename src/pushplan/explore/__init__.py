"""The explorer: a local web page to explore a push (``pushplan explore``, docs/explore.md).

A Dash app (the ``explore`` extra) over the library: pick or upload a part and a tool, set
the pose, its uncertainty, μ_c and the target ω, and see the plan of
:func:`pushplan.planning.plan_push` in the paper's stage-2 region (eqs. 2–7, Fig. 4) with
its capture map, the plan's table and warnings, an animation of the push in the own
simulator for a few starts drawn from the uncertainty set, checks in MuJoCo and in the own
simulator, and the downloads (plan JSON, robot path CSV, HTML report).

Every part, picked or uploaded, is read by :func:`pushplan.io.load_part_spec` (an upload is
first written to a temporary file with its own name and suffix), every tool by
:func:`pushplan.io.load_tool`. The page binds 127.0.0.1 only and loads nothing from the
network: Dash serves its scripts itself (``serve_locally``).

Lengths on the page are millimetres, angles degrees; the library works in radians.

The explorer lives in one module per concept, all re-exported here:

- :mod:`.settings`: what the page is set to (the pickers' suffixes, :data:`HOST`, the
  numbers of pushes, the capture-set grid, the verdicts);
- :mod:`.figures`: the capture map (:func:`capture_figure`, Fig. 4) and the animation of
  the push (:func:`push_animation`, :class:`Animation`, :func:`outcome_summary`);
- :mod:`.state`: the page's state, :class:`Explorer` (files, uploads, caches, checks);
- :mod:`.layout`: the page's style, controls and views;
- :mod:`.callbacks`: what the page does (:func:`replan_outputs`, :func:`downloads`);
- :mod:`.app`: the Dash app (:func:`create_app`);
- :mod:`.server`: serving it until Ctrl-C (:func:`serve`).
"""

from __future__ import annotations

from ..planning import uncertainty_band
from .app import create_app
from .callbacks import downloads, replan_outputs
from .figures import Animation, capture_figure, outcome_summary, push_animation
from .server import serve
from .settings import ANIMATION_FRAMES as ANIMATION_FRAMES
from .settings import ANIMATION_STARTS as ANIMATION_STARTS
from .settings import CAPTURE_CLEARANCE as CAPTURE_CLEARANCE
from .settings import CAPTURE_RESOLUTION as CAPTURE_RESOLUTION
from .settings import HOST, PART_SUFFIXES, TOOL_SUFFIXES
from .settings import MUJOCO_TRIALS as MUJOCO_TRIALS
from .settings import REPORT_TRIALS as REPORT_TRIALS
from .settings import SIM_SPEED as SIM_SPEED
from .settings import VERDICT as VERDICT
from .state import Explorer

__all__ = ["Explorer", "create_app", "serve", "uncertainty_band", "capture_figure",
           "push_animation", "outcome_summary", "replan_outputs", "downloads", "Animation",
           "PART_SUFFIXES", "TOOL_SUFFIXES", "HOST"]
