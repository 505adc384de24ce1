"""One BLAS thread for the process, so numpy's small matmuls do not fight MuJoCo's threads.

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

_limited = False


def limit_blas_threads() -> None:
    """Limit every loaded BLAS library (OpenBLAS, MKL, BLIS) to one thread, once per process."""
    global _limited
    if not _limited:
        threadpool_limits(limits=1, user_api="blas")
        _limited = True
