"""A Stable-Baselines3 ``VecEnv`` over a ``World``, so SB3 trains on exactly our task.

SB3 2.9 has no adapter for ``gymnasium.vector.VectorEnv``; its ``VecEnv`` contract is:
``reset() -> obs``, ``step_async(actions)`` / ``step_wait() -> (obs, rewards, dones, infos)``
with autoreset, a finished copy's last observation in ``infos[i]["terminal_observation"]``
and ``infos[i]["TimeLimit.truncated"]`` for time-limit ends. ``infos[i]["episode"]`` holds
``r`` (return), ``l`` (decisions) and ``t`` (simulated seconds), as SB3's Monitor would, plus
the episode's ``score``. Importing this module imports stable_baselines3 (a dev dependency).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvObs, VecEnvStepReturn

from mdrlbt.sim.gym_env import ScenarioVectorEnv


class WorldVecEnv(VecEnv):
    def __init__(
        self,
        num_envs: int,
        scenario: str | Path = "fire_rescue_1",
        continuous: bool = False,
        observations: list[str] | None = None,
        nthread: int = 2,
        seed: int = 0,
    ) -> None:
        self.vector = ScenarioVectorEnv(num_envs, scenario, continuous, observations, nthread, seed)
        super().__init__(
            num_envs, self.vector.single_observation_space, self.vector.single_action_space
        )
        self._actions: np.ndarray | None = None

    def reset(self) -> VecEnvObs:
        seed = self._seeds[0] if self._seeds and self._seeds[0] is not None else None
        observations, _ = self.vector.reset(seed=seed)
        self._reset_seeds()
        return observations

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self) -> VecEnvStepReturn:
        state = self.vector.world.state
        returns, lengths = state.episode_return.copy(), state.decisions.copy()
        observations, rewards, terminated, truncated, extra = self.vector.step(self._actions)
        dones = terminated | truncated
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for row in np.flatnonzero(dones):
            infos[row] = {
                "terminal_observation": extra["final_obs"][row],
                "TimeLimit.truncated": bool(truncated[row] and not terminated[row]),
                "episode": {
                    "r": float(returns[row] + rewards[row]),
                    "l": int(lengths[row] + 1),
                    "t": float(extra["time"][row]),
                },
                "score": float(extra["score"][row]),
            }
        return observations, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        pass

    def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
        return [getattr(self.vector, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
        setattr(self.vector, attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any
    ) -> list[Any]:
        method = getattr(self.vector, method_name)
        return [method(*method_args, **method_kwargs) for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def _get_indices(self, indices: Any) -> Sequence[int]:
        if indices is None:
            return range(self.num_envs)
        return [indices] if isinstance(indices, int) else list(indices)
