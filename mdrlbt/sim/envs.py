"""Gymnasium ids of the scenarios; importing this module registers them.

``gymnasium.make("mdrlbt/FireRescue1-v0")`` builds a ``ScenarioEnv``;
``gymnasium.make_vec("mdrlbt/FireRescue1-v0", num_envs=64,
vectorization_mode="vector_entry_point")`` builds a ``ScenarioVectorEnv`` stepping all
copies on one ``mujoco.batch.Batch``.
"""

from __future__ import annotations

import gymnasium as gym

SCENARIO_IDS = {
    "mdrlbt/FireRescue1-v0": "fire_rescue_1",
    "mdrlbt/FireRescue2-v0": "fire_rescue_2",
    "mdrlbt/FireRescue3-v0": "fire_rescue_3",
    "mdrlbt/Coins2D-v0": "coins_2d",
}


def register_all() -> None:
    for env_id, scenario in SCENARIO_IDS.items():
        if env_id in gym.registry:
            continue
        gym.register(
            id=env_id,
            entry_point="mdrlbt.sim.gym_env:ScenarioEnv",
            vector_entry_point="mdrlbt.sim.gym_env:ScenarioVectorEnv",
            kwargs={"scenario": scenario},
            disable_env_checker=True,
        )


register_all()
