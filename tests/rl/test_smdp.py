"""Irregular decisions: copies ask for decisions at different times, each lasting k steps.

This drives PPO the way learning nodes of a behavior tree will: only the copies whose option
ended ask for a decision (one batched ``act`` for all of them), a decision holds its action for
k ∈ {1, 2, 3} control steps, and its transition carries the reward accumulated over them
(Σ γ^j r_j) with ``steps = k``.
"""

import numpy as np
import pytest

from mdrlbt.rl import presets
from mdrlbt.rl.algorithms import make_learner
from mdrlbt.rl.driver import evaluate, make_vector_env
from mdrlbt.rl.transitions import ActionSpace, Transitions

GAMMA = 0.99


def _train_with_options(learner, num_envs: int, total_steps: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    envs = make_vector_env("CartPole-v1", num_envs)
    obs, _ = envs.reset(seed=seed)
    start_obs = obs.copy()
    actions = np.zeros(num_envs, dtype=np.int64)
    log_probs = np.zeros(num_envs, dtype=np.float32)
    remaining = np.zeros(num_envs, dtype=np.int64)  # control steps left in the current option
    elapsed = np.zeros(num_envs, dtype=np.int64)
    accumulated = np.zeros(num_envs)
    for _ in range(total_steps // num_envs):
        pending = np.flatnonzero(remaining == 0)
        if pending.size:
            decision = learner.act(obs[pending])
            actions[pending] = decision.actions
            log_probs[pending] = decision.log_probs
            remaining[pending] = rng.integers(1, 4, size=pending.size)
            start_obs[pending] = obs[pending]
            elapsed[pending] = 0
            accumulated[pending] = 0.0
        next_obs, rewards, terminated, truncated, info = envs.step(actions)
        accumulated += GAMMA**elapsed * rewards
        elapsed += 1
        remaining -= 1
        done = terminated | truncated
        final_obs = next_obs.copy()
        for index in np.flatnonzero(done):
            final_obs[index] = info["final_obs"][index]
        finished = np.flatnonzero((remaining == 0) | done)
        if finished.size:
            learner.record(
                Transitions(
                    slots=finished,
                    obs=start_obs[finished],
                    actions=actions[finished],
                    rewards=accumulated[finished].astype(np.float32),
                    steps=elapsed[finished].astype(np.float32),
                    terminated=terminated[finished],
                    truncated=truncated[finished],
                    next_obs=final_obs[finished],
                    log_probs=log_probs[finished],
                )
            )
            remaining[finished] = 0
        if learner.ready():
            learner.update()
        obs = next_obs


@pytest.mark.slow
def test_ppo_learns_cartpole_from_multi_step_decisions_at_irregular_times() -> None:
    learner = make_learner(presets.cartpole_ppo(60_000), 4, ActionSpace(discrete=True, size=2))
    _train_with_options(learner, num_envs=8, total_steps=60_000, seed=0)
    returns = evaluate(learner, lambda n: make_vector_env("CartPole-v1", n), 10, seed=1000)
    print(f"deterministic returns {returns}")
    assert returns.mean() >= 195
