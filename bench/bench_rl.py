"""Own PPO/SAC/discrete SAC/ICM/RND against Stable-Baselines3, side by side, one run.

    /work/venv/bin/python bench/bench_rl.py            # full budgets, 3 seeds (~15 min)
    /work/venv/bin/python bench/bench_rl.py --quick    # 0.2x budgets, 1 seed
    /work/venv/bin/python bench/bench_rl.py --only ppo,curiosity --seeds 2

Both sides use one torch thread, the same environments (gymnasium SyncVectorEnv / SB3's
DummyVecEnv of the same ids) and the same hyperparameters where they correspond (see
``mdrlbt.rl.presets``); the return is the mean deterministic return of 10 evaluation episodes
after training, steps/s is training env-steps (collection + updates) per wall-clock second.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import Measured, console, parse_flags, side_by_side, timed  # noqa: E402

from mdrlbt.rl import presets  # noqa: E402
from mdrlbt.rl.algorithms import make_learner  # noqa: E402
from mdrlbt.rl.driver import action_space_of, evaluate, make_vector_env, train  # noqa: E402
from mdrlbt.rl.gridworld import SparseGridWorld  # noqa: E402
from mdrlbt.rl.transitions import ActionSpace, Decision  # noqa: E402

SECTIONS = ("ppo", "sac", "dsac", "curiosity")
EVAL_EPISODES = 10


class SB3Policy:
    """Lets ``mdrlbt.rl.driver.evaluate`` run a Stable-Baselines3 model."""

    def __init__(self, model, discrete: bool, size: int) -> None:
        self.model = model
        self.space = ActionSpace(discrete=discrete, size=size)

    def act(self, obs, mask=None, deterministic=False) -> Decision:
        actions, _ = self.model.predict(obs, deterministic=deterministic)
        return Decision(actions, np.zeros(len(obs), dtype=np.float32))


def _own(settings, env_id: str, num_envs: int, steps: int, seed: int) -> tuple[float, float]:
    envs = make_vector_env(env_id, num_envs)
    space = action_space_of(envs.single_action_space)
    learner = make_learner(settings, envs.single_observation_space.shape[0], space)
    _, seconds = timed(lambda: train(learner, envs, steps, seed))
    returns = evaluate(learner, lambda n: make_vector_env(env_id, n), EVAL_EPISODES, 10_000)
    return float(returns.mean()), steps / seconds


def _sb3(make_model, env_id: str, num_envs: int, steps: int, seed: int) -> tuple[float, float]:
    from stable_baselines3.common.env_util import make_vec_env

    model = make_model(make_vec_env(env_id, n_envs=num_envs, seed=seed), seed)
    _, seconds = timed(lambda: model.learn(total_timesteps=steps))
    space = action_space_of(model.action_space)
    policy = SB3Policy(model, space.discrete, space.size)
    returns = evaluate(policy, lambda n: make_vector_env(env_id, n), EVAL_EPISODES, 10_000)
    return float(returns.mean()), steps / seconds


def _interleaved(first, second, seeds: int):
    """Alternate the two sides seed by seed, so that a change in machine load hits both."""
    pairs = [(first(seed), second(seed)) for seed in range(seeds)]
    return [a for a, _ in pairs], [b for _, b in pairs]


def _rows(name: str, runs: list[tuple[float, float]]) -> Measured:
    return Measured(name, [r for r, _ in runs], [s for _, s in runs])


def bench_ppo(seeds: int, scale: float) -> None:
    from stable_baselines3 import PPO as SB3PPO

    steps = int(100_000 * scale)

    def sb3_model(env, seed):
        return SB3PPO(
            "MlpPolicy",
            env,
            n_steps=128,
            batch_size=128,
            n_epochs=10,
            learning_rate=lambda progress: 1.0e-3 * progress,  # ML-Agents' linear decay
            clip_range=lambda progress: 0.1 + 0.1 * progress,  # 0.2 -> 0.1, as ML-Agents
            gamma=0.99,
            gae_lambda=0.9,
            ent_coef=0.0,
            max_grad_norm=0.5,
            policy_kwargs={
                "net_arch": {"pi": [64, 64], "vf": [64, 64]},
                "activation_fn": torch.nn.ReLU,
            },
            seed=seed,
            device="cpu",
        )

    own, sb3 = _interleaved(
        lambda s: _own(presets.cartpole_ppo(steps), "CartPole-v1", 8, steps, s),
        lambda s: _sb3(sb3_model, "CartPole-v1", 8, steps, s),
        seeds,
    )
    rows = [_rows("mdrlbt PPO", own), _rows("SB3 PPO", sb3)]
    console.print(side_by_side(f"PPO, CartPole-v1, 8 envs, {steps:,} steps", rows, "SB3 PPO"))


def bench_sac(seeds: int, scale: float) -> None:
    from stable_baselines3 import SAC as SB3SAC

    steps = int(15_000 * scale)

    def sb3_model(env, seed):
        return SB3SAC(
            "MlpPolicy",
            env,
            learning_rate=1.0e-3,
            buffer_size=100_000,
            learning_starts=500,
            batch_size=128,
            tau=0.005,
            gamma=0.99,
            train_freq=2,
            gradient_steps=1,
            ent_coef="auto_1.0",
            policy_kwargs={"net_arch": [64, 64]},
            seed=seed,
            device="cpu",
        )

    own, sb3 = _interleaved(
        lambda s: _own(presets.pendulum_sac(steps), "Pendulum-v1", 1, steps, s),
        lambda s: _sb3(sb3_model, "Pendulum-v1", 1, steps, s),
        seeds,
    )
    rows = [_rows("mdrlbt SAC", own), _rows("SB3 SAC", sb3)]
    console.print(side_by_side(f"SAC, Pendulum-v1, {steps:,} steps", rows, "SB3 SAC"))


def bench_discrete_sac(seeds: int, scale: float) -> None:
    steps = int(10_000 * scale)
    dsac = presets.cartpole_discrete_sac(steps)
    ppo = presets.cartpole_ppo(steps)
    rows = [
        _rows(
            "mdrlbt discrete SAC", [_own(dsac, "CartPole-v1", 1, steps, s) for s in range(seeds)]
        ),
        _rows("mdrlbt PPO", [_own(ppo, "CartPole-v1", 8, steps, s) for s in range(seeds)]),
    ]
    console.print(
        side_by_side(f"Discrete SAC vs PPO, CartPole-v1, {steps:,} steps", rows, "mdrlbt PPO")
    )


def bench_curiosity(seeds: int, scale: float) -> None:
    steps, size, limit = int(40_000 * max(scale, 1.0)), 14, 32
    rows = []
    for signal in (None, "curiosity", "rnd"):
        runs = []
        for seed in range(seeds):
            envs = SparseGridWorld(16, size, limit)
            learner = make_learner(
                presets.gridworld_ppo(signal, steps, seed),
                envs.single_observation_space.shape[0],
                action_space_of(envs.single_action_space),
            )
            _, seconds = timed(lambda: train(learner, envs, steps, seed))  # noqa: B023
            success = evaluate(learner, lambda n: SparseGridWorld(n, size, limit), 4, seed).mean()
            runs.append((100.0 * float(success), steps / seconds))
        rows.append(_rows(f"PPO + {signal}" if signal else "PPO alone", runs))
    title = f"Sparse gridworld {size}x{size}, {limit} moves, {steps:,} steps: success % (greedy)"
    console.print(side_by_side(title, rows, "PPO alone"))


def main() -> None:
    flags = parse_flags(SECTIONS, __doc__.splitlines()[0])
    torch.set_num_threads(1)
    chosen = flags.only.split(",")
    console.print(f"seeds per row: {flags.seeds}, budget scale: {flags.scale}, torch threads: 1")
    runners = {
        "ppo": bench_ppo,
        "sac": bench_sac,
        "dsac": bench_discrete_sac,
        "curiosity": bench_curiosity,
    }
    for section in SECTIONS:
        if section in chosen:
            runners[section](flags.seeds, flags.scale)


if __name__ == "__main__":
    main()
