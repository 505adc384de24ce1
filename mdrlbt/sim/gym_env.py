"""Each scenario as a flat ``gymnasium.Env`` and a ``gymnasium.vector.VectorEnv``.

A flat agent (the paper's independent PPO and SAC baselines) sees the concatenated
observation groups of task.yaml's ``gym.observations``, acts with ``Discrete(4)`` (move4:
forward, backward, turn left, turn right) or ``Box(-1, 1, (2,))`` ([thrust, turn]) and gets
the shaped reward of task.yaml's ``reward``. An episode terminates when every required task
is done and is truncated at the time limit; ``info`` then carries its ``score`` and ``time``.

The vector env steps every copy on one ``World`` and resets finished copies in the same step
(``AutoresetMode.SAME_STEP``): the returned observation of a finished copy is its new
episode's first; its last is in ``info["final_obs"]``, with ``info["_final_obs"]`` the mask.

There is no tree here, so nothing for the run path's ``prepare`` to compile or check: the
loop belongs to the agent that steps the env (Stable-Baselines3, ``rl.driver``), and the
env builds its ``World`` directly, as ``prepare`` does.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import numpy.typing as npt
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from mdrlbt.sim.world import World

ObsArray = npt.NDArray[np.float32]
BoolArray = npt.NDArray[np.bool_]
VectorStep = tuple[ObsArray, npt.NDArray[np.float64], BoolArray, BoolArray, dict[str, Any]]


def _spaces(world: World, groups: list[str], continuous: bool) -> tuple[spaces.Box, spaces.Space]:
    size = sum(world.sizes[g] for g in groups)
    observation = spaces.Box(-np.inf, np.inf, shape=(size,), dtype=np.float32)
    action: spaces.Space = (
        spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32) if continuous else spaces.Discrete(4)
    )
    return observation, action


def _groups(world: World, observations: list[str] | None) -> list[str]:
    groups = list(observations) if observations is not None else list(world.config.gym.observations)
    world.observe(groups)  # raises KeyError naming any unknown group
    return groups


class ScenarioEnv(gym.Env[ObsArray, Any]):
    """One copy of a scenario as a Gymnasium environment."""

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(
        self,
        scenario: str | Path = "fire_rescue_1",
        continuous: bool = False,
        observations: list[str] | None = None,
        render_mode: str | None = None,
    ) -> None:
        self.world = World(scenario, 1, seed=0, nthread=1)
        self.groups = _groups(self.world, observations)
        self.continuous = continuous
        self.observation_space, self.action_space = _spaces(self.world, self.groups, continuous)
        self.render_mode = render_mode
        self._action = np.zeros((1, 2), dtype=np.float64) if continuous else np.zeros(1, np.int64)

    def _observe(self) -> ObsArray:
        return self.world.observe(self.groups)[0].copy()

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[ObsArray, dict[str, Any]]:
        first = self._np_random is None
        super().reset(seed=seed)
        if seed is not None:
            self.world.reseed(seed)
        elif first:  # gymnasium: an unseeded first reset draws its seed from the OS
            self.world.reseed(int(self.np_random.integers(2**63)))
        self.world.reset()
        return self._observe(), {}

    def step(self, action: Any) -> tuple[ObsArray, float, bool, bool, dict[str, Any]]:
        self._action[0] = action
        self.world.set_actions(self._action)
        self.world.step()
        state = self.world.state
        terminated = bool(state.succeeded[0])
        truncated = bool(state.timed_out[0])
        info: dict[str, Any] = {}
        if terminated or truncated:
            info = {"score": float(self.world.scores()[0]), "time": float(state.time[0])}
        return self._observe(), float(state.reward[0]), terminated, truncated, info


class ScenarioVectorEnv(VectorEnv[ObsArray, Any, npt.NDArray[Any]]):
    """``num_envs`` copies of a scenario on one ``World``, autoresetting in the same step."""

    metadata: dict[str, Any] = {"render_modes": [], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(
        self,
        num_envs: int,
        scenario: str | Path = "fire_rescue_1",
        continuous: bool = False,
        observations: list[str] | None = None,
        nthread: int = 2,
        seed: int = 0,
    ) -> None:
        self.world = World(scenario, num_envs, seed=seed, nthread=nthread)
        self.num_envs = num_envs
        self.groups = _groups(self.world, observations)
        self.single_observation_space, self.single_action_space = _spaces(
            self.world, self.groups, continuous
        )
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.continuous = continuous

    def reset(
        self, *, seed: int | list[int] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[ObsArray, dict[str, Any]]:
        if seed is not None:
            first = seed if isinstance(seed, int) else seed[0]
            self.world.reseed(first)
        self.world.reset()
        return self.world.observe(self.groups).copy(), {}

    def step(self, actions: Any) -> VectorStep:
        given = np.asarray(actions)
        self.world.set_actions(given if self.continuous else given.astype(np.int64))
        self.world.step()
        state = self.world.state
        observations = self.world.observe(self.groups)
        rewards = state.reward.copy()
        terminated = state.succeeded.copy()
        truncated = state.timed_out.copy()
        finished = state.finished.copy()
        infos: dict[str, Any] = {}
        if finished.any():
            final = np.empty(self.num_envs, dtype=object)
            for row in np.flatnonzero(finished):
                final[row] = observations[row].copy()
            infos = {
                "final_obs": final,
                "_final_obs": finished,
                "score": np.where(finished, self.world.scores(), 0.0),
                "_score": finished,
                "time": np.where(finished, state.time, 0.0),
                "_time": finished,
            }
            self.world.reset(finished)
            observations = self.world.observe(self.groups)
        return observations.copy(), rewards, terminated, truncated, infos
