"""``load_run``: a finished (or checkpointed) run, ready to be evaluated.

Evaluation builds a fresh world and fresh trees, loads every brain from the run's latest
checkpoint (or a given one) and runs them without learning, greedy (``deterministic``) or
sampling from the policies, each copy's actions from its episode's own noise stream
(``episode_seeds``), so a stochastic evaluation too plays every episode alike at any copy
count (``run.prepare`` with ``Acting``); ``evaluation.evaluate`` counts the episodes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mdrlbt.rl.errors import CheckpointError
from mdrlbt.run.prepare import Acting, ActingFactory, PreparedRun, prepare


@dataclass(frozen=True)
class TrainedRun:
    run_dir: Path
    config: dict[str, Any]
    tree_path: Path
    checkpoint: Path

    def prepare(
        self,
        envs: int,
        seed: int,
        deterministic: bool = True,
        acting: ActingFactory | None = None,
    ) -> PreparedRun:
        """The run in a world of ``envs`` copies, its brains acting from the checkpoint
        (through ``acting(name, brain)`` when given)."""
        from mdrlbt.training.run_dir import run_task_file

        return prepare(
            self.tree_path,
            envs,
            seed,
            task_file=run_task_file(self.config),
            brains=Acting(self.checkpoint, deterministic, acting),
        )


def load_run(run_dir: str | Path, checkpoint: str | Path | None = None) -> TrainedRun:
    """The run in ``run_dir`` with its latest checkpoint (or ``checkpoint``)."""
    # checkpoints and run directories load torch: only a trained run's evaluation needs them
    from mdrlbt.learning.checkpoints import latest_checkpoint
    from mdrlbt.training.run_dir import read_config

    run_dir = Path(run_dir)
    config = read_config(run_dir)
    path = Path(checkpoint) if checkpoint is not None else latest_checkpoint(run_dir)
    if path is None:
        raise CheckpointError(run_dir, "holds no checkpoint (train it first)")
    return TrainedRun(run_dir, config, run_dir / config["tree_file"], path)
