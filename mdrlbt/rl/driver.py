"""Train and evaluate a learner on a gymnasium ``VectorEnv`` (tests and benchmarks use this).

The driver is the simplest source of transitions: every copy acts at every step (slot = copy
index, ``steps`` = 1). It is a job of its own beside the run path's ``EpisodeLoop``
(``mdrlbt.run.episodes``), which steps behavior trees: here there is no tree, no decision
request and no SMDP transition, the environment resets its own copies, and the learner is
fed every copy's step; it exists so that the learners can be checked and measured on
standard tasks (CartPole, the sparse gridworld) apart from any tree. One loop (``_play``)
serves both calls: ``train`` records every transition and updates the learner, ``evaluate``
only acts. Environments must use ``AutoresetMode.SAME_STEP`` so that the true last
observation of an episode (``info["final_obs"]``) is available for bootstrapping.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode

from mdrlbt.rl.sampling import ActionNoise
from mdrlbt.rl.transitions import ActionSpace, Decision, Transitions

ACTION_MASK_KEY = "action_mask"
"""If an environment's info has this key (``bool [N, A]``, True = allowed), it masks actions."""


class Learner(Protocol):
    space: ActionSpace
    steps: int

    def act(
        self,
        obs: np.ndarray,
        mask: np.ndarray | None = None,
        deterministic: bool = False,
        noise: ActionNoise | None = None,
    ) -> Decision:
        """Actions for ``B`` requests; sampling noise from ``noise`` when given, else from
        the learner's generator."""
        ...

    def record(self, batch: Transitions) -> None: ...

    def ready(self) -> bool: ...

    def update(self) -> dict[str, float]: ...


@dataclass
class TrainingLog:
    episode_returns: list[float] = field(default_factory=list)
    episode_end_steps: list[int] = field(default_factory=list)
    updates: list[dict[str, float]] = field(default_factory=list)


def action_space_of(space: gym.Space) -> ActionSpace:
    if isinstance(space, gym.spaces.Discrete):
        return ActionSpace(discrete=True, size=int(space.n))
    if isinstance(space, gym.spaces.Box) and len(space.shape) == 1:
        low = space.low.astype(np.float32)
        high = space.high.astype(np.float32)
        return ActionSpace(discrete=False, size=int(space.shape[0]), low=low, high=high)
    raise ValueError(f"unsupported action space {space}; expected Discrete(n) or a 1-D Box")


def make_vector_env(env_id: str, num_envs: int, **kwargs: object) -> gym.vector.VectorEnv:
    return gym.make_vec(
        env_id,
        num_envs=num_envs,
        vectorization_mode="sync",
        vector_kwargs={"autoreset_mode": AutoresetMode.SAME_STEP},
        **kwargs,
    )


def _true_next_obs(next_obs: np.ndarray, done: np.ndarray, info: dict) -> np.ndarray:
    if not done.any():
        return next_obs
    true_next = next_obs.copy()
    for index in np.flatnonzero(done):
        true_next[index] = info["final_obs"][index]
    return true_next


def train(
    learner: Learner,
    envs: gym.vector.VectorEnv,
    total_steps: int,
    seed: int,
    on_update: Callable[[int, dict[str, float]], None] | None = None,
) -> TrainingLog:
    """Run ``total_steps`` env steps (summed over copies); update whenever the learner is ready."""
    log = TrainingLog()
    _play(learner, envs, seed, deterministic=False, total_steps=total_steps, log=log,
          on_update=on_update)  # fmt: skip
    return log


def evaluate(
    learner: Learner,
    make_env: Callable[[int], gym.vector.VectorEnv],
    episodes: int,
    seed: int,
    deterministic: bool = True,
) -> np.ndarray:
    """Return of the first episode of each of ``episodes`` copies (``make_env(num_envs)``)."""
    envs = make_env(episodes)
    returns = _play(learner, envs, seed, deterministic)
    envs.close()
    return returns


def _play(
    learner: Learner,
    envs: gym.vector.VectorEnv,
    seed: int,
    deterministic: bool,
    total_steps: int | None = None,
    log: TrainingLog | None = None,
    on_update: Callable[[int, dict[str, float]], None] | None = None,
) -> np.ndarray:
    """Step every copy with the learner's actions. Learning (``log`` given): for
    ``total_steps`` env steps, recording every transition, logging each episode's return and
    updating whenever the learner is ready. Else until every copy's first episode ended;
    returns those episodes' returns."""
    num_envs = envs.num_envs
    learning = log is not None
    slots = np.arange(num_envs)
    ones = np.ones(num_envs, dtype=np.float32)
    returns = np.zeros(num_envs)
    running = np.ones(num_envs, dtype=bool)
    obs, info = envs.reset(seed=seed)
    obs = obs.astype(np.float32, copy=False)
    mask = info.get(ACTION_MASK_KEY)
    done_steps = 0
    while done_steps < total_steps if total_steps is not None else running.any():
        decision = learner.act(obs, mask, deterministic)
        next_obs, rewards, terminated, truncated, info = envs.step(
            learner.space.to_env(decision.actions)
        )
        next_obs = next_obs.astype(np.float32, copy=False)
        done = terminated | truncated
        next_mask = info.get(ACTION_MASK_KEY)
        done_steps += num_envs
        if not learning:
            returns += rewards * running
            running &= ~done
            obs, mask = next_obs, next_mask
            continue
        assert log is not None
        learner.record(
            Transitions(
                slots=slots,
                obs=obs,
                actions=decision.actions,
                rewards=rewards.astype(np.float32),
                steps=ones,
                terminated=terminated,
                truncated=truncated,
                next_obs=_true_next_obs(next_obs, done, info),
                log_probs=decision.log_probs,
                masks=mask,
                next_masks=next_mask,
            )
        )
        returns += rewards
        for index in np.flatnonzero(done):
            log.episode_returns.append(float(returns[index]))
            log.episode_end_steps.append(done_steps)
            returns[index] = 0.0
        if learner.ready():
            stats = learner.update()
            log.updates.append(stats)
            if on_update is not None:
                on_update(done_steps, stats)
        obs, mask = next_obs, next_mask
    return returns
