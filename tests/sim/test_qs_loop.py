"""The compiled loop (:mod:`pushplan.sim._qs_loop`) against the batch's own loop with the
compiled step and against the numpy step (``SimSettings(compiled=False)``, the reference).

Whole pushes: the paper's nine Table I parts pushed by their plans from corners of the
uncertainty box under a uniform and a random pressure, and Table I row 5 with μ_c = 0.3
and with a round finger, with and without the early stop. The loop takes the steps of the
batch loop with the compiled step: the same stop codes, steps and records, the final
poses and settle distances equal (bitwise in the runs seen); against the numpy step the
final poses agree to ``POSE_TOL`` (mm, rad) and the settle distances to ``SETTLE_TOL``
(mm). A push's result does not depend on the other pushes of its batch, their order or
the number of threads (to ``ALONE_TOL``).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from tests.sim.test_qs_kernel import ROW5, SETTINGS, TOOL5, _friction_round_and_wiggle, _plan_scenes

from pushplan.sim import _qs_batch
from pushplan.sim._qs_model import _Batch
from pushplan.sim.corner_scene import corner_scene
from pushplan.sim.quasistatic import BatchOutcome, SimSettings
from pushplan.sim.scene import PushScene

#: The final poses (mm, rad) of the loop and of the numpy step agree to this.
POSE_TOL = 1e-6
#: Their settle distances (mm) agree to this.
SETTLE_TOL = 1e-6
#: A push alone and in a batch of others: its results agree to this.
ALONE_TOL = 1e-12


def _loop(scenes: list[PushScene], stop_early: bool, cfg: SimSettings = SETTINGS,
          record: bool = True) -> BatchOutcome:
    return _qs_batch._run(scenes, cfg, record, stop_early, loop=True)


def _batch(scenes: list[PushScene], stop_early: bool, cfg: SimSettings = SETTINGS,
           record: bool = True) -> BatchOutcome:
    return _qs_batch._run(scenes, cfg, record, stop_early, loop=False)


def _agree(a: BatchOutcome, b: BatchOutcome, pose_tol: float, settle_tol: float) -> None:
    assert np.array_equal(a.stopped, b.stopped)
    assert np.array_equal(a.success, b.success)
    assert np.abs(a.final_pose - b.final_pose).max() <= pose_tol
    fin = np.isfinite(a.settle_distance)
    assert np.array_equal(fin, np.isfinite(b.settle_distance))
    if fin.any():
        assert np.abs(a.settle_distance[fin] - b.settle_distance[fin]).max() <= settle_tol


def _same_records(a: BatchOutcome, b: BatchOutcome, tol: float) -> None:
    assert np.array_equal(a.steps, b.steps)
    assert a.poses is not None and b.poses is not None
    assert a.modes is not None and b.modes is not None
    for i in range(len(a.travel)):
        assert np.abs(a.travel[i] - b.travel[i]).max() <= tol
        assert np.abs(a.theta[i] - b.theta[i]).max() <= tol
        assert np.abs(a.poses[i] - b.poses[i]).max() <= tol
        assert np.array_equal(a.modes[i], b.modes[i])


def _row5_friction_and_round() -> list[PushScene]:
    return _friction_round_and_wiggle()[0]


@pytest.mark.parametrize("stop_early", [False, True])
@pytest.mark.parametrize("family", ["paper", "friction-round"])
def test_loop_pushes_as_the_batch_loop_and_the_numpy_step(stop_early: bool, family: str,
                                                           ) -> None:
    scenes = _plan_scenes() if family == "paper" else _row5_friction_and_round()
    loop = _loop(scenes, stop_early)
    batch = _batch(scenes, stop_early)
    ref = _batch(scenes, stop_early, replace(SETTINGS, compiled=False))
    assert ref.success.all()
    _agree(loop, batch, 1e-9, 1e-9)
    _same_records(loop, batch, 1e-9)
    _agree(loop, ref, POSE_TOL, SETTLE_TOL)
    assert np.array_equal(loop.steps, ref.steps)
    if stop_early:
        assert np.all(loop.stopped == 1)  # every one settled early


def test_a_push_does_not_depend_on_its_batch() -> None:
    scenes = _plan_scenes()[::5] + _row5_friction_and_round()
    together = _loop(scenes, True)
    backwards = _loop(scenes[::-1], True)
    for i, sc in enumerate(scenes):
        alone = _loop([sc], True)
        j = len(scenes) - 1 - i
        for other, k in ((together, i), (backwards, j)):
            assert other.stopped[k] == alone.stopped[0]
            assert other.steps[k] == alone.steps[0]
            assert np.abs(other.final_pose[k] - alone.final_pose[0]).max() <= ALONE_TOL
            assert np.abs(other.theta[k] - alone.theta[0]).max() <= ALONE_TOL
            assert abs(other.settle_distance[k] - alone.settle_distance[0]) <= ALONE_TOL


def test_a_push_does_not_depend_on_the_thread_count(monkeypatch: pytest.MonkeyPatch) -> None:
    # One thread, the threads of the machine, and one push after another (as in a worker
    # process of a pool).
    import numba

    from pushplan.sim import _qs_loop

    scenes = _plan_scenes()[::3]
    n = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = _loop(scenes, True)
    finally:
        numba.set_num_threads(n)
    many = _loop(scenes, True)
    monkeypatch.setattr(_qs_loop.multiprocessing, "parent_process", lambda: object())
    serial = _loop(scenes, True)
    for other in (many, serial):
        _agree(one, other, 0.0, 0.0)
        _same_records(one, other, 0.0)


def test_step_limit_stall_and_long_records_as_the_batch_loop() -> None:
    # The step limit (code 3) and the stall at the shortest step (code 4) end the same
    # pushes at the same step; a push of more than 256 samples is run again with room for
    # them (its records equal those of the batch loop).
    scenes = _row5_friction_and_round()
    for cfg, code in ((replace(SETTINGS, max_steps=10), 3),
                      (replace(SETTINGS, min_step=0.05, max_stalled_steps=3), 4)):
        loop, batch = _loop(scenes, True, cfg), _batch(scenes, True, cfg)
        assert (loop.stopped == code).any()
        _agree(loop, batch, 0.0, 0.0)
        _same_records(loop, batch, 0.0)
    cfg = replace(SETTINGS, max_step=0.004)
    loop, batch = _loop(scenes[:2], False, cfg), _batch(scenes[:2], False, cfg)
    assert loop.steps.max() > 300
    _agree(loop, batch, 1e-9, 1e-9)
    _same_records(loop, batch, 1e-9)


def test_escaped_pushes_stop_as_in_the_batch_loop() -> None:
    # Table I row 5 started at two places: captured, and slipping past finger M.
    scenes = [corner_scene(ROW5, TOOL5, math.radians(40.0), push_distance=300.0, vertex_x=x)
              for x in (0.0, 35.0)]
    loop, batch = _loop(scenes, True, record=False), _batch(scenes, True, record=False)
    assert loop.stopped.tolist() == [1, 2]
    assert loop.poses is None and loop.modes is None
    _agree(loop, batch, 1e-9, 1e-9)


def test_the_loop_runs_unwiggled_batches_of_the_compiled_step() -> None:
    plain, wiggled = _friction_round_and_wiggle()
    assert _qs_batch._loop_covers(_Batch(plain, SETTINGS), SETTINGS)
    assert not _qs_batch._loop_covers(_Batch(plain + wiggled[:1], SETTINGS), SETTINGS)
    numpy_step = replace(SETTINGS, compiled=False)
    assert not _qs_batch._loop_covers(_Batch(plain, numpy_step), numpy_step)
