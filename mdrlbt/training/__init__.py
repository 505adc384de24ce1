"""Training and loading trained runs: ``train`` (the CLI's ``mdrlbt train``), ``load_run``
(a run with its checkpoint) and ``load_trained`` (a run ready for ``mdrlbt.evaluate``)."""

from mdrlbt.training.run_dir import RunDirError
from mdrlbt.training.trained import TrainedRun, load_run, load_trained
from mdrlbt.training.trainer import DEFAULT_TREE, Progress, RunResult, train

__all__ = [
    "DEFAULT_TREE",
    "Progress",
    "RunDirError",
    "RunResult",
    "TrainedRun",
    "load_run",
    "load_trained",
    "train",
]
