"""Training and loading trained runs: ``train`` (the CLI's ``mdrlbt train``) and
``load_run`` (a run with its checkpoint, ready to be evaluated)."""

from mdrlbt.training.run_dir import RunDirError
from mdrlbt.training.trained import TrainedRun, load_run
from mdrlbt.training.trainer import DEFAULT_TREE, Progress, RunResult, train

__all__ = [
    "DEFAULT_TREE",
    "Progress",
    "RunDirError",
    "RunResult",
    "TrainedRun",
    "load_run",
    "train",
]
