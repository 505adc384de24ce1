"""Brain settings measured to solve the classic-control tasks the tests and benchmarks use.

PPO on CartPole follows RL Baselines3 Zoo's tuned CartPole entry in spirit (small nets, lr 1e-3,
linear decay) with 8 envs x 128 steps per update; it reached a deterministic return of 500 on
seeds 0, 1 and 2 within 100k steps here. SAC on Pendulum uses lr 1e-3 (Zoo) with 64-unit nets,
batch 128 and one gradient step every two env steps. Discrete SAC uses target entropy scale 0.5
(0.98 of log|A| keeps CartPole's two-action policy nearly uniform).
"""

from __future__ import annotations

from typing import Any

from mdrlbt.rl.config import BrainSettings

EXTRINSIC_ONLY: dict[str, Any] = {"extrinsic": {"gamma": 0.99}}


def _settings(
    algorithm: str,
    max_steps: int,
    seed: int,
    hyperparameters: dict[str, Any],
    reward_signals: dict[str, Any] = EXTRINSIC_ONLY,
) -> BrainSettings:
    """All presets use 64x2 networks; they differ in algorithm, hyperparameters and signals."""
    return BrainSettings.model_validate(
        {
            "algorithm": algorithm,
            "seed": seed,
            "max_steps": max_steps,
            "hyperparameters": hyperparameters,
            "network_settings": {"hidden_units": 64, "num_layers": 2},
            "reward_signals": reward_signals,
        }
    )


def cartpole_ppo(max_steps: int = 100_000, seed: int = 0) -> BrainSettings:
    hyperparameters = {
        "batch_size": 128,
        "buffer_size": 1024,
        "learning_rate": 1.0e-3,
        "beta": 0.0,
        "lambd": 0.9,
        "num_epoch": 10,
    }
    return _settings("ppo", max_steps, seed, hyperparameters)


def pendulum_sac(max_steps: int = 15_000, seed: int = 0) -> BrainSettings:
    hyperparameters = {
        "batch_size": 128,
        "buffer_size": 100_000,
        "buffer_init_steps": 500,
        "learning_rate": 1.0e-3,
        "steps_per_update": 2.0,
    }
    return _settings("sac", max_steps, seed, hyperparameters)


def cartpole_discrete_sac(max_steps: int = 10_000, seed: int = 0) -> BrainSettings:
    hyperparameters = {
        "batch_size": 128,
        "buffer_size": 50_000,
        "buffer_init_steps": 500,
        "learning_rate": 1.0e-3,
        "steps_per_update": 2.0,
        "init_entcoef": 0.1,
        "target_entropy_scale": 0.5,
    }
    return _settings("sac", max_steps, seed, hyperparameters)


def gridworld_ppo(signal: str | None, max_steps: int = 40_000, seed: int = 0) -> BrainSettings:
    """PPO for ``SparseGridWorld(16, size=14, max_steps=32)``, with ``curiosity``/``rnd``/None.

    At 40k steps PPO alone never reached the goal on seeds 0-2; with ICM or RND every seed
    solved it greedily (on 10x10 in 27 moves PPO alone had solved one seed of three).
    """
    signals: dict[str, Any] = dict(EXTRINSIC_ONLY)
    if signal is not None:
        signals[signal] = {"strength": 0.1, "learning_rate": 1.0e-3}
    hyperparameters = {
        "batch_size": 256,
        "buffer_size": 1024,
        "learning_rate": 1.0e-3,
        "beta": 0.01,
        "lambd": 0.95,
        "num_epoch": 4,
    }
    return _settings("ppo", max_steps, seed, hyperparameters, signals)
