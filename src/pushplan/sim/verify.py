"""Each plan checked in the simulator before it is handed out (``docs/planning.md``).

:func:`verify_plan` pushes the plan's part from the corners of its uncertainty box and from
a seeded sample inside it, under every model of a pressure family, with the plan's own tool
path and push distance, in the own quasi-static simulator. A push ends as planned when the
planned corner lies between the fingers, the part has settled, and its orientation is the
plan's (ϑ_f to within the tolerance; with finger friction, within the rest interval of
eq. 17). One push that does not turns an ``ok`` plan into ``no-plan``, with the reason.

:func:`plan_checked` is the whole job of ``pushplan plan``: the capture sets (cached), the
plan placed in them, and the check.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from ..errors import InputError
from ..geometry import Pose, rotate, wrap_angle
from ..mechanics.friction import friction_ambiguity
from ..mechanics.guarantee import Guarantee
from ..part import Part
from ..planning import (
    PlanStatus,
    PushPlan,
    Verification,
    default_clearance,
    distance_with_margin,
    plan_push,
)
from ..polygon import edge_distances
from ..tool import Tool
from .capture import ORIENTATION_TOLERANCE, CaptureCache, default_resolution
from .montecarlo import simulate_parallel
from .plan_cache import PlanCache
from .plan_scene import scene_from_plan
from .pressure import PRESSURE_FAMILY, hull_tripods, pressure_family
from .quasistatic import STOP_REASONS, SimSettings
from .scene import Wiggle

__all__ = ["verify_plan", "verify_plans", "verification_poses", "final_configuration",
           "plan_checked", "VERIFY_SAMPLES", "CORNER_SUPPORTS"]

#: Poses drawn from inside the uncertainty box besides its eight corners.
VERIFY_SAMPLES = 8
#: A shortened push runs this many times the check's longest settle distance (before the
#: margins of :func:`~pushplan.planning.distance_with_margin`): supports outside the check's
#: family settle later. Under the ten models ``VALIDATION_FAMILY`` had then the longest settle
#: distance of 19 verified frictionless plans was 0.63–1.71 times the check's (median 1.03;
#: ``docs/planning.md``).
SETTLE_FACTOR = 2.0
#: The supports the check pushes from the uncertainty box's 8 corners besides the hull
#: tripods (:func:`~pushplan.sim.pressure.hull_tripods`): two discs about the CoM (0.1 L
#: and 0.25 L, between ``com``'s ring and the whole face) and 24 random tripods on the
#: outline (seeds 16–39; the validation family has 11–15). ``docs/planning.md``, "The
#: corner supports".
CORNER_MODELS = ("disc-10", "disc-25") + tuple(f"tripod-{k}" for k in range(16, 40))
#: The name the check records for the corner supports (the hull tripods and
#: :data:`CORNER_MODELS`) among its pressure models.
CORNER_SUPPORTS = "corner-supports"
#: Where Fig. 11 cannot decide stage 3 (``guarantee`` ``may-fail``) the check also pushes
#: every pose of the box on discs about the CoM from 0.03 L to 0.3 L: there the outcome
#: turns on how concentrated the support is, and not monotonically (``docs/planning.md``).
DISC_LADDER = ("disc-3", "disc-5", "disc-7", "disc-10", "disc-12", "disc-15", "disc-20",
               "disc-25", "disc-30")
#: The name the check records for :data:`DISC_LADDER`.
DISC_SUPPORTS = "disc-ladder"
#: The stop code of a push that stalled at the simulator's shortest step (undecided).
STALLED = STOP_REASONS.index("stalled")


def verification_poses(plan: PushPlan, samples: int = VERIFY_SAMPLES, seed: int = 0,
                       ) -> np.ndarray:
    """The start poses of the check: the box's 8 corners, then ``samples`` seeded draws
    from inside it, shape (8 + samples, 3)."""
    ex, ey, et = plan.uncertainty
    p = plan.pose
    signs = np.array([[sx, sy, st] for sx in (-1, 1) for sy in (-1, 1) for st in (-1, 1)],
                     dtype=float)
    rng = np.random.default_rng(seed)
    inner = rng.uniform(-1.0, 1.0, size=(samples, 3))
    u = np.vstack([signs, inner]) * np.array([ex, ey, et])
    return np.asarray(np.array([p.x, p.y, p.theta]) + u)


def _allowed(plan: PushPlan, part: Part, tol: float) -> tuple[float, float]:
    """The deviations of the final orientation from the plan's that count as planned."""
    if plan.mu_contact <= 0:
        return (-tol, tol)
    pc = part.corner(plan.corner_index, plan.finger_radius)
    amb = friction_ambiguity(pc.corner, Tool(plan.finger_n, plan.finger_m), plan.mu_contact)
    lo, hi = amb.interval
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return (-tol, tol)
    return (min(lo - plan.theta_f, 0.0) - tol, max(hi - plan.theta_f, 0.0) + tol)


def final_configuration(plan: PushPlan, part: Part, final_pose: np.ndarray,
                        travelled: float) -> str:
    """Where a push ended, in words: which corner lies between the fingers, or which facet
    lies flat against both, read from the fingers' nearest edges at the end."""
    return final_configurations(plan, part, np.asarray(final_pose)[None, :], travelled)[0]


def final_configurations(plan: PushPlan, part: Part, final_poses: np.ndarray,
                         travelled: float) -> list[str]:
    """:func:`final_configuration` of pushes that all travelled ``travelled``, from their
    final poses (n, 3)."""
    q = np.asarray(final_poses, dtype=float).reshape(-1, 3)
    fingers = plan.fingers_world(travelled)  # (2, 2)
    # The fingers in each part's frame, (n, 2, 2) (Pose.inverse_apply of each pose).
    local = rotate(fingers[None, :, :] - q[:, None, :2], -q[:, 2, None])
    outline = part.vertices
    dist = edge_distances(local, outline)  # (n, 2, edges)
    k = np.argmin(dist, axis=-1)
    near = np.where(np.take_along_axis(dist, k[..., None], axis=-1)[..., 0]
                    <= plan.finger_radius + 1e-3 * part.radius(), k, -1)
    nv = len(outline)
    src = part.source_index
    out = []
    for n_edge, m_edge in near.tolist():
        if n_edge < 0 or m_edge < 0:
            out.append("a finger off the part")
        elif n_edge == m_edge:
            out.append(f"the facet from vertex {src[n_edge]} to {src[(n_edge + 1) % nv]} "
                       "flat against both fingers")
        elif m_edge == (n_edge + 1) % nv:
            out.append(f"corner {src[m_edge]} between the fingers")
        else:
            out.append(f"the fingers on edges {src[n_edge]}-{src[(n_edge + 1) % nv]} and "
                       f"{src[m_edge]}-{src[(m_edge + 1) % nv]}")
    return out


def _extra_supports(plan: PushPlan, extremes: bool) -> tuple[str, ...]:
    """The names of the supports the check adds to its family for ``plan``: the corner
    supports with ``extremes``, and the disc ladder too where Fig. 11 cannot decide."""
    if not extremes:
        return ()
    return (CORNER_SUPPORTS,) + ((DISC_SUPPORTS,) if plan.guarantee is Guarantee.MAY_FAIL
                                 else ())


def _check_scenes(plan: PushPlan, part: Part, pressure_models: tuple[str, ...], samples: int,
                  seed: int, wiggle: Wiggle | None, speed: float | None = None,
                  extremes: bool = True) -> list[Any]:
    """The pushes of a plan's check: every pose of :func:`verification_poses` under every
    pressure model, and with ``extremes`` the box's 8 corners on every support of
    :func:`~pushplan.sim.pressure.hull_tripods` and :data:`CORNER_MODELS` and, for a
    may-fail plan, every pose on :data:`DISC_LADDER` (:func:`_extra_supports`; a disc of
    both is pushed once from each pose), along the plan's tool path and push distance."""
    distance = plan.push_distance
    if not (math.isfinite(distance) and distance > 0):
        raise InputError("push_distance", distance, "a plan with a finite push distance")
    pc = part.corner(plan.corner_index, plan.finger_radius)
    base = replace(scene_from_plan(plan, part, wiggle=wiggle, speed=speed),
                   corner_index=pc.index)
    poses = verification_poses(plan, samples, seed)
    models = pressure_family(tuple(pressure_models), part.outline, part.com)
    pushes = [(model, q) for model in models for q in poses]
    extra = _extra_supports(plan, extremes)
    if CORNER_SUPPORTS in extra:
        # The corner supports, from the box's corners (the first 8 poses); a disc of the
        # ladder is pushed from every pose below, so not here.
        own = tuple(m for m in CORNER_MODELS
                    if DISC_SUPPORTS not in extra or m not in DISC_LADDER)
        corner = hull_tripods(part.outline, part.com) + \
            pressure_family(own, part.outline, part.com)
        pushes += [(model, q) for model in corner for q in poses[:8]]
    if DISC_SUPPORTS in extra:
        pushes += [(model, q) for model in pressure_family(DISC_LADDER, part.outline,
                                                            part.com) for q in poses]
    return [base.started(model, Pose(float(q[0]), float(q[1]), float(q[2])))
            for model, q in pushes]


def _judge(plan: PushPlan, part: Part, out: dict[str, Any], pressure_models: tuple[str, ...],
           samples: int, seed: int, tolerance: float, shorten: bool,
           wiggle: Wiggle | None, distance: float) -> PushPlan:
    """The plan with the outcome ``out`` of its check's pushes, pushed ``distance`` (see
    :func:`verify_plan` and :func:`_probe`)."""
    n = len(out["valid"])
    err = np.asarray(wrap_angle(out["pose"][:, 2] - plan.final_pose.theta))
    lo, hi = _allowed(plan, part, tolerance)
    landed = np.asarray(out["valid"], dtype=bool) & np.asarray(out["success"], dtype=bool)
    good = landed & np.isfinite(out["settle"]) & (err >= lo) & (err <= hi)
    worst = float(np.max(np.abs(err))) if np.all(landed) else math.inf
    settle = np.asarray(out["settle"], dtype=float)
    settle_max = float(np.max(settle)) if np.all(good) else math.nan
    ver = Verification(pushes=n, succeeded=int(np.count_nonzero(good)),
                       worst_error=worst, pressure_models=tuple(pressure_models),
                       tolerance=tolerance, seed=seed, settle_max=settle_max,
                       wiggle=None if wiggle is None else (wiggle.amplitude, wiggle.frequency))
    if ver.passed:
        checked = replace(plan, verified=ver)
        # Every push settled by settle_max, and a settled quasi-static push only moves on
        # with the fingers, so a shorter push ends the same; other supports settle later
        # (SETTLE_FACTOR), and the margins are those of the capture sets' distances
        # (DISTANCE_MARGIN_*).
        need = distance_with_margin(SETTLE_FACTOR * settle_max, part.radius())
        if shorten and plan.push_distance_source == "bound":
            if need < distance:
                checked = replace(checked.with_push_distance(need, "verification"),
                                  push_distance_bound=distance)
        elif distance > plan.push_distance and need > plan.push_distance:
            # A capture set's distance that the check's supports need longer (never
            # further than the bound the check pushed).
            checked = checked.with_push_distance(min(need, distance), "verification")
        return checked
    bad = n - ver.succeeded
    unsettled = int(np.count_nonzero(landed & ~np.isfinite(out["settle"])))
    stuck = np.asarray(out["stopped"]) == STALLED
    stalled = int(np.count_nonzero(stuck))
    family = ", ".join(m for m in pressure_models if m not in (CORNER_SUPPORTS, DISC_SUPPORTS))
    if CORNER_SUPPORTS in pressure_models:
        family += f"; {CORNER_SUPPORTS} from the corners"
    if DISC_SUPPORTS in pressure_models:
        family += f"; the {DISC_SUPPORTS}"
    why = (f"the check in the simulator failed: {bad} of {n} pushes (the "
           f"uncertainty box's corners and {samples} poses inside it, pressures "
           f"{family}) did not end as planned")
    if math.isfinite(worst):
        why += f" (worst orientation {math.degrees(worst):.2f} deg off"
        why += f", {unsettled} not settled within the push distance)" if unsettled else ")"
    else:
        ends: dict[str, int] = {}
        lost = np.flatnonzero(~landed & ~stuck & np.asarray(out["valid"], dtype=bool))
        for where in final_configurations(plan, part, out["pose"][lost], distance):
            ends[where] = ends.get(where, 0) + 1
        rests = "; ".join(f"{k} ({v})" for k, v in sorted(ends.items(), key=lambda kv: -kv[1]))
        why += f" (competing rests: {rests})" if rests else ""
    if stalled:
        why += f"; {stalled} of them undecided (stalled at the simulator's shortest step)"
    return replace(plan, verified=ver, status=PlanStatus.NO_PLAN,
                   warnings=plan.warnings + (why,))


def verify_plans(plans: list[PushPlan], parts: list[Part], *,
                 pressure_models: tuple[str, ...] = PRESSURE_FAMILY,
                 samples: int = VERIFY_SAMPLES, seed: int = 0,
                 tolerance: float = ORIENTATION_TOLERANCE,
                 settings: SimSettings | None = None, workers: int = 1,
                 shorten: bool = False, wiggle: Wiggle | None = None,
                 speed: float | None = None, extremes: bool = True) -> list[PushPlan]:
    """:func:`verify_plan` for many plans (each with its part). Plans that are not ``ok``
    come back unchanged.

    Each plan's pushes are simulated as one batch of their own, as ``pushplan plan`` checks
    a plan, so a verdict does not depend on which other plans were checked with it. (In one
    batch of all plans, a push's path depended on the others at the rounding level, and a
    rare push then crept on at the shortest step for thousands of steps while the batch
    waited: 32 plans of the soundness test took over 400 s together against 72 s one by
    one.)"""
    if samples < 0:
        raise InputError("samples", samples, "a number of samples >= 0")
    if len(plans) != len(parts):
        raise InputError("parts", len(parts), f"one part per plan ({len(plans)})")
    todo = [i for i, plan in enumerate(plans) if plan.ok]
    result = list(plans)
    cfg = settings or SimSettings()
    for i in todo:
        probe = _probe(plans[i])
        group = _check_scenes(probe, parts[i], pressure_models, samples, seed, wiggle, speed,
                              extremes)
        # The compiled loop runs every push on its own, so on one process the check is
        # one chunk (the same outcomes as two, and half the batches to set up).
        size = len(group) if workers == 1 and cfg.compiled and wiggle is None else None
        out = simulate_parallel(group, cfg, workers=workers, chunk_size=size,
                                stop_early=True)
        names = tuple(pressure_models) + _extra_supports(plans[i], extremes)
        result[i] = _judge(plans[i], parts[i], out, names, samples, seed, tolerance,
                           shorten, wiggle, probe.push_distance)
    return result


def _probe(plan: PushPlan) -> PushPlan:
    """The plan as its check pushes it: a distance from a capture set is pushed as far as
    the analytic bound (the set's settle distances are those of its own family; the check's
    supports may settle later), every other plan its own distance."""
    bound = plan.push_distance_bound
    if plan.push_distance_source == "capture-set" and math.isfinite(bound) and \
            bound > plan.push_distance:
        return plan.with_push_distance(bound, plan.push_distance_source)
    return plan


def verify_plan(plan: PushPlan, part: Part, *,
                pressure_models: tuple[str, ...] = PRESSURE_FAMILY,
                samples: int = VERIFY_SAMPLES, seed: int = 0,
                tolerance: float = ORIENTATION_TOLERANCE,
                settings: SimSettings | None = None, workers: int = 1,
                shorten: bool = False, wiggle: Wiggle | None = None,
                speed: float | None = None, extremes: bool = True) -> PushPlan:
    """The plan with its check in the simulator (:class:`~pushplan.planning.Verification`).

    Parameters
    ----------
    plan : PushPlan
    part : Part
        The part the plan is for.
    pressure_models : tuple of str
        The pressure family (:func:`pushplan.sim.pressure.pressure_family`).
    samples : int
        Poses drawn from inside the box besides its 8 corners.
    seed : int
    tolerance : float
        How far (radians) a final orientation may lie from the plan's.
    settings : SimSettings, optional
    workers : int
    wiggle : Wiggle, optional
        Push as the robot will, wiggling (§II-C): the check and the distance are then
        those of wiggled pushes.
    shorten : bool
        For a plan whose push distance is the analytic bound: push only as far as the
        checked pushes needed, with the capture sets' margins (never further than the
        bound; ``push_distance_source`` becomes ``verification``).
    speed : float, optional
        The pushes' tool speed (default: :func:`~pushplan.sim.plan_scene.scene_from_plan`'s,
        relative to the part's size).
    extremes : bool
        Also push the box's 8 corners on the corner supports: every hull tripod of
        :func:`~pushplan.sim.pressure.hull_tripods` (the part on three of its hull's
        corners) and :data:`CORNER_MODELS` (recorded as ``corner-supports`` among the
        pressure models); and for a plan whose ``guarantee`` is ``may-fail`` every pose on
        :data:`DISC_LADDER` (``disc-ladder``).

    Returns
    -------
    PushPlan
        With ``verified`` set; an ``ok`` plan whose check failed is ``no-plan``, with a
        warning that says how many pushes failed and by how much.
    """
    return verify_plans([plan], [part], pressure_models=pressure_models, samples=samples,
                        seed=seed, tolerance=tolerance, settings=settings, workers=workers,
                        shorten=shorten, wiggle=wiggle, speed=speed, extremes=extremes)[0]


def plan_checked(part: Part, tool: Tool, pose: Pose | tuple[float, float, float],
                 uncertainty: tuple[float, float, float], *, mu_contact: float = 0.0,
                 target: float | None = None, corner: int | None = None,
                 clearance: float | None = None,
                 resolution: tuple[float, float] | None = None,
                 cache: CaptureCache | None = None, capture: bool = True,
                 verify: bool = True, progress: bool | None = None,
                 paper_first: bool = True, wiggle: Wiggle | None = None,
                 speed: float | None = None, plan_cache: PlanCache | None = None,
                 **options: Any) -> PushPlan:
    """Plan a push and check it in the simulator: in the paper's region (eqs. 2–7) when a
    plan there passes the check, else in the capture sets.

    A paper-method plan that passes :func:`verify_plan` is handed out with the push
    distance its checked pushes needed (``shorten``). Otherwise the capture set of each
    candidate corner comes from ``cache`` (computed and stored when missing; default
    :class:`~pushplan.sim.capture.CaptureCache` in its default folder). ``capture=False``
    plans in the paper's region only (eqs. 2–7); ``paper_first=False`` goes to the capture
    sets at once; ``verify=False`` skips :func:`verify_plan`. Other keywords go to
    :func:`~pushplan.planning.plan_push`; ``clearance`` defaults to
    :func:`~pushplan.planning.default_clearance` of the part (for the plan and the capture
    sets alike); ``resolution`` is the capture sets' grid, default
    :func:`~pushplan.sim.capture.default_resolution` of the part (0.1 ρ × 5°); ``speed`` is
    the checked pushes' (:func:`verify_plan`). With ``plan_cache`` a plan made before from
    the same inputs by the same code is read back instead (:mod:`pushplan.sim.plan_cache`).
    """
    if clearance is None:
        clearance = default_clearance(part)
    if resolution is None:
        resolution = default_resolution(part)
    if plan_cache is not None:
        # (A pose or a wiggle is keyed by its repr, which holds every field exactly.)
        inputs = dict(pose=pose, uncertainty=uncertainty, mu_contact=mu_contact,
                      target=target, corner=corner, clearance=clearance,
                      resolution=resolution, capture=capture, verify=verify,
                      paper_first=paper_first, speed=speed, options=options, wiggle=wiggle)
        where = plan_cache.path(part, tool, inputs)
        cached = plan_cache.load(where)
        if cached is not None:
            return cached
        plan = plan_checked(part, tool, pose, uncertainty, mu_contact=mu_contact,
                            target=target, corner=corner, clearance=clearance,
                            resolution=resolution, cache=cache, capture=capture,
                            verify=verify, progress=progress, paper_first=paper_first,
                            wiggle=wiggle, speed=speed, **options)
        plan_cache.store(where, plan)
        return plan
    if capture and verify and paper_first:
        # The paper's method first: where its region holds the band and the check in the
        # simulator passes, the plan needs no capture set (minutes of simulation).
        quick = plan_push(part, tool, pose, uncertainty, mu_contact=mu_contact,
                          target=target, corner=corner, clearance=clearance, **options)
        if quick.ok:
            quick = verify_plan(quick, part, shorten=True, wiggle=wiggle, speed=speed)
            if quick.ok:
                return quick
    store = cache if cache is not None else CaptureCache()

    def provider(k: int, window: tuple[float, float] | None) -> Any:
        return store.get(part, tool, corner=k, mu_contact=mu_contact, resolution=resolution,
                         clearance=clearance, theta_window=window, progress=progress)

    plan = plan_push(part, tool, pose, uncertainty, mu_contact=mu_contact, target=target,
                     corner=corner, clearance=clearance,
                     capture=provider if capture else None, **options)
    if verify:
        plan = verify_plan(plan, part, pressure_models=plan.pressure_models or PRESSURE_FAMILY,
                           wiggle=wiggle, speed=speed)
    return plan
