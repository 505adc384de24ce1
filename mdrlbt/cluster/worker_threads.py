"""The threads of a process that runs on a cluster's worker: MuJoCo on the CPUs it asked
for, BLAS on one, torch on one (pinned where a learner is built, ``rl.threads``)."""

from __future__ import annotations

import os


def use_threads(sim_threads: int) -> None:
    """Step MuJoCo on ``sim_threads`` threads and limit BLAS to one, for this process."""
    from mdrlbt.sim.world import SIM_THREADS_VARIABLE

    os.environ[SIM_THREADS_VARIABLE] = str(sim_threads)
    from mdrlbt.rl.threads import limit_blas_threads

    limit_blas_threads()
