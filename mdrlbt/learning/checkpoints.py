"""Checkpoints of a run: every brain's learner state, torch's random state and the trainer's.

The one checkpoint format of the project. A checkpoint file holds every brain of a run (its
learner's state, ``rl.learner_state``, and the algorithm it learns with) plus the trainer's
state (JSON text), written to a temporary file and renamed over the target (atomic on
POSIX), and read back with ``torch.load(weights_only=True)``: only tensors and plain
containers, nothing that runs code. Resuming restores everything (``restore_brains`` with
buffers and torch's random state), so a resumed run continues exactly; evaluation restores
the weights, normalizers and counters; ``init_from`` only the weights and normalizers
(``load_weights``).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

import torch

from mdrlbt.learning.brains import Brain
from mdrlbt.rl.errors import CheckpointError
from mdrlbt.rl.learner_state import learner_state, load_learner_state

FORMAT = "mdrlbt-checkpoint/1"


def save_checkpoint(path: Path, brains: dict[str, Brain], trainer: dict[str, Any]) -> None:
    """Write every brain and the trainer's state to ``path`` atomically."""
    payload = {
        "format": FORMAT,
        "trainer": json.dumps(trainer),
        "torch_rng": torch.get_rng_state(),
        "brains": {
            name: {
                **learner_state(brain.learner, _keeps_buffer(brain)),
                "algorithm": brain.settings.algorithm,
            }
            for name, brain in brains.items()
        },
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=".", suffix=".tmp")
    try:
        with os.fdopen(handle, "wb") as out:
            torch.save(payload, out)
            out.flush()
            os.fsync(out.fileno())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def _keeps_buffer(brain: Brain) -> bool:
    if brain.settings.algorithm == "ppo":
        return True
    return bool(brain.settings.sac().save_replay_buffer)


def read_checkpoint(path: Path) -> dict[str, Any]:
    """The checkpoint's content; ``CheckpointError`` when it is missing or unreadable."""
    if not path.is_file():
        raise CheckpointError(path, "no such file")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception:  # torch raises many kinds for a damaged file; all mean the same here
        raise CheckpointError(
            path,
            "is damaged or not an mdrlbt checkpoint (choose an earlier one with --checkpoint STEP)",
        ) from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(path, f"is not an mdrlbt checkpoint (expected format {FORMAT})")
    return payload


def trainer_state(payload: dict[str, Any]) -> dict[str, Any]:
    return json.loads(payload["trainer"])


def _check_algorithm(brain: Brain, state: dict[str, Any], path: Path, source: str) -> None:
    """A brain loads only the state of a brain that learns with its algorithm."""
    trained_with = state.get("algorithm")
    if isinstance(trained_with, str) and trained_with != brain.settings.algorithm:
        raise CheckpointError(
            path,
            f"brain {source!r} there learns with {trained_with}, brain {brain.name!r} here "
            f"with {brain.settings.algorithm} (start it from a brain of the same algorithm)",
        )


def restore_brains(
    payload: dict[str, Any], brains: dict[str, Brain], path: Path, with_buffers: bool
) -> None:
    """Load every brain of the run from ``payload`` (all must be there); resuming
    (``with_buffers``) also restores torch's global random state."""
    saved = payload["brains"]
    for name, brain in brains.items():
        if name not in saved:
            valid = ", ".join(sorted(saved)) or "none"
            raise CheckpointError(path, f"has no brain {name!r} (it has: {valid})")
        _check_algorithm(brain, saved[name], path, name)
        state = (
            saved[name] if with_buffers else {k: v for k, v in saved[name].items() if k != "buffer"}
        )
        load_learner_state(brain.learner, state, path, name)
    if with_buffers and isinstance(payload.get("torch_rng"), torch.Tensor):
        torch.set_rng_state(payload["torch_rng"])


def load_weights(brain: Brain, state: dict[str, Any], path: Path, source: str) -> None:
    """``init_from``: start ``brain`` from the weights and normalizer of the saved brain
    ``source`` (its ``state`` in the checkpoint at ``path``); counters, optimizer steps and
    buffers start fresh."""
    _check_algorithm(brain, state, path, source)
    weights_only = {"modules": state["modules"], "normalizer": state["normalizer"]}
    if "log_alpha" in state:
        weights_only["log_alpha"] = state["log_alpha"]
    label = source if source == brain.name else f"{source} (for {brain.name})"
    load_learner_state(brain.learner, weights_only, path, label)


CHECKPOINT_DIR = "checkpoints"


def checkpoint_path(run_dir: Path, steps: int) -> Path:
    return run_dir / CHECKPOINT_DIR / f"step_{steps:012d}.pt"


def saved_steps(run_dir: Path) -> dict[int, Path]:
    """The run's checkpoints by step, in step order."""
    found: dict[int, Path] = {}
    for path in (run_dir / CHECKPOINT_DIR).glob("step_*.pt"):
        digits = path.stem.removeprefix("step_")
        if digits.isdigit():
            found[int(digits)] = path
    return dict(sorted(found.items()))


def latest_checkpoint(run_dir: Path) -> Path | None:
    steps = saved_steps(run_dir)
    return steps[max(steps)] if steps else None
