"""ICM and RND give more intrinsic reward in states they have not been trained on."""

import numpy as np
import pytest
import torch

from mdrlbt.rl.config import CuriositySettings, RNDSettings
from mdrlbt.rl.gridworld import SparseGridWorld
from mdrlbt.rl.reward_signals import Curiosity, RandomNetworkDistillation
from mdrlbt.rl.transitions import ActionSpace

SIZE = 10
SPACE = ActionSpace(discrete=True, size=4)
SETTINGS = {"learning_rate": 1e-3, "strength": 0.1}  # ICM caps rewards at 1 / strength


def _transitions(env: SparseGridWorld, columns: range, rng: np.random.Generator):
    """Random moves from every cell whose column is in ``columns`` (first coordinate)."""
    cells = [(x, y) for x in columns for y in range(SIZE)]
    obs, actions, next_obs = [], [], []
    for x, y in cells:
        for action in range(4):
            env.position[:] = (x, y)
            before = env._observe()[0]
            after, *_ = env.step(np.array([action]))
            if env.position[0, 0] in columns:
                obs.append(before)
                actions.append(action)
                next_obs.append(after[0])
    order = rng.permutation(len(obs))
    return (
        torch.from_numpy(np.asarray(obs)[order]),
        torch.from_numpy(np.asarray(actions)[order]),
        torch.from_numpy(np.asarray(next_obs)[order]),
    )


@pytest.mark.parametrize(
    "make",
    [
        lambda: Curiosity(SIZE * SIZE + 2, SPACE, CuriositySettings(learning_rate=1e-3), 0),
        lambda: RandomNetworkDistillation(
            SIZE * SIZE + 2, SPACE, RNDSettings(learning_rate=1e-3), 0
        ),
    ],
    ids=["curiosity", "rnd"],
)
def test_novel_states_earn_more_intrinsic_reward(make) -> None:
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    env = SparseGridWorld(1, SIZE, max_steps=10_000)
    env.reset()
    signal = make()
    seen = _transitions(env, range(0, 5), rng)
    novel = _transitions(env, range(7, 10), rng)
    for _ in range(500):
        loss = signal.loss(*seen)
        signal.optimizer.zero_grad()
        loss.backward()
        signal.optimizer.step()
    # One call for both sets, so that RND divides both by the same running std.
    rewards = signal.rewards(*(torch.cat(pair) for pair in zip(seen, novel, strict=True)))
    seen_reward = rewards[: len(seen[0])].mean().item()
    novel_reward = rewards[len(seen[0]) :].mean().item()
    print(f"{type(signal).__name__}: seen {seen_reward:.4f}, novel {novel_reward:.4f}")
    assert novel_reward > 3.0 * seen_reward
