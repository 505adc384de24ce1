"""Training and loading trained runs: ``train`` (the CLI's ``mdrlbt train``) and
``load_trained`` (what evaluation uses)."""

from mdrlbt.training.run_dir import RunDirError
from mdrlbt.training.trained import Evaluation, TrainedRun, load_trained
from mdrlbt.training.trainer import DEFAULT_TREE, Progress, RunResult, train

__all__ = [
    "DEFAULT_TREE",
    "Evaluation",
    "Progress",
    "RunDirError",
    "RunResult",
    "TrainedRun",
    "load_trained",
    "train",
]
