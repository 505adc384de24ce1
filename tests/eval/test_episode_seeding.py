"""Episodes seeded from (seed, episode index): the same episode whatever the copy count."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mdrlbt.evaluation import evaluate
from mdrlbt.sim.world import World
from mdrlbt.testing import small_tree

TREES = Path(__file__).resolve().parents[2] / "trees"


@pytest.mark.parametrize(("tree", "episodes", "counts"), [
    ("exp1_bt.yaml", 64, (1, 7, 64)),
    ("exp3_bt.yaml", 12, (1, 5, 12)),  # absent objects, a moving criminal, detours
])  # fmt: skip
def test_copy_count_does_not_change_any_episode(
    tree: str, episodes: int, counts: tuple[int, ...]
) -> None:
    logs = [evaluate(str(TREES / tree), episodes, seed=3, envs=n)[1] for n in counts]
    for log in logs[1:]:
        np.testing.assert_array_equal(log.scores, logs[0].scores)
        np.testing.assert_array_equal(log.times, logs[0].times)
        np.testing.assert_array_equal(log.wall_contacts, logs[0].wall_contacts)
    assert len(set(logs[0].times.tolist())) > 1  # the episodes differ among themselves


def test_a_later_block_of_episodes_is_the_same_episodes() -> None:
    tree = str(TREES / "exp1_bt.yaml")
    whole = evaluate(tree, 20, seed=4, envs=6)[1]
    tail = evaluate(tree, 8, seed=4, envs=3, first_episode=12)[1]
    np.testing.assert_array_equal(tail.scores, whole.scores[12:])
    np.testing.assert_array_equal(tail.times, whole.times[12:])


def test_an_episode_is_placed_alike_in_any_copy() -> None:
    one, many = World("fire_rescue_3", 1, seed=9), World("fire_rescue_3", 5, seed=9)
    one.reset(first_episode=7)
    many.reset(np.array([3]), first_episode=7)
    assert many.episode[3] == one.episode[0] == 7
    np.testing.assert_array_equal(many.state.object_xy[3], one.state.object_xy[0])
    np.testing.assert_array_equal(many.state.present[3], one.state.present[0])
    np.testing.assert_array_equal(many.agent_xy[3], one.agent_xy[0])
    assert many.agent_yaw[3] == one.agent_yaw[0]
    for _ in range(20):  # the criminal's random walk follows its episode, not its copy
        one.step()
        many.step()
    np.testing.assert_array_equal(many.state.object_xy[3], one.state.object_xy[0])


def test_the_episode_count_is_the_random_state() -> None:
    world = World("fire_rescue_1", 3, seed=2)
    state = world.random_state()
    assert state == {"seed": 2, "next_episode": 3}
    world.reset()
    placed = world.state.object_xy.copy()
    other = World("fire_rescue_1", 3, seed=5)
    other.set_random_state(state)
    other.reset()
    np.testing.assert_array_equal(other.state.object_xy, placed)


TINY_TREE = small_tree(max_steps=150)


@pytest.fixture(scope="module")
def trained_run(tmp_path_factory: pytest.TempPathFactory) -> str:
    import torch

    from mdrlbt.training import train

    folder = tmp_path_factory.mktemp("seeded")
    (folder / "tiny.yaml").write_text(TINY_TREE)
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        train(folder / "tiny.yaml", 2000, folder / "run", seed=1, n_envs=4)
    finally:
        torch.set_num_threads(before)
    return str(folder / "run")


@pytest.mark.parametrize("greedy", [True, False], ids=["greedy", "stochastic"])
def test_a_trained_run_plays_the_same_episodes_at_any_copy_count(
    trained_run: str, greedy: bool
) -> None:
    logs = [evaluate(trained_run, 16, seed=3, envs=n, deterministic=greedy)[1] for n in (1, 7)]
    np.testing.assert_array_equal(logs[1].scores, logs[0].scores)
    np.testing.assert_array_equal(logs[1].times, logs[0].times)
    np.testing.assert_array_equal(logs[1].wall_contacts, logs[0].wall_contacts)
    if not greedy:  # sampled actions differ from episode to episode
        assert len(set(logs[0].wall_contacts.tolist())) > 1
