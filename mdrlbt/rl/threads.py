"""One BLAS thread and one torch thread for the process: numpy's small matmuls must not fight
MuJoCo's threads, and a seed must give the same run whatever the thread settings.

PPO acts with a numpy mirror of its policy (``networks.NumpyMLP``). With OpenBLAS free to use
both cores, its worker threads contend with ``mujoco.batch.Batch``'s thread pool: one small
acting matmul was measured at 95 ms instead of 1.8 ms. The CLI sets ``OPENBLAS_NUM_THREADS=1``
before numpy loads; ``limit_blas_threads`` gives the same protection to ``train()`` called from
Python.

The limit is applied once per process, not around each call: entering
``threadpoolctl.threadpool_limits`` costs ~770 us and a reused ``ThreadpoolController.limit``
~50 us here, against ~9 us for the matmul it would guard. At the matrix sizes of these
networks (tens to a few hundred rows, 64-256 units) one BLAS thread loses nothing.
"""

from __future__ import annotations

from threadpoolctl import threadpool_limits

LEARNER_THREADS = 1
"""Torch threads of every learner. A matmul split over another number of threads sums in
another order: exp2 BT_ppo with seed 0 reached 6.7 with ``OMP_NUM_THREADS=1`` and 68.9 with
two threads. Pinned, a seed gives the same checkpoints bit for bit on any machine of this
kind, whatever ``OMP_NUM_THREADS`` or ``torch.set_num_threads`` said before (a test checks
it). At these networks' batch sizes (at most a few thousand rows of 64-256 units) one thread
costs the updates little, and leaves the second core to MuJoCo's pool."""

_limited = False


def limit_blas_threads() -> None:
    """Limit every loaded BLAS library (OpenBLAS, MKL, BLIS) to one thread, once per process."""
    global _limited
    if not _limited:
        threadpool_limits(limits=1, user_api="blas")
        _limited = True


def pin_torch_threads() -> None:
    """Run torch on ``LEARNER_THREADS`` threads (intra-op), so that results do not depend on
    the caller's thread settings."""
    import torch

    if torch.get_num_threads() != LEARNER_THREADS:
        torch.set_num_threads(LEARNER_THREADS)
