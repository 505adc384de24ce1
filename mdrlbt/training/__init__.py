"""Training runs: ``train`` (the CLI's ``mdrlbt train``) steps the run path's episode loop
until its budget is spent, with checkpoints (``learning.checkpoints``), resuming and
``--init-from`` (``init_from``), metrics and TensorBoard (``metrics``), hints for brains that
do not improve (``hints``), training curves (``curves``) and the run directory it writes
(``run_dir``, read by evaluation too).

Layers: above ``run``; evaluation, the experiment tables and the commands call it."""

from mdrlbt.training.run_dir import RunDirError
from mdrlbt.training.trainer import DEFAULT_TREE, Progress, RunResult, train

__all__ = [
    "DEFAULT_TREE",
    "Progress",
    "RunDirError",
    "RunResult",
    "train",
]
