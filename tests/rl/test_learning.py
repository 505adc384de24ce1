"""Each algorithm learns its task within a small, seeded budget (marked slow)."""

import numpy as np
import pytest

from mdrlbt.rl import presets
from mdrlbt.rl.algorithms import make_learner
from mdrlbt.rl.driver import action_space_of, evaluate, make_vector_env, train
from mdrlbt.rl.gridworld import SparseGridWorld


def _train_and_evaluate(settings, env_id: str, num_envs: int, steps: int) -> float:
    envs = make_vector_env(env_id, num_envs)
    obs_size = envs.single_observation_space.shape[0]
    learner = make_learner(settings, obs_size, action_space_of(envs.single_action_space))
    train(learner, envs, steps, seed=0)
    returns = evaluate(learner, lambda n: make_vector_env(env_id, n), episodes=10, seed=1000)
    print(f"{env_id}: deterministic returns {returns}")
    return float(returns.mean())


@pytest.mark.slow
def test_ppo_solves_cartpole_in_100k_steps() -> None:
    assert _train_and_evaluate(presets.cartpole_ppo(100_000), "CartPole-v1", 8, 100_000) >= 475


@pytest.mark.slow
def test_sac_balances_pendulum_in_15k_steps() -> None:
    assert _train_and_evaluate(presets.pendulum_sac(15_000), "Pendulum-v1", 1, 15_000) >= -300


@pytest.mark.slow
def test_discrete_sac_learns_cartpole_in_10k_steps() -> None:
    settings = presets.cartpole_discrete_sac(10_000)
    assert _train_and_evaluate(settings, "CartPole-v1", 1, 10_000) >= 150


def _gridworld_success(signal: str | None) -> tuple[float, float]:
    size, limit, steps = 14, 32, 40_000
    envs = SparseGridWorld(16, size, limit)
    learner = make_learner(
        presets.gridworld_ppo(signal, steps),
        envs.single_observation_space.shape[0],
        action_space_of(envs.single_action_space),
    )
    log = train(learner, envs, steps, seed=0)
    returns = evaluate(learner, lambda n: SparseGridWorld(n, size, limit), episodes=4, seed=0)
    found = float(np.sum(log.episode_returns))
    print(f"{signal}: {found:.0f} goals reached in training, deterministic {returns}")
    return found, float(returns.mean())


@pytest.mark.slow
def test_ppo_alone_never_finds_the_sparse_reward() -> None:
    assert _gridworld_success(None) == (0.0, 0.0)


@pytest.mark.slow
@pytest.mark.parametrize("signal", ["curiosity", "rnd"])
def test_intrinsic_reward_lets_ppo_solve_the_sparse_task(signal: str) -> None:
    found, deterministic = _gridworld_success(signal)
    assert found > 0 and deterministic == 1.0
