"""A learner's state as plain tensors and containers: what a checkpoint keeps of it.

``learner_state`` gathers everything a learner needs to continue exactly: its ``modules()``
(networks and optimizers), SAC's temperature, the observation normalizer, step and update
counters, the torch generator, and its buffer when asked (a rollout buffer always; a replay
buffer when ``save_replay_buffer`` is set, as in ML-Agents). ``load_learner_state`` puts it
back, and names the first part or tensor that does not fit. The checkpoint file of a run
(every brain plus the trainer's state) is ``mdrlbt.learning.checkpoints``.

``acting_state`` is the part ``act`` reads (the policy's weights and the normalizer): what a
rollout worker is sent before each round of collecting (``load_acting_state``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from mdrlbt.rl.errors import CheckpointError

COUNTERS = ("steps", "updates", "steps_since_update")
ACTING_MODULES = ("network", "actor")
"""The modules ``act`` runs: PPO's actor-critic network (one module with its value heads),
SAC's actor; critics, targets, optimizers and reward signals only learn."""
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
        if not isinstance(here, torch.Tensor):  # a module's extra state (RND's statistics)
            if there is None:
                raise CheckpointError(path, f"{label} has no {key}")
            continue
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


def acting_state(learner: Any) -> dict[str, Any]:
    """The weights and the normalizer that ``learner.act`` uses, as tensors."""
    modules = learner.modules()
    return {
        "modules": {name: modules[name].state_dict() for name in ACTING_MODULES if name in modules},
        "normalizer": learner.normalizer.state_dict(),
    }


def load_acting_state(learner: Any, state: dict[str, Any]) -> None:
    """Act from ``state`` (``acting_state`` of a learner of the same brain). The weights are
    written in place, so the numpy views ``act`` reads stay current."""
    modules = learner.modules()
    for name, weights in state["modules"].items():
        modules[name].load_state_dict(weights)
    learner.normalizer.load_state_dict(state["normalizer"])
