"""Build the learner a brain's settings ask for."""

from __future__ import annotations

from mdrlbt.rl.config import BrainSettings, inactive_settings
from mdrlbt.rl.ppo import PPO
from mdrlbt.rl.sac import SAC
from mdrlbt.rl.sac_discrete import DiscreteSAC
from mdrlbt.rl.threads import limit_blas_threads, pin_torch_threads
from mdrlbt.rl.transitions import ActionSpace

Algorithm = PPO | SAC | DiscreteSAC


def make_learner(
    settings: BrainSettings,
    obs_size: int,
    space: ActionSpace,
    max_batch: int = 1024,
    acting_only: bool = False,
) -> Algorithm:
    """PPO, or SAC (continuous) / DiscreteSAC (discrete) for ``algorithm: sac``.

    ``max_batch`` bounds how many transitions one ``record`` call may bring (PPO's slack).
    Building a learner limits BLAS and torch to one thread for the whole process (see
    ``threads``): the same seed then gives the same run whatever the thread settings.
    Settings that would have no effect (``config.inactive_settings``) raise ``ValueError``.
    An ``acting_only`` learner (restored from a checkpoint to act, never to learn) builds no
    optimizer: its ``modules()`` are its networks, its ``update`` cannot run.
    """
    inactive = inactive_settings(settings)
    if inactive:
        raise ValueError("; ".join(f"{problem} ({fix})" for _key, problem, fix in inactive))
    limit_blas_threads()
    pin_torch_threads()
    seed = 0 if settings.seed is None else settings.seed
    if settings.algorithm == "ppo":
        return PPO(
            settings, obs_size, space, seed=seed, max_batch=max_batch, acting_only=acting_only
        )
    if space.discrete:
        return DiscreteSAC(settings, obs_size, space, seed=seed, acting_only=acting_only)
    return SAC(settings, obs_size, space, seed=seed, acting_only=acting_only)
