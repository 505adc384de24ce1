"""A run directory: what was trained, with what, and where its results go.

    RUN/config.json          the resolved configuration (brains with every default filled in)
    RUN/<tree file>          a copy of the tree file as it was when training started
    RUN/checkpoints/*.pt     every brain, every ``checkpoint_every`` steps and on Ctrl-C
    RUN/metrics.csv          one row per log interval
    RUN/tensorboard/         TensorBoard event files

An existing run directory is never overwritten unless ``force`` is given; ``resume`` needs
one with a checkpoint.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

from mdrlbt.learning.checkpoints import latest_checkpoint

CONFIG_FILE = "config.json"


class RunDirError(Exception):
    """The run directory cannot be used as asked; the message says what to do instead."""


def prepare_run_dir(run_dir: Path, resume: bool, force: bool) -> Path | None:
    """Check ``run_dir`` for a new run (or for resuming); returns the checkpoint to resume."""
    if resume:
        checkpoint = latest_checkpoint(run_dir)
        if checkpoint is None:
            raise RunDirError(
                f"cannot resume {run_dir}: it holds no checkpoint (start it without --resume)"
            )
        return checkpoint
    if run_dir.exists() and any(run_dir.iterdir()):
        if not force:
            raise RunDirError(
                f"run directory {run_dir} already exists; pass --force to overwrite it "
                "or --resume to continue it"
            )
        shutil.rmtree(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    return None


def write_config(run_dir: Path, tree_path: Path, config: dict[str, Any]) -> None:
    shutil.copyfile(tree_path, run_dir / tree_path.name)
    text = json.dumps({**config, "tree_file": tree_path.name}, indent=2, sort_keys=True)
    (run_dir / CONFIG_FILE).write_text(text + "\n")


def read_config(run_dir: Path) -> dict[str, Any]:
    path = run_dir / CONFIG_FILE
    if not path.is_file():
        raise RunDirError(f"{run_dir} is not a run directory (no {CONFIG_FILE})")
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as error:
        raise RunDirError(f"{path}:{error.lineno}:{error.colno}: {error.msg}") from None
