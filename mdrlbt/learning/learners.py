"""The learner behind a brain: PPO or SAC of ``mdrlbt.rl``, chosen by ``BrainSettings``."""

from __future__ import annotations

from typing import TYPE_CHECKING

from mdrlbt.learning.brain import LearnerFactory
from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.transitions import ActionSpace

if TYPE_CHECKING:
    from mdrlbt.rl.driver import Learner


def learner_factory(settings: BrainSettings, seed: int) -> LearnerFactory:
    """A factory that builds the brain's learner once its sizes are known; ``settings.seed``
    (if given) overrides the run's seed for this brain."""
    brain_seed = settings.seed if settings.seed is not None else seed

    def build(obs_size: int, space: ActionSpace, max_batch: int) -> Learner:
        if settings.algorithm == "ppo":
            from mdrlbt.rl.ppo import PPO

            return PPO(settings, obs_size, space, seed=brain_seed, max_batch=max_batch)
        if space.discrete:
            from mdrlbt.rl.sac_discrete import DiscreteSAC

            return DiscreteSAC(settings, obs_size, space, seed=brain_seed)
        from mdrlbt.rl.sac import SAC

        return SAC(settings, obs_size, space, seed=brain_seed)

    return build
