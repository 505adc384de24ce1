"""A trained run's brains, restored from a checkpoint, for export: the run loaded as its
evaluation loads it, with one copy of its world (which also gives each observation group's
size)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mdrlbt.learning.brains import Brain


@dataclass(frozen=True)
class LoadedBrains:
    tree_path: Path
    """The run's own copy of its tree."""
    task_file: Path
    checkpoint: Path
    brains: dict[str, Brain]
    world: Any

    def group_size(self, group: str) -> int:
        return int(self.world.observation_size([group]))


def load_brains(run_dir: Path, checkpoint: Path | None = None) -> LoadedBrains:
    """The brains of the run at ``run_dir`` at its latest checkpoint (or ``checkpoint``)."""
    from mdrlbt.evaluation import load_run

    run = load_run(run_dir, checkpoint)
    prepared = run.prepare(1, 0)
    return LoadedBrains(
        run.tree_path, _task_file(run.config), run.checkpoint, prepared.brains, prepared.sim
    )


def _task_file(config: dict[str, Any]) -> Path:
    from mdrlbt.training.run_dir import run_task_file

    recorded = run_task_file(config)
    if recorded is None:
        from mdrlbt.sim.scenario_catalog import task_path

        return task_path(str(config["scenario"]))
    return recorded
