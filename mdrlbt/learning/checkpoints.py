"""Checkpoints of brains: weights, optimizers, normalizers, counters, random state, buffers.

A checkpoint file holds every brain of a run plus the trainer's state (JSON text), written to
a temporary file and renamed over the target (atomic on POSIX), and read back with
``torch.load(weights_only=True)``: only tensors and plain containers, nothing that runs code.
Everything a learner needs to continue exactly is saved: its ``modules()`` (networks and
optimizers), SAC's temperature, the observation normalizer, step and update counters, the
torch generator, and its buffer (a rollout buffer always; a replay buffer when
``save_replay_buffer`` is set, as in ML-Agents).
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import torch

from mdrlbt.learning.brains import Brain
from mdrlbt.rl.errors import CheckpointError

FORMAT = "mdrlbt-checkpoint/1"
COUNTERS = ("steps", "updates", "steps_since_update")
BUFFER_COLUMNS = (
    "stamp",
    "following",
    "obs",
    "next_obs",
    "actions",
    "rewards",
    "steps",
    "terminated",
    "truncated",
    "slots",
    "log_probs",
    "masks",
    "next_masks",
)


def learner_state(learner: Any, with_buffer: bool) -> dict[str, Any]:
    state: dict[str, Any] = {
        "modules": {name: part.state_dict() for name, part in learner.modules().items()},
        "normalizer": learner.normalizer.state_dict(),
        "counters": {
            name: float(getattr(learner, name)) for name in COUNTERS if hasattr(learner, name)
        },
        "generator": learner.generator.get_state(),
    }
    if hasattr(learner, "log_alpha"):
        state["log_alpha"] = learner.log_alpha.detach().clone()
    if with_buffer:
        state["buffer"] = _buffer_state(learner.buffer)
    return state


def _buffer_state(buffer: Any) -> dict[str, Any]:
    size = int(buffer.size)
    columns = {
        name: torch.from_numpy(np.array(getattr(buffer, name)[:size]))
        for name in BUFFER_COLUMNS
        if getattr(buffer, name, None) is not None
    }
    extra = {"size": size, "cursor": int(getattr(buffer, "cursor", 0))}
    if hasattr(buffer, "row_bounds"):
        extra["row_bounds"] = [int(b) for b in buffer.row_bounds]
    return {"columns": columns, **extra}


def load_learner_state(learner: Any, state: dict[str, Any], path: Path, brain: str) -> None:
    """Restore ``state`` into ``learner``; a mismatch raises ``CheckpointError``."""
    modules = learner.modules()
    saved = state.get("modules", {})
    missing = sorted(set(modules) - set(saved))
    if missing:
        raise CheckpointError(path, f"brain {brain!r} lacks {', '.join(missing)}")
    for name, part in modules.items():
        if isinstance(part, torch.nn.Module):
            _check_shapes(part, saved[name], path, f"{brain}.{name}")
    try:
        for name, part in modules.items():
            part.load_state_dict(saved[name])
        learner.normalizer.load_state_dict(state["normalizer"])
        if "log_alpha" in state and hasattr(learner, "log_alpha"):
            with torch.no_grad():
                learner.log_alpha.copy_(state["log_alpha"])
    except (RuntimeError, ValueError, KeyError) as error:
        first_line = str(error).strip().splitlines()[0] if str(error).strip() else repr(error)
        raise CheckpointError(
            path, f"brain {brain!r} does not fit this tree's brain ({first_line})"
        ) from None
    for name, value in state.get("counters", {}).items():
        current = getattr(learner, name)
        setattr(learner, name, type(current)(value))
    if "generator" in state:
        learner.generator.set_state(state["generator"])
    if "buffer" in state:
        _load_buffer(learner.buffer, state["buffer"])


def _check_shapes(module: torch.nn.Module, saved: Any, path: Path, label: str) -> None:
    """Name the first tensor whose shape differs (a brain trained with other sizes)."""
    if not isinstance(saved, dict):
        raise CheckpointError(path, f"{label} is not a set of weights")
    for key, here in module.state_dict().items():
        there = saved.get(key)
        if not isinstance(there, torch.Tensor):
            raise CheckpointError(path, f"{label} has no {key}")
        if tuple(there.shape) != tuple(here.shape):
            raise CheckpointError(
                path,
                f"{label}.{key} has shape {tuple(there.shape)} there but "
                f"{tuple(here.shape)} in this tree (observations, actions or "
                "network_settings differ)",
            )


def _load_buffer(buffer: Any, state: dict[str, Any]) -> None:
    size = int(state["size"])
    for name, values in state["columns"].items():
        getattr(buffer, name)[:size] = values.numpy()
    buffer.size = size
    if hasattr(buffer, "cursor"):
        buffer.cursor = int(state["cursor"])
    if "row_bounds" in state:
        buffer.row_bounds = list(state["row_bounds"])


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
    trained_with = state.get("algorithm")
    if isinstance(trained_with, str) and trained_with != brain.settings.algorithm:
        raise CheckpointError(
            path,
            f"brain {source!r} there learns with {trained_with}, brain {brain.name!r} here "
            f"with {brain.settings.algorithm} (start it from a brain of the same algorithm)",
        )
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
