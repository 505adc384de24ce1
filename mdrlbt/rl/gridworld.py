"""A sparse-reward gridworld, vectorized in numpy, for curiosity tests and benchmarks.

The agent starts in one corner of a ``size`` x ``size`` grid and gets reward 1 only on
reaching the opposite corner, within ``max_steps`` moves. Observations are a one-hot of the
cell (so a state the agent never saw is an input its networks never saw: novelty is plain to
ICM and RND) followed by the two coordinates scaled to [0, 1] (so a policy can generalize
"go right and up"). A random walk almost never reaches the goal in time: PPO alone sees no
reward at all.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np

_MOVES = np.array([[0, 1], [0, -1], [-1, 0], [1, 0]], dtype=np.int64)


class SparseGridWorld(gym.vector.VectorEnv):
    """``num_envs`` copies stepped at once; same-step autoreset with ``info["final_obs"]``."""

    def __init__(self, num_envs: int, size: int = 10, max_steps: int = 40) -> None:
        self.num_envs = num_envs
        self.size = size
        self.max_steps = max_steps
        cells = size * size
        self.cells = cells
        self.single_observation_space = gym.spaces.Box(0.0, 1.0, (cells + 2,), dtype=np.float32)
        self.single_action_space = gym.spaces.Discrete(4)
        self.observation_space = gym.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self.position = np.zeros((num_envs, 2), dtype=np.int64)
        self.elapsed = np.zeros(num_envs, dtype=np.int64)
        self._obs = np.zeros((num_envs, cells + 2), dtype=np.float32)
        self._rows = np.arange(num_envs)

    def _observe(self) -> np.ndarray:
        self._obs[:] = 0.0
        self._obs[self._rows, self.position[:, 0] * self.size + self.position[:, 1]] = 1.0
        self._obs[:, self.cells :] = self.position / (self.size - 1)
        return self._obs.copy()

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        self.position[:] = 0
        self.elapsed[:] = 0
        return self._observe(), {}

    def step(self, actions: np.ndarray):
        moves = _MOVES[np.asarray(actions, dtype=np.int64)]
        self.position = np.clip(self.position + moves, 0, self.size - 1)
        self.elapsed += 1
        terminated = (self.position == self.size - 1).all(axis=1)
        truncated = ~terminated & (self.elapsed >= self.max_steps)
        rewards = terminated.astype(np.float64)
        obs = self._observe()
        info: dict[str, object] = {}
        done = terminated | truncated
        if done.any():
            info["final_obs"] = obs.copy()
            self.position[done] = 0
            self.elapsed[done] = 0
            obs = self._observe()
        return obs, rewards, terminated, truncated, info
