"""One row of a sweep: a part planned with a tool and μ_c, each tier's tolerated uncertainty
(eqs. 2-7, the guaranteed and the simulated capture sets of ``docs/capture.md``) and the
Monte Carlo's success rate and part entropy.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from .catalogue import SweepTask


def _deg(x: float) -> float:
    return math.degrees(x)


def _or_none(x: float) -> float | None:
    """None for NaN (not computed), else the float."""
    return None if x is None or (isinstance(x, float) and math.isnan(x)) else float(x)


def sweep_row(task: SweepTask) -> dict[str, Any]:
    """Compute one row of a sweep: plan the part with the tool and μ_c, measure each tier's
    tolerated uncertainty at the plan's corner and run the Monte Carlo.

    The plan is :func:`pushplan.planning.plan_push`'s at the nominal pose (0, 0, 0) with
    the options' uncertainty and ψ chosen by the planner (eqs. 2-7, eq. 16 for γ): the plan
    of ``pushplan plan --analytic --no-verify``. At its corner the guaranteed capture set
    (:func:`pushplan.mechanics.robust.guaranteed_capture`, proven for every support
    pressure) and, with ``tier="simulated"``, the simulated capture set
    (:func:`pushplan.sim.capture.capture_set` under the pressure family, cached on disk)
    give ``scale_guaranteed`` and ``scale_simulated``. The Monte Carlo
    (:func:`pushplan.sim.montecarlo.monte_carlo`, one process) pushes the plan from
    ``trials`` poses drawn in the uncertainty box: ``pushplan simulate --analytic
    --no-verify``.

    Returns
    -------
    dict
        The row's computed columns (mm, degrees); :data:`SWEEP_COLUMNS` names them.
    """
    from ..planning import plan_push
    from ..sim.capture import CaptureCache, capture_set
    from ..sim.montecarlo import RESOLUTION_MM, monte_carlo
    from ..sim.plan_scene import scene_from_plan

    opt = task.options
    ex, ey, et = opt.uncertainty
    unc = (ex, ey, math.radians(et))
    part, tool, mu = task.part, task.tool, task.mu_contact
    plan = plan_push(part, tool, (0.0, 0.0, 0.0), unc, mu_contact=mu, corner=task.corner,
                     clearance=5.0)  # mm, as ``pushplan plan``
    fine = (opt.resolution[0], math.radians(opt.resolution[1]))
    coarse = (opt.sim_resolution[0], math.radians(opt.sim_resolution[1]))

    def guaranteed(k: int, window: tuple[float, float] | None) -> Any:
        # No pressure model: no simulation (the set's simulated tier is not used).
        return capture_set(part, tool, corner=k, mu_contact=mu, resolution=fine,
                           clearance=5.0, pressure_models=(), theta_window=window, workers=1,
                           progress=False)  # mm, as ``pushplan capture``

    def simulated_set(k: int, window: tuple[float, float] | None) -> Any:
        # The options of ``pushplan plan --capture-sets``: the same cache entries.
        return CaptureCache().get(part, tool, corner=k, mu_contact=mu, resolution=coarse,
                                  clearance=5.0, theta_window=window, progress=False,
                                  workers=1)

    def tier_plan(provider: Callable[[int, tuple[float, float] | None], Any]) -> Any:
        return plan_push(part, tool, (0.0, 0.0, 0.0), unc, mu_contact=mu,
                         corner=plan.corner_index, capture=provider, clearance=5.0)

    scales = dict(tier_plan(guaranteed).tier_scales)
    simulated = opt.tier == "simulated"
    tiered = tier_plan(simulated_set) if simulated else None
    row: dict[str, Any] = {
        "corner_index": plan.corner_index, "gamma_deg": _deg(plan.gamma),
        "psi_deg": _deg(plan.psi), "alpha_deg": _deg(plan.alpha),
        "theta_f_deg": _deg(plan.theta_f), "status": plan.status.value,
        "scale_analytic": plan.scale, "guarantee": plan.guarantee.value,
        "scale_guaranteed": scales.get("guaranteed", 0.0),
        "scale_simulated": dict(tiered.tier_scales).get("simulated", 0.0)
        if tiered is not None else None,
        "push_distance_mm": _or_none(plan.push_distance),
        # The simulated capture set's settle distances (the guaranteed tier has none).
        "push_distance_capture_mm": _or_none(tiered.push_distance)
        if tiered is not None and tiered.capture in ("guaranteed", "simulated") else None,
        "recommended_spread_mm": plan.recommended_spread,
    }
    best = max(("analytic", plan.scale), ("guaranteed", row["scale_guaranteed"]),
               ("simulated", row["scale_simulated"] or 0.0), key=lambda t: t[1])
    row["capture"] = best[0] if best[1] >= 1.0 else "none"
    row["tolerated_x_mm"], row["tolerated_y_mm"] = ex * best[1], ey * best[1]
    row["tolerated_theta_deg"] = et * best[1]
    if opt.trials:
        # The travel of the capture sets' pushes caps the bound (huge for a no-plan).
        spread = math.dist(plan.finger_n, plan.finger_m)
        travel = min(plan.push_distance, 4.0 * (part.radius() + spread))
        row["push_distance_mc_travel_mm"] = travel
        mc = monte_carlo(scene_from_plan(plan, part, push_distance=travel, speed=10.0),
                         plan.uncertainty,
                         trials=opt.trials,
                         seed=opt.seed, pressure=opt.pressure, workers=1, progress=False,
                         resolution=RESOLUTION_MM)
        row.update(success_rate=mc.success_rate, entropy_bits=mc.entropy_bits,
                   settled_rate=mc.settled_rate,
                   push_distance_mc_mm=_or_none(mc.push_distance.max))
    return row
