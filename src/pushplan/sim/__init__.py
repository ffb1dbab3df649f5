"""Simulation of the whole push: the own quasi-static simulator and the MuJoCo adapter.

:mod:`pushplan.sim.scene` holds the engine-neutral description of one push
(:class:`PushScene`) and of its outcome (:class:`PushOutcome`); every engine takes the one and
returns the other. :mod:`pushplan.sim.quasistatic` is the own, vectorised quasi-static
simulator, :mod:`pushplan.sim.pressure` makes support pressure distributions,
:mod:`pushplan.sim.montecarlo` runs it over an uncertainty set and
:mod:`pushplan.sim.corner_scene` builds a scene from a corner alone. The MuJoCo adapter is
imported lazily (``pushplan.sim.mujoco``).
"""

from .corner_scene import corner_polygon, corner_scene
from .montecarlo import MonteCarloResult, Quantiles, Spread, Uncertainty, monte_carlo
from .pressure import PRESSURE_KINDS, make_pressure
from .quasistatic import (
    BatchOutcome,
    SimSettings,
    initial_gaps,
    simulate_batch,
    simulate_push,
    simulate_pushes,
)
from .scene import PushOutcome, PushScene, SupportPressure, Wiggle

__all__ = [
    "PushScene",
    "PushOutcome",
    "SupportPressure",
    "Wiggle",
    "SimSettings",
    "BatchOutcome",
    "simulate_push",
    "simulate_pushes",
    "simulate_batch",
    "initial_gaps",
    "PRESSURE_KINDS",
    "make_pressure",
    "Uncertainty",
    "Spread",
    "Quantiles",
    "MonteCarloResult",
    "monte_carlo",
    "corner_scene",
    "corner_polygon",
]
