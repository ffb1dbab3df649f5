"""Figures of the paper drawn from pushplan's results (the ``plot`` extra).

matplotlib is imported only inside these functions, so ``import pushplan`` stays light.
Every ``plot_*`` function takes a result and an optional Axes and returns the Axes.

The figures live in one module per concept, all re-exported here:

- :mod:`._common`: :func:`pyplot`, figure files (:func:`check_figure_path`,
  :func:`save_figure`), PNG bytes (:func:`figure_png`, :func:`repr_png`);
- :mod:`.stage3`: Figs. 7–10, the CoM path and height, a failing tool beside a better one,
  the rest pose;
- :mod:`.regions`: Fig. 4, the capture region, the capture set, the uncertainty set;
- :mod:`.friction`: Figs. 11–12, finger friction and wiggling;
- :mod:`.world`: the part, the tool, the push in the world, the plan's figures, the
  conventions figure;
- :mod:`.pushes`: Figs. 13–14, simulated outcomes, an animation, Monte Carlo pushes.
"""

from __future__ import annotations

from ..mechanics.stage3 import Stage3Result
from ._common import check_figure_path, figure_png, pyplot, repr_png, save_figure
from .friction import plot_friction_ambiguity, plot_wiggle_friction
from .pushes import animate_push, plot_fig13_14, plot_monte_carlo, plot_push_outcomes
from .regions import (
    paper_fig13_14_starts,
    plot_capture_region,
    plot_capture_set,
    plot_uncertainty_set,
    save_capture_figure,
)
from .stage3 import (
    plot_com_height,
    plot_com_path,
    plot_rest_pose,
    plot_stage3,
    save_stage3_figure,
)
from .world import (
    plan_figure_paths,
    plan_figures,
    plot_conventions,
    plot_part,
    plot_push_world,
    plot_tool,
    save_plan_figures,
)

__all__ = [
    "pyplot",
    "plot_com_path",
    "plot_com_height",
    "plot_stage3",
    "save_stage3_figure",
    "save_figure",
    "plot_capture_region",
    "plot_capture_set",
    "save_capture_figure",
    "paper_fig13_14_starts",
    "plot_uncertainty_set",
    "plot_push_world",
    "plot_rest_pose",
    "plot_wiggle_friction",
    "plot_monte_carlo",
    "save_plan_figures",
    "check_figure_path",
    "plan_figure_paths",
    "plan_figures",
    "plot_part",
    "plot_tool",
    "plot_conventions",
    "figure_png",
    "repr_png",
    "register_hooks",
    "plot_friction_ambiguity",
    "plot_push_outcomes",
    "plot_fig13_14",
    "animate_push",
]


def register_hooks() -> None:
    """Register the results' ``.plot()`` and ``_repr_png_`` (:mod:`pushplan._display`):
    Fig. 4 for a capture region, Fig. 8 for stage 3, Fig. 11 for the friction ambiguity and
    the push in the world for a plan."""
    from .. import _display
    from ..mechanics.friction import FrictionAmbiguity
    from ..mechanics.stage2 import CaptureRegion
    from ..planning import PushPlan

    _display.plot.register(CaptureRegion, plot_capture_region)
    _display.plot.register(Stage3Result, plot_com_height)
    _display.plot.register(FrictionAmbiguity, plot_friction_ambiguity)
    _display.plot.register(PushPlan, plot_push_world)
    _display.repr_png.register(CaptureRegion,
                               lambda region: repr_png(lambda: plot_capture_region(region)))
    _display.repr_png.register(Stage3Result, lambda r: repr_png(lambda: plot_stage3(r)))
