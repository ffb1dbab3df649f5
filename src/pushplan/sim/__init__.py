"""Simulation of the whole push: the own quasi-static simulator and the MuJoCo adapter.

:mod:`pushplan.sim.scene` holds the engine-neutral description of one push
(:class:`PushScene`) and of its outcome (:class:`PushOutcome`); every engine takes the one and
returns the other. The MuJoCo adapter is imported lazily (``pushplan.sim.mujoco``).
"""

from .scene import PushOutcome, PushScene, SupportPressure, Wiggle

__all__ = ["PushScene", "PushOutcome", "SupportPressure", "Wiggle"]
