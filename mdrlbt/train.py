"""``mdrlbt.train``: the training entry points (see :mod:`mdrlbt.training`)."""

from mdrlbt.training import DEFAULT_TREE, Progress, RunResult, load_run, load_trained, train

__all__ = ["DEFAULT_TREE", "Progress", "RunResult", "load_run", "load_trained", "train"]
