"""Checkpoints: state dicts and tensors only, written atomically, read with ``weights_only``.

A checkpoint holds every network and optimizer of a learner, its observation normalizer, its
step counters and its random generator state, so a run resumed from one continues exactly as
the uninterrupted run would (at an update boundary, where PPO's buffer is empty). It is
written to a temporary file, fsynced and moved over the old one with ``os.replace``: a crash
or a diverged update never leaves a half-written checkpoint behind.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Protocol

import torch
from torch import nn

from mdrlbt.rl.errors import CheckpointError
from mdrlbt.rl.normalizers import RunningNormalizer

FORMAT = "mdrlbt-rl-checkpoint"
VERSION = 1
_COUNTERS = ("steps", "updates", "steps_since_update")


class Checkpointable(Protocol):
    normalizer: RunningNormalizer
    generator: torch.Generator

    def modules(self) -> dict[str, nn.Module | torch.optim.Optimizer]: ...


def save_checkpoint(learner: Checkpointable, path: str | Path) -> Path:
    path = Path(path)
    payload = {
        "format": FORMAT,
        "version": VERSION,
        "algorithm": type(learner).__name__,
        "modules": {name: part.state_dict() for name, part in learner.modules().items()},
        "normalizer": learner.normalizer.state_dict(),
        "counters": {
            name: torch.tensor(float(getattr(learner, name)), dtype=torch.float64)
            for name in _COUNTERS
            if hasattr(learner, name)
        },
        "generator": learner.generator.get_state(),
        "torch_rng": torch.get_rng_state(),
    }
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(temporary, "wb") as stream:
        torch.save(payload, stream)
        stream.flush()
        os.fsync(stream.fileno())
    os.replace(temporary, path)
    directory = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(directory)
    finally:
        os.close(directory)
    return path


def read_checkpoint(path: str | Path) -> dict:
    """The raw payload; ``CheckpointError`` if the file is missing, corrupt or foreign."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(path, "file not found")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # torch raises many types for a damaged file
        raise CheckpointError(
            path, "cannot be read (the file is truncated or corrupt); write it again with save"
        ) from error
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(path, f"is not an mdrlbt checkpoint (no format {FORMAT!r})")
    if payload.get("version") != VERSION:
        raise CheckpointError(
            path, f"has version {payload.get('version')}, this mdrlbt reads version {VERSION}"
        )
    return payload


def load_checkpoint(learner: Checkpointable, path: str | Path) -> None:
    """Restore ``learner`` in place; nothing is changed if the checkpoint does not fit."""
    path = Path(path)
    payload = read_checkpoint(path)
    algorithm = type(learner).__name__
    if payload["algorithm"] != algorithm:
        raise CheckpointError(
            path, f"was written by {payload['algorithm']}, cannot load it into {algorithm}"
        )
    parts = learner.modules()
    saved = payload["modules"]
    if sorted(saved) != sorted(parts):
        raise CheckpointError(
            path, f"holds parts {sorted(saved)}, this brain has parts {sorted(parts)}"
        )
    for name, part in parts.items():
        if isinstance(part, nn.Module):
            _check_fits(path, name, part.state_dict(), saved[name])
    try:
        for name, part in parts.items():
            part.load_state_dict(saved[name])
        learner.normalizer.load_state_dict(payload["normalizer"])
    except (ValueError, RuntimeError, KeyError) as error:
        raise CheckpointError(path, f"does not fit this brain: {error}") from error
    for name, value in payload["counters"].items():
        current = getattr(learner, name)
        setattr(learner, name, type(current)(value.item()))
    learner.generator.set_state(payload["generator"])
    torch.set_rng_state(payload["torch_rng"])


def _check_fits(path: Path, part: str, expected: dict, saved: dict) -> None:
    missing = sorted(set(expected) - set(saved))
    if missing:
        raise CheckpointError(path, f"{part} lacks {missing[0]}; it was saved from another brain")
    for key, tensor in expected.items():
        if isinstance(tensor, torch.Tensor) and tuple(saved[key].shape) != tuple(tensor.shape):
            raise CheckpointError(
                path,
                f"{part}.{key} has shape {tuple(saved[key].shape)}, this brain expects "
                f"{tuple(tensor.shape)} (check network_settings and the observation/action sizes)",
            )
