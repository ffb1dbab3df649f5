"""The process pool of the simulators' parallel runs (:func:`~pushplan.sim.montecarlo.
simulate_parallel`, MuJoCo's :func:`~pushplan.sim._mujoco_run.run_pushes`).

forkserver where the platform has it, else spawn; never fork: a forked worker copies the
locks that other threads of the parent hold (a Dask client's, a progress bar's) and can
wait on one for ever. With either method the workers import the calling script afresh, so
a script that runs pools needs ``if __name__ == "__main__":`` (docs/montecarlo.md).
"""

from __future__ import annotations

import multiprocessing
from multiprocessing.pool import Pool


def process_pool(workers: int) -> Pool:
    """A pool of ``workers`` processes started by forkserver, else spawn."""
    methods = multiprocessing.get_all_start_methods()
    method = "forkserver" if "forkserver" in methods else "spawn"
    return multiprocessing.get_context(method).Pool(workers)
