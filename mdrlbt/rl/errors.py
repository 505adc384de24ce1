"""Errors the learning layer raises; each message says what is wrong and what would be right."""

from __future__ import annotations

from pathlib import Path


class CheckpointError(Exception):
    """A checkpoint cannot be read, or does not fit the learner it is loaded into."""

    def __init__(self, path: str | Path, problem: str) -> None:
        self.path = Path(path)
        self.problem = problem
        super().__init__(f"checkpoint {self.path}: {problem}")


class TrainingDiverged(Exception):
    """A loss became NaN or infinite; training stopped before the optimizer applied it."""

    def __init__(self, loss_name: str, value: float, update: int) -> None:
        self.loss_name = loss_name
        self.value = value
        self.update = update
        super().__init__(
            f"{loss_name} loss is {value} at update {update}; training stopped before the "
            "optimizer applied it (check rewards and observations for NaN/inf, or "
            "lower the learning rate)"
        )


class TransitionError(ValueError):
    """A batch of transitions given to a learner has the wrong shape or values."""
