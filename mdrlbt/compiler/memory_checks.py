"""Whether a tree's brains fit in this machine's memory: the transition buffers a brain
allocates when training starts (``buffer_size`` rows of observations, next observations,
actions, rewards, masks...) against the machine's physical memory.

``mdrlbt validate`` and ``mdrlbt train`` run the same check, so a ``buffer_size: 1e11`` is
refused at its key before any training starts, instead of a ``MemoryError`` naming no file.
Only the buffers are counted (networks and optimizers are small beside them), so a tree
refused here cannot train on this machine, and one accepted may still need more.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from pydantic import ValidationError

from mdrlbt.dsl.diagnostics import Diagnostic, SourcePos
from mdrlbt.dsl.model import TreeDocument
from mdrlbt.rl.config import BrainSettings

MEMINFO = "/proc/meminfo"
FLOAT32, INT64, BOOL = 4, 8, 1


def transition_bytes(obs_size: int, discrete: bool, action_size: int) -> int:
    """Bytes one row of ``mdrlbt.rl.buffers.TransitionStore`` takes, column by column
    (counted here without numpy, so that ``mdrlbt validate`` stays light)."""
    observations = 2 * obs_size * FLOAT32  # obs, next_obs
    # a discrete action is one int64 with two masks (masks, next_masks); else float32s
    actions = INT64 + 2 * action_size * BOOL if discrete else action_size * FLOAT32
    scalars = 3 * FLOAT32 + INT64 + 2 * BOOL  # rewards, steps, log_probs; slots; two flags
    return observations + actions + scalars


def machine_memory() -> int | None:
    """Bytes of physical memory (``MemTotal`` of /proc/meminfo, else ``os.sysconf``), or
    ``None`` where neither tells."""
    try:
        with open(MEMINFO, encoding="ascii") as handle:
            for line in handle:
                if line.startswith("MemTotal:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE")) * int(os.sysconf("SC_PHYS_PAGES"))
    except (AttributeError, ValueError, OSError):
        return None


def size_text(count: float) -> str:
    """``count`` bytes for a reader: ``28.4 TiB``, ``512.0 MiB``."""
    for unit in ("B", "KiB", "MiB", "GiB", "TiB", "PiB"):
        if count < 1024 or unit == "PiB":
            return f"{count:.1f} {unit}" if unit != "B" else f"{int(count)} B"
        count /= 1024
    raise AssertionError("unreachable")


@dataclass(frozen=True)
class BrainShape:
    """What a brain's buffers hold per transition: its observation size and action space."""

    name: str
    settings: BrainSettings
    obs_size: int
    discrete: bool
    action_size: int


def buffer_rows(settings: BrainSettings, n_envs: int) -> int:
    """Rows the learner allocates: PPO keeps one batch of slack beyond ``buffer_size``."""
    hp = settings.typed_hyperparameters()
    return hp.buffer_size + (n_envs if settings.algorithm == "ppo" else 0)


def memory_problems(
    doc: TreeDocument, shapes: list[BrainShape], n_envs: int, memory: int | None = None
) -> list[Diagnostic]:
    """A diagnostic at ``buffer_size`` (or the brain) for the brains whose buffers, together,
    need more than the machine's memory; none when the memory is unknown."""
    memory = machine_memory() if memory is None else memory
    if memory is None:
        return []
    needs: list[tuple[BrainShape, int]] = []
    for shape in shapes:
        try:
            rows = buffer_rows(shape.settings, n_envs)
        except ValidationError:
            continue  # reported by the brain checks
        row = transition_bytes(shape.obs_size, shape.discrete, shape.action_size)
        needs.append((shape, rows * row))
    total = sum(need for _, need in needs)
    if total <= memory:
        return []
    # name the brains too large by themselves, or else the largest one
    largest = max(needs, key=lambda item: item[1])
    too_large = [item for item in needs if item[1] > memory] or [largest]
    return [_problem(doc, shape, need, total, memory, n_envs) for shape, need in too_large]


def _problem(
    doc: TreeDocument, shape: BrainShape, need: int, total: int, memory: int, n_envs: int
) -> Diagnostic:
    brain = doc.brains.get(shape.name)
    pos = SourcePos(doc.path, 1, 1) if brain is None else brain.pos
    if brain is not None:
        pos = brain.key_pos.get("hyperparameters.buffer_size", pos)
    rows = buffer_rows(shape.settings, n_envs)
    together = "" if need == total else f", the tree's brains {size_text(total)} together"
    return Diagnostic(
        pos,
        f"brain '{shape.name}': its buffers need {size_text(need)} ({rows} transitions of "
        f"{shape.obs_size} observations){together}: more than this machine's "
        f"{size_text(memory)} of memory",
        "lower hyperparameters.buffer_size",
        code="brain.memory",
    )
