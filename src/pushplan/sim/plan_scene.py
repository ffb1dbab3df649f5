"""The push a plan describes, as a :class:`~pushplan.sim.scene.PushScene` for the simulators.

A :class:`~pushplan.planning.PushPlan` holds the tool's start, its fingers after γ, the push
distance and μ_c; the part brings its outline and centre of mass. Every engine
(:mod:`pushplan.sim.quasistatic`, :mod:`pushplan.sim.mujoco`) takes the scene as it is.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ..errors import InputError
from .scene import PushScene, SupportPressure, Wiggle

if TYPE_CHECKING:  # pragma: no cover
    from ..part import Part
    from ..planning import PushPlan

__all__ = ["scene_from_plan", "simulated_push_distance"]


def scene_from_plan(plan: PushPlan, part: Part, *, mu_support: float = 0.3,
                    wiggle: Wiggle | None = None, pressure: SupportPressure | None = None,
                    speed: float | None = None,
                    push_distance: float | None = None) -> PushScene:
    """The nominal push of ``plan``: the part at the plan's nominal pose, the tool at its start.

    Parameters
    ----------
    plan : PushPlan
    part : Part
        The part the plan is for.
    mu_support : float
        Support friction μ_s (quasi-static results do not depend on it).
    wiggle : Wiggle or None
    pressure : SupportPressure or None
        None: uniform over the outline.
    speed : float, optional
        Tool speed (length per second); default :class:`PushScene`'s, ``SPEED_FRACTION``
        (0.1) of the part's largest extent per second, as :func:`pushplan.path.robot_path`.
        It sets the times and, with a wiggle, the travel per wiggle period.
    push_distance : float, optional
        The tool's travel; default the plan's bound.

    Returns
    -------
    PushScene
    """
    distance = plan.push_distance if push_distance is None else push_distance
    if not math.isfinite(distance) or distance <= 0:
        raise InputError("push_distance", distance, "a finite push distance > 0")
    if part.name != plan.part_name:
        raise InputError("part", part.name, f"the part the plan is for ({plan.part_name!r})")
    # The scene's mass is in kg (Part.mass is in its mass_unit; part files give grams).
    mass = part.mass_kg if math.isfinite(part.mass) else 0.1
    return PushScene(
        outline=part.outline, com=part.com, part_pose=plan.pose, finger_n=plan.finger_n,
        finger_m=plan.finger_m, tool_start=plan.tool_start, push_distance=distance,
        finger_radius=plan.finger_radius, mu_support=mu_support, mu_contact=plan.mu_contact,
        pressure=pressure, wiggle=wiggle, speed=speed, mass=mass)




def simulated_push_distance(plan: PushPlan, part: Part, *, trials: int = 200, seed: int = 0,
                            pressure: str = "random", workers: int | None = None,
                            progress: bool | None = None,
                            wiggle: Wiggle | None = None,
                            speed: float | None = None) -> tuple[PushPlan, float]:
    """The plan with its push distance from simulation: the worst case plus a margin.

    With ``wiggle`` the pushes wiggle as the robot will (a wiggled part turns on towards ϑ_f
    where friction would have stopped it, so it may need a longer push).

    Closes the paper's first open problem (§IV) numerically: ``trials`` initial poses are
    drawn from the plan's uncertainty set and pushed (own quasi-static simulator, a random
    support pressure per push by default), and the distance the tool travelled until the
    part stopped rotating is taken at its worst. The new push distance is
    ``worst · (1 + DISTANCE_MARGIN_FRACTION) + DISTANCE_MARGIN_RADIUS · ρ`` (ρ the part's
    radius; the margins of :mod:`pushplan.planning`, shared with the capture sets).

    Returns
    -------
    plan : PushPlan
        A copy with ``push_distance`` replaced.
    worst : float
        The worst simulated settle distance.
    """
    from dataclasses import replace

    from ..planning import distance_with_margin
    from .montecarlo import monte_carlo

    scene = scene_from_plan(plan, part, wiggle=wiggle, speed=speed)
    r = monte_carlo(scene, plan.uncertainty, trials=trials, seed=seed, pressure=pressure,
                    workers=workers, progress=progress)
    worst = float(r.push_distance.max)
    if not math.isfinite(worst):
        raise InputError("push_distance", worst,
                         "pushes that settle within the plan's distance bound")
    distance = distance_with_margin(worst, part.radius())
    return replace(plan.with_push_distance(distance, "monte-carlo"),
                   push_distance_bound=plan.push_distance_bound
                   if math.isfinite(plan.push_distance_bound) else plan.push_distance), worst
