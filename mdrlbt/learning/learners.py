"""The learner behind a brain: ``mdrlbt.rl.learners.make_learner`` with the run's seed."""

from __future__ import annotations

from typing import TYPE_CHECKING

from mdrlbt.learning.brain import LearnerFactory
from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.transitions import ActionSpace

if TYPE_CHECKING:
    from mdrlbt.rl.driver import Learner


def learner_factory(settings: BrainSettings, seed: int) -> LearnerFactory:
    """A factory that builds the brain's learner once its sizes are known; the brain's own
    ``seed`` (if its settings give one) wins over the run's."""
    seeded = settings if settings.seed is not None else settings.model_copy(update={"seed": seed})

    def build(obs_size: int, space: ActionSpace, max_batch: int) -> Learner:
        from mdrlbt.rl.learners import make_learner

        return make_learner(seeded, obs_size, space, max_batch)

    return build
