"""The own quasi-static simulator of the whole push (stages 1–3 and the final translation).

The part lies on a support with Coulomb friction μ_s and a pressure distribution sampled as
weighted points (conditions 2–4 of Balorda & Bajd 1994, §II); two round fingers of radius r
with Coulomb friction μ_c move along a straight line, optionally wiggling vertically
(§II-C, Fig. 12). Inertia is neglected (condition 5): at every instant the support friction
balances the contact forces.

Method (derived in ``docs/simulator.md``). Each step advances the tool by h and finds the
part's displacement Δq = (Δc_x, Δc_y, Δθ) of its CoM and orientation from the incremental,
rate-independent form of quasi-static equilibrium,

    ∇D(Δq) + Σ_k (λ_k A_k − φ_k T_k) = 0,
    D(Δq) = Σ_i μ_s w_i sqrt(|Δp_i(Δq)|² + ε²),

with the support's dissipation D (its gradient is the support friction wrench; ε = 10⁻² h
smooths the kink at a pressure point that does not move), the contact wrenches A_k (normal)
and T_k (tangent), the normal forces λ_k and the tangential forces φ_k. Each contact is in
one mode: ``none`` (λ = φ = 0), ``slide`` (A_k·Δq = b_k, the finger closes the gap exactly;
φ_k = −μ_c λ_k sign(slip), or the smooth law −μ_c λ_k s/sqrt(s² + z²) of a wiggling
finger with vertical travel z over the step) or ``stick`` (A_k·Δq = b_k and no slip). The
contact geometry is taken at the end of the step (implicit; its geometric stiffness is in
the Jacobian), the friction laws use the BDF2 velocity where the modes stay. The smooth
system is solved by Newton's method with a line search, the modes by an active-set
iteration (a complementarity problem with at most two contacts), for M pushes at once with
numpy. The step size follows the part's turning and its rate of change (see the docs).

The code lives in private modules, one per concept: the settings, the array outcome and the
pushes as arrays (``_qs_model``), the contacts and their modes (``_qs_contact``), one step's
equilibrium and its Newton solve (``_qs_step``), the early stop (``_qs_stop``), the batch's
bookkeeping (``_qs_batch``) and its outcome (``_qs_outcome``), and the compiled step
(``_qs_kernel``, ``_qs_kernel_geometry``) and loop (``_qs_loop``, ``_qs_loop_stop``); this
module keeps every public name.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..geometry import FloatArray, Pose
from ._qs_batch import _run
from ._qs_contact import CONTACT_MODES, _contacts
from ._qs_model import FAILED_MERIT as FAILED_MERIT
from ._qs_model import STOP_REASONS, BatchOutcome, SimSettings, _Batch
from ._qs_model import VERTEX_ROUNDING as VERTEX_ROUNDING
from ._qs_outcome import _window_integral as _window_integral
from ._qs_step import LINE_GROUPS as LINE_GROUPS
from ._qs_step import LINE_SEARCH as LINE_SEARCH
from ._qs_step import MERIT_TOLERANCE as MERIT_TOLERANCE
from ._qs_step import NEWTON_FINAL as NEWTON_FINAL
from ._qs_step import SUBSET_FRACTION as SUBSET_FRACTION
from ._qs_stop import ESCAPE_MARGIN as ESCAPE_MARGIN
from ._qs_stop import NONPARALLEL as NONPARALLEL
from ._qs_stop import TAIL_FRACTION as TAIL_FRACTION
from .scene import PushOutcome, PushScene

__all__ = [
    "SimSettings",
    "BatchOutcome",
    "simulate_push",
    "simulate_pushes",
    "simulate_batch",
    "initial_gaps",
    "simulate_starts",
    "CONTACT_MODES",
    "STOP_REASONS",
]


def simulate_batch(scenes: Sequence[PushScene], settings: SimSettings | None = None, *,
                   record: bool = True, stop_early: bool = False) -> BatchOutcome:
    """Simulate M pushes at once; the array form of :func:`simulate_pushes`.

    Every step of the loop advances all unfinished pushes with numpy operations over the
    pushes (no Python loop per push inside a step). Each push keeps its own step size.
    With the compiled step (``settings.compiled``, the default) and no wiggled push, the
    compiled loop runs each push from start to end instead, in parallel over the pushes,
    with the same steps (``docs/simulator.md``, "The compiled step").

    Parameters
    ----------
    scenes : sequence of PushScene
    settings : SimSettings, optional
    record : bool
        Keep each push's poses and contact modes at every step.
    stop_early : bool
        Stop each push as soon as its outcome can no longer change (see
        ``docs/simulator.md``): *settled* — both fingers in contact, the part turned less
        than ``settings.settle_tolerance`` over the last L of travel, and the bound on its
        remaining turn (the geometric tail of the last two half-L turns) is below a quarter
        of that tolerance (not for wiggling fingers); *escaped* — no finger in contact and
        neither finger's straight path meets the part any more. A stopped push's final pose
        is its pose carried on to the push distance (a settled part translated with the
        tool, an escaped one left where it is), and its records end with that pose at the
        push distance; ``success`` and ``settle_distance`` keep their meaning. Also with
        it, a step that ends with no finger in contact does not move the part (without it,
        the second-order step can carry a part on after a finger leaves it).

    Returns
    -------
    BatchOutcome

    Examples
    --------
    Table I row 5 started with its vertex at two places (x_G 0 and 35 mm): the first is
    captured, the second slips past finger M.

    >>> import math
    >>> from pushplan.sim.corner_scene import corner_scene
    >>> from pushplan import Corner, Tool
    >>> corner, tool = Corner(math.radians(90), (39.6, 30.2)), Tool((-28.5, -2.5), (29.4, -2.5))
    >>> scenes = [corner_scene(corner, tool.with_rotation(math.radians(14.8)), math.radians(40.0),
    ...                        push_distance=300.0, vertex_x=x) for x in (0.0, 35.0)]
    >>> full = simulate_batch(scenes, record=False)
    >>> fast = simulate_batch(scenes, record=False, stop_early=True)
    >>> [STOP_REASONS[k] for k in fast.stopped], fast.success.tolist()
    (['settled', 'escaped'], [True, False])
    >>> bool(np.all(fast.steps < full.steps)), full.success.tolist()
    (True, [True, False])
    >>> bool(np.degrees(np.abs(fast.final_pose[:, 2] - full.final_pose[:, 2])).max() < 0.05)
    True
    """
    return _run(scenes, settings or SimSettings(), record, stop_early)


def _mode_label(code: np.ndarray) -> str:
    return f"N:{CONTACT_MODES[int(code[0])]},M:{CONTACT_MODES[int(code[1])]}"


def simulate_pushes(scenes: Sequence[PushScene], settings: SimSettings | None = None, *,
                    record: bool = True, stop_early: bool = False) -> list[PushOutcome]:
    """Simulate several pushes at once (vectorised over the pushes) and return outcomes.

    Parameters
    ----------
    scenes : sequence of PushScene
    settings : SimSettings, optional
    record : bool
        Keep the trajectory (travel, poses, contact modes) in each outcome.
    stop_early : bool
        Stop each push once its outcome is decided (see :func:`simulate_batch`).

    Returns
    -------
    list of PushOutcome
        ``engine`` is ``"quasistatic"``.
    """
    cfg = settings or SimSettings()
    out = simulate_batch(scenes, cfg, record=record, stop_early=stop_early)
    results = []
    for i in range(len(scenes)):
        fp = out.final_pose[i]
        trav: tuple[float, ...] = ()
        poses: tuple[tuple[float, float, float], ...] = ()
        modes: tuple[str, ...] = ()
        if record and out.poses is not None and out.modes is not None:
            trav = tuple(float(v) for v in out.travel[i])
            poses = tuple((float(p[0]), float(p[1]), float(p[2])) for p in out.poses[i])
            modes = tuple(_mode_label(mc) for mc in out.modes[i])
        results.append(PushOutcome(
            engine="quasistatic", final_pose=Pose(float(fp[0]), float(fp[1]), float(fp[2])),
            success=bool(out.success[i]), settle_distance=float(out.settle_distance[i]),
            settle_tolerance=cfg.settle_tolerance, travel=trav, poses=poses,
            contact_modes=modes))
    return results


def initial_gaps(scenes: Sequence[PushScene], settings: SimSettings | None = None,
                 ) -> FloatArray:
    """The gap between each finger (N, M) and the part at the start, shape (M, 2).

    A negative gap means that the finger starts inside the part: such a start cannot occur
    and the push is not simulated meaningfully.
    """
    cfg = settings or SimSettings()
    return _start_gaps(_Batch(scenes, cfg))


def _start_gaps(b: _Batch) -> FloatArray:
    """:func:`initial_gaps` of the batch ``b``."""
    return _contacts(b, np.arange(b.m), b.c0, b.theta0, np.zeros(b.m)).gap


def simulate_starts(scenes: Sequence[PushScene], settings: SimSettings | None = None, *,
                    stop_early: bool = False) -> tuple[np.ndarray, BatchOutcome]:
    """The pushes whose fingers start outside the part (:func:`initial_gaps` >= 0),
    simulated as by :func:`simulate_batch` without records: which pushes those are (M,)
    and their outcome. The scenes' data are gathered once for both."""
    cfg = settings or SimSettings()
    b = _Batch(scenes, cfg)
    valid = np.all(_start_gaps(b) >= 0.0, axis=1)
    if valid.all():
        return valid, _run(scenes, cfg, False, stop_early, batch=b)
    run = [sc for sc, ok in zip(scenes, valid, strict=True) if ok]
    return valid, _run(run, cfg, False, stop_early)


def simulate_push(scene: PushScene, settings: SimSettings | None = None, *,
                  record: bool = True) -> PushOutcome:
    """Simulate one push (the per-push entry point, M = 1).

    Examples
    --------
    >>> import math
    >>> from pushplan.sim.corner_scene import corner_scene
    >>> from pushplan import Corner, Tool
    >>> sc = corner_scene(Corner(math.radians(90), (39.6, 30.2)),
    ...                   Tool((-28.5, -2.5), (29.4, -2.5), math.radians(14.8)),
    ...                   theta0=math.radians(40.0), push_distance=300.0)
    >>> out = simulate_push(sc)
    >>> out.success, round(math.degrees(out.final_pose.theta), 1)
    (True, 52.2)
    """
    return simulate_pushes([scene], settings, record=record)[0]
