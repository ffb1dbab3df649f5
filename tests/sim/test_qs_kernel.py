"""The compiled step (:mod:`pushplan.sim._qs_kernel`) against the numpy step of
:mod:`pushplan.sim._qs_step`, the reference.

Step by step: on the same inputs the two give the same contact modes and slip signs, and
contacts, geometry, warm starts and solutions equal to ``STEP_TOL`` (displacements of the
solution relative to the step length, forces in units of m g; the largest difference seen
was 2e-12). They differ only in the order of
summation.

Push by push (the same batches with ``SimSettings(compiled=False)`` and ``compiled=True``,
the latter in the batch's own loop; only the plan check takes the compiled loop that
``compiled=True`` runs for unwiggled pushes, compared push by push in
``tests/sim/test_qs_loop.py``):
the paper's nine Table I parts (``examples/parts``) pushed by their plans from corners of
the uncertainty box under a uniform and a random pressure, with and without the early stop,
Table I row 5 with μ_c = 0.3 and with a round finger, and the plan check of a part that
slips past a finger. These pushes are not chaotic: they take the same steps, end with the
same success and stop code, their final poses agree to ``POSE_TOL`` (mm, and radians for
θ; the largest differences seen were 2e-9 mm and 4e-11 rad) and their settle distances to
``SETTLE_TOL`` (mm; 2.5e-7 seen). A wiggled push is chaotic at this level: a start moved by
1e-12 rad moves the numpy step's own final orientation by up to 2e-4 rad and its settle
distance by up to 7 mm, so that there only the outcome and the final orientation to
``WIGGLE_TOL`` are compared (4e-5 rad seen).
"""

from __future__ import annotations

import copy
import math
from dataclasses import replace

import numpy as np
import pytest
from tests.conftest import EXAMPLES

from pushplan import Corner, Tool
from pushplan.geometry import Pose
from pushplan.io import load_part, load_tool
from pushplan.part import Part
from pushplan.planning import plan_push
from pushplan.reference import TABLE_I_FINGER_M, TABLE_I_FINGER_N
from pushplan.sim.corner_scene import corner_scene
from pushplan.sim.plan_scene import scene_from_plan
from pushplan.sim.pressure import pressure_family
from pushplan.sim.quasistatic import BatchOutcome, SimSettings, simulate_batch
from pushplan.sim.scene import PushScene, Wiggle
from pushplan.sim.verify import verification_poses, verify_plan

#: The solutions of one step agree to this (displacements / h, forces / (m g)).
STEP_TOL = 1e-9
#: The final poses (mm, rad) of the two steps agree to this.
POSE_TOL = 1e-6
#: The settle distances (mm) agree to this.
SETTLE_TOL = 1e-5
#: The final orientations (rad) of wiggled pushes agree to this (a tenth of a degree).
WIGGLE_TOL = math.radians(0.1)
SETTINGS = SimSettings(max_steps=4000)
ROW5 = Corner(math.radians(90.0), (39.6, 30.2))  # Table I, row 5
TOOL5 = Tool(TABLE_I_FINGER_N, TABLE_I_FINGER_M, math.radians(14.8))
PAPER_PARTS = ("paper-alpha60-row1", "paper-alpha60-row2", "paper-alpha60-row3",
               "paper-alpha90-row4", "paper-alpha90-row5", "paper-alpha90-row6",
               "paper-alpha120-row7", "paper-alpha120-row8", "paper-alpha120-row9")


def _both(scenes: list[PushScene], stop_early: bool = False,
          ) -> tuple[BatchOutcome, BatchOutcome]:
    from pushplan.sim import _qs_batch

    ref = simulate_batch(scenes, replace(SETTINGS, compiled=False), stop_early=stop_early)
    # The compiled step in the batch's own loop (the compiled loop: test_qs_loop.py).
    fast = _qs_batch._run(scenes, replace(SETTINGS, compiled=True), True, stop_early,
                          loop=False)
    return ref, fast


def _assert_agree(ref: BatchOutcome, fast: BatchOutcome) -> None:
    assert np.array_equal(ref.success, fast.success)
    assert np.array_equal(ref.stopped, fast.stopped)
    assert np.array_equal(ref.steps, fast.steps)
    assert np.abs(ref.final_pose - fast.final_pose).max() < POSE_TOL
    both = np.isfinite(ref.settle_distance)
    assert np.array_equal(both, np.isfinite(fast.settle_distance))
    if both.any():
        gap = np.abs(ref.settle_distance[both] - fast.settle_distance[both]).max()
        assert gap < SETTLE_TOL


def _plan_scenes() -> list[PushScene]:
    """Each paper part's plan, pushed from four corners of its uncertainty box under a
    uniform and a random pressure."""
    tool = load_tool(EXAMPLES / "tools" / "paper-tool.yaml").tool
    unc = (1.0, 1.0, math.radians(3.0))
    scenes = []
    for name in PAPER_PARTS:
        part = load_part(EXAMPLES / "parts" / f"{name}.yaml")
        plan = plan_push(part, tool, (0, 0, 0), unc)
        assert plan.ok, name
        # As far as the capture sets push, 4 (ρ + spread), not the plan's bound (which
        # grows with the stage-3 interval the plan's guarantee is checked over).
        spread = float(np.hypot(*(np.asarray(plan.finger_m) - np.asarray(plan.finger_n))))
        base = replace(scene_from_plan(plan, part),
                       corner_index=part.corner(plan.corner_index, plan.finger_radius).index,
                       push_distance=4.0 * (part.radius() + spread))
        for pr in pressure_family(("uniform", "random-3"), part.outline, part.com):
            for q in verification_poses(plan, 0)[::2]:
                scenes.append(replace(base, pressure=pr, part_pose=Pose(*map(float, q))))
    return scenes


@pytest.mark.parametrize("stop_early", [False, True])
def test_paper_parts_push_alike(stop_early: bool) -> None:
    ref, fast = _both(_plan_scenes(), stop_early)
    assert ref.success.all()
    _assert_agree(ref, fast)


def _friction_round_and_wiggle() -> tuple[list[PushScene], list[PushScene]]:
    """Pushes of Table I row 5: three with μ_c = 0.3 under random pressures and one by a
    round finger; and two wiggled ones with μ_c = 0.3."""
    starts = np.radians([22.0, 35.0, 48.0])
    plain = [corner_scene(ROW5, TOOL5, float(t), push_distance=250.0, mu_contact=0.3,
                          pressure="random", seed=k) for k, t in enumerate(starts)]
    plain.append(corner_scene(ROW5, TOOL5, math.radians(35.0), push_distance=400.0,
                              finger_radius=2.0))
    wiggle = Wiggle(amplitude=2.0, frequency=1.0)
    wiggled = [corner_scene(ROW5, TOOL5, float(t), push_distance=300.0, mu_contact=0.3,
                            wiggle=wiggle) for t in starts[:2]]
    return plain, wiggled


def test_every_step_alike(monkeypatch: pytest.MonkeyPatch) -> None:
    # Each step of the numpy run also done by the compiled step on the same inputs: the
    # contacts at the start, the geometry at zero displacement, the warm start and the
    # solve.
    from pushplan.sim import _qs_batch, _qs_contact, _qs_kernel, _qs_step

    worst = {"contacts": 0.0, "geometry": 0.0, "start": 0.0, "solve": 0.0}
    rows = [0]

    def note(key: str, diff: float) -> None:
        worst[key] = max(worst[key], diff)

    def contacts(b: object, idx: np.ndarray, c: np.ndarray, th: np.ndarray,
                 travel: np.ndarray) -> _qs_contact._Contacts:
        out = _qs_contact._contacts(b, idx, c, th, travel)  # type: ignore[arg-type]
        gap, nrm = _qs_kernel.start_contacts(b, idx, c, th, travel)  # type: ignore[arg-type]
        note("contacts", max(float(np.max(np.abs(gap - out.gap))),
                             float(np.max(np.abs(nrm - out.n)))))
        return out

    def start(st: _qs_step._Step, x: np.ndarray, mode: np.ndarray, fresh: np.ndarray,
              ) -> None:
        twin = copy.copy(st)
        _qs_kernel.step_geometry(twin)
        for key in ("nx", "ny", "a2", "t2", "b", "e", "g0", "g1", "g2"):
            note("geometry", float(np.max(np.abs(getattr(twin, key) - getattr(st, key)))))
        xk = x.copy()
        _qs_step._start_guess(st, x, mode, fresh)
        _qs_kernel.start_guess(st, xk, mode, fresh)
        note("start", float(np.max(np.abs(xk - x))))

    def solve(st: _qs_step._Step, x: np.ndarray, mode: np.ndarray, sigma: np.ndarray,
              n_start: np.ndarray, cfg: SimSettings, tiny: np.ndarray,
              ) -> tuple[np.ndarray, np.ndarray]:
        xk, mk, sk = x.copy(), mode.copy(), sigma.copy()
        merit, n_end = _qs_step._solve_modes(st, x, mode, sigma, n_start, cfg, tiny)
        _, nk = _qs_kernel.solve_modes(st, _qs_kernel.pack_rows(st), xk, mk, sk,
                                       cfg.newton_iterations, cfg.mode_iterations, tiny)
        assert np.array_equal(mk, mode) and np.array_equal(sk, sigma)
        scale = np.concatenate([np.repeat(st.h[:, None], 3, axis=1), np.ones((len(x), 4))],
                               axis=1)
        note("solve", max(float(np.max(np.abs(xk - x) / scale)),
                          float(np.max(np.abs(nk - n_end)))))
        rows[0] += len(x)
        return merit, n_end

    monkeypatch.setattr(_qs_batch, "_contacts", contacts)
    monkeypatch.setattr(_qs_batch, "_start_guess", start)
    monkeypatch.setattr(_qs_batch, "_solve_modes", solve)
    plain, wiggled = _friction_round_and_wiggle()
    simulate_batch(plain + wiggled, replace(SETTINGS, compiled=False))
    assert rows[0] > 1000
    assert max(worst.values()) < STEP_TOL, worst


def test_finger_friction_and_round_fingers_push_alike() -> None:
    plain, _ = _friction_round_and_wiggle()
    ref, fast = _both(plain)
    assert ref.success.all()
    _assert_agree(ref, fast)


def test_wiggled_pushes_end_alike() -> None:
    _, wiggled = _friction_round_and_wiggle()
    ref, fast = _both(wiggled)
    assert ref.success.all() and fast.success.all()
    assert np.abs(ref.final_pose[:, 2] - fast.final_pose[:, 2]).max() < WIGGLE_TOL


def test_plan_check_verdicts_alike() -> None:
    # The part of tests/sim/test_verify.py that slips past a finger: some pushes fail.
    part = Part([(28.19, 40.3), (-55.6, 39.74), (-40.32, -14.02), (-10.65, -44.84),
                 (17.29, -24.56)], (-17.05, 3.33), name="slips")
    tool = Tool((-43.21, 0.0), (43.21, 4.24))
    plan = plan_push(part, tool, (0, 0, 0), (0.86, 1.98, math.radians(2.3)),
                     target=math.radians(19.4))
    ref = verify_plan(plan, part, settings=replace(SETTINGS, compiled=False))
    fast = verify_plan(plan, part, settings=replace(SETTINGS, compiled=True))
    assert ref.status == fast.status
    assert ref.verified is not None and fast.verified is not None
    assert ref.verified.succeeded == fast.verified.succeeded < ref.verified.pushes
    w_ref, w_fast = ref.verified.worst_error, fast.verified.worst_error  # inf: escaped
    assert w_ref == w_fast or abs(w_ref - w_fast) < POSE_TOL
    assert ref.warnings == fast.warnings
