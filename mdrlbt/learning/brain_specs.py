"""What a brain is built from: its role (``BrainKind``), its ``BrainSpec`` (settings and sizes)
and the factory of its learner (``learner_factory``, which loads torch only when called).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING

from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.transitions import ActionSpace

if TYPE_CHECKING:
    from mdrlbt.rl.driver import Learner

LearnerFactory = Callable[[int, ActionSpace, int], "Learner"]
"""Builds the learner of a brain from (observation size, action space, largest batch)."""


class BrainKind(StrEnum):
    """A brain's role, as a tree declares it (with ``actions:`` or without)."""

    ACTION = "action"
    """Drives learning action nodes: its actions become the controls of the copies."""
    OPTION = "option"
    """Drives learning composite nodes: its actions choose children; it sees which are left."""


@dataclass(frozen=True)
class BrainSpec:
    """A brain to build, with its sizes: ``space`` is the scenario's action space for action
    brains, one discrete choice per child for option brains."""

    name: str
    settings: BrainSettings
    kind: BrainKind
    space: ActionSpace
    world_obs_size: int


def learner_factory(
    settings: BrainSettings, seed: int, acting_only: bool = False
) -> LearnerFactory:
    """A factory that builds the brain's learner (``rl.algorithms.make_learner``) once its
    sizes are known; the brain's own ``seed`` (if its settings give one) wins over ``seed``.
    ``acting_only``: a learner without optimizers, restored from a checkpoint to act."""
    seeded = settings if settings.seed is not None else settings.model_copy(update={"seed": seed})

    def build(obs_size: int, space: ActionSpace, max_batch: int) -> Learner:
        from mdrlbt.rl.algorithms import make_learner

        return make_learner(seeded, obs_size, space, max_batch, acting_only)

    return build
