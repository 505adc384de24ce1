"""The scenarios as Gymnasium environments: the env checker passes, ids are registered, the
vector env autoresets in the same step, and the SB3 adapter follows SB3's VecEnv contract."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import mdrlbt.sim.envs  # noqa: F401 - registers the ids
from mdrlbt.sim.gym_env import ScenarioEnv, ScenarioVectorEnv


@pytest.mark.parametrize(
    ("scenario", "continuous"),
    [
        ("fire_rescue_1", False),
        ("fire_rescue_1", True),
        ("fire_rescue_2", False),
        ("fire_rescue_3", False),
        ("coins_2d", False),
    ],
)
def test_env_checker_passes(scenario: str, continuous: bool) -> None:
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*infinity.*")
        warnings.filterwarnings("ignore", message=".*render.*")
        check_env(ScenarioEnv(scenario, continuous=continuous), skip_render_check=True)


@pytest.mark.parametrize(
    ("env_id", "size"),
    [
        ("mdrlbt/FireRescue1-v0", 66 + 7 + 6 + 12),
        ("mdrlbt/FireRescue2-v0", 77 + 8 + 6 + 16),
        ("mdrlbt/FireRescue3-v0", 165 + 10 + 14 + 40),
        ("mdrlbt/Coins2D-v0", 36 + 7 + 8),
    ],
)
def test_registered_ids_make_envs(env_id: str, size: int) -> None:
    env = gym.make(env_id)
    observation, _ = env.reset(seed=1)
    assert observation.shape == (size,)
    assert env.action_space == gym.spaces.Discrete(4)


def test_vector_env_resets_finished_copies_in_the_same_step() -> None:
    env = ScenarioVectorEnv(3, "fire_rescue_1", seed=0)
    env.reset(seed=0)
    world = env.world
    world.pose_agent(1, (0.0, 0.0))
    world.state.done[1] = [True, True, False]
    world.move_object(1, world.object_index("criminal"), (0.5, 0.0))
    observations, rewards, terminated, truncated, info = env.step(np.zeros(3, dtype=np.int64))
    assert terminated.tolist() == [False, True, False]
    assert truncated.tolist() == [False, False, False]
    assert info["_final_obs"].tolist() == [False, True, False]
    assert info["score"][1] == pytest.approx(100.0)
    assert info["time"][1] == pytest.approx(0.1)
    assert rewards[1] == pytest.approx(1.0 + 1.0 - 0.001)
    assert not world.state.finished[1] and world.state.time[1] == 0.0
    assert not np.array_equal(observations[1], info["final_obs"][1])


def test_sb3_adapter_reports_episodes_like_monitor() -> None:
    pytest.importorskip("stable_baselines3")
    from mdrlbt.sim.sb3_vec_env import WorldVecEnv

    env = WorldVecEnv(2, "fire_rescue_1", seed=0)
    first = env.reset()
    assert first.shape == (2, 91)
    world = env.vector.world
    world.pose_agent(0, (0.0, 0.0))
    world.state.done[0] = [True, True, False]
    world.move_object(0, world.object_index("criminal"), (0.5, 0.0))
    env.step_async(np.zeros(2, dtype=np.int64))
    _, rewards, dones, infos = env.step_wait()
    assert dones.tolist() == [True, False]
    assert infos[0]["TimeLimit.truncated"] is False
    assert infos[0]["episode"] == {"r": pytest.approx(1.999), "l": 1, "t": pytest.approx(0.1)}
    assert infos[0]["terminal_observation"].shape == (91,)
    assert infos[1] == {}
