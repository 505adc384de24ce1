"""``load_run``: a finished (or checkpointed) run, ready to be evaluated.

Evaluation builds a fresh world and fresh trees, loads every brain from the run's latest
checkpoint (or a given one) and runs them without learning, greedy (``deterministic``) or
sampling from the policies, each copy's actions from its episode's own noise stream
(``episode_seeds``), so a stochastic evaluation too plays every episode alike at any copy
count; ``mdrlbt.evaluate`` counts the episodes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mdrlbt.learning.checkpoints import latest_checkpoint, read_checkpoint, restore_brains
from mdrlbt.learning.session import Session
from mdrlbt.rl.errors import CheckpointError
from mdrlbt.sim.episode_seeds import EpisodeActionNoise
from mdrlbt.training.run_dir import read_config
from mdrlbt.training.setup import prepare, run_task_file, start_session


@dataclass(frozen=True)
class TrainedRun:
    run_dir: Path
    config: dict[str, Any]
    tree_path: Path
    checkpoint: Path

    def session(
        self, n_envs: int, seed: int, deterministic: bool = True, acting: Any = None
    ) -> Session:
        """A session whose brains act from the trained weights and never learn (through
        ``acting(name, brain)`` when given: ``mdrlbt.evaluate.ActingFactory``)."""
        prepared = prepare(self.tree_path, n_envs, seed, run_task_file(self.config))
        session = start_session(prepared, seed)
        restore_brains(read_checkpoint(self.checkpoint), session.brains, self.checkpoint, False)
        world = prepared.sim.world
        for index, (name, brain) in enumerate(session.brains.items()):
            if acting is not None:
                brain.learner = acting(name, brain)
            brain.learning = False
            brain.deterministic = deterministic
            brain.action_noise = EpisodeActionNoise(world, index).rows
        return session

    def prepared_run(
        self, envs: int, seed: int, deterministic: bool = True, acting: Any = None
    ) -> Any:
        """The run as ``mdrlbt.evaluate`` measures trees: a ``PreparedRun`` whose loop ticks
        with the learning ``ControlLoop`` (brains answer, never learn)."""
        from mdrlbt.evaluate import EvalLoop, PreparedRun

        session = self.session(envs, seed, deterministic, acting)
        runner, ledger = session.runner, session.runtime.ledger

        def restart(copies: np.ndarray) -> None:
            for copy in copies.tolist():
                session.trees[copy].halt()
            ledger[copies] = 0.0

        sim = runner.world
        loop = EvalLoop(sim, runner.loop.tick, restart, runner.action_out, runner.answerers)
        # the simulated World itself, as for tree files: render draws its agent and scene
        return PreparedRun(sim.world, session.trees, loop, str(self.config["scenario"]))


def load_run(run_dir: str | Path, checkpoint: str | Path | None = None) -> TrainedRun:
    """The run in ``run_dir`` with its latest checkpoint (or ``checkpoint``)."""
    run_dir = Path(run_dir)
    config = read_config(run_dir)
    path = Path(checkpoint) if checkpoint is not None else latest_checkpoint(run_dir)
    if path is None:
        raise CheckpointError(run_dir, "holds no checkpoint (train it first)")
    return TrainedRun(run_dir, config, run_dir / config["tree_file"], path)


def load_trained(
    run_dir: str | Path,
    envs: int,
    seed: int,
    deterministic: bool = True,
    checkpoint: str | Path | None = None,
    acting: Any = None,
) -> Any:
    """What ``mdrlbt.evaluate`` calls for a run directory: its ``PreparedRun`` of ``envs``
    copies at its latest checkpoint (or ``checkpoint``), greedy by default
    (``deterministic=False`` samples from the policies), acting through ``acting``."""
    return load_run(run_dir, checkpoint).prepared_run(envs, seed, deterministic, acting)
