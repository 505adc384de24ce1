"""``Learn {goal: hold, target: <item>}``: done once the copy holds the item, impossible when
the item is absent or gone unheld; a target that is no item is a diagnostic at the target."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.dsl.diagnostics import DiagnosticError
from mdrlbt.run.prepare import prepare
from mdrlbt.run.scenario import GoalFactory, HoldGoal, SimWorld
from mdrlbt.sim.world import World

TREES = Path(__file__).resolve().parents[2] / "trees"


@pytest.fixture(scope="module")
def sim() -> SimWorld:
    return SimWorld(World("fire_rescue_2", n_envs=2, seed=3))


def hold_goal(sim: SimWorld, copy: int) -> HoldGoal:
    goal = GoalFactory(sim)("hold", "extinguisher", copy)
    assert isinstance(goal, HoldGoal)
    return goal


@pytest.mark.parametrize(
    ("present", "held", "reached", "impossible"),
    [
        (True, False, False, False),  # lying there: keep fetching
        (True, True, True, False),  # picked up
        (False, False, False, True),  # absent from this episode
    ],
)
def test_hold_is_reached_by_holding_and_impossible_without_the_item(
    sim: SimWorld, present: bool, held: bool, reached: bool, impossible: bool
) -> None:
    world = sim.world
    world.reset()
    item, obj = world.item_index("extinguisher"), world.object_index("extinguisher")
    world.state.visible[0, obj] = present and not held
    world.state.holding[0, item] = held
    goal = hold_goal(sim, 0)
    assert (goal.reached(), goal.impossible()) == (reached, impossible)


def test_hold_aims_the_target_at_the_item_and_holds_after_the_agent_reaches_it(
    sim: SimWorld,
) -> None:
    world = sim.world
    world.reset()
    obj = world.object_index("extinguisher")
    world.state.present[:, obj] = world.state.visible[:, obj] = True
    goal = hold_goal(sim, 1)
    goal.start()
    assert world.target[1] == obj
    x, y = world.state.object_xy[1, obj]
    world.pose_agent(1, (float(x), float(y)))
    world.step()
    assert (goal.reached(), goal.impossible()) == (True, False)
    assert not world.state.holding[0].any()
    np.testing.assert_array_equal(world.state.visible[:, obj], [True, False])


HOLD_VICTIM = """\
mdrlbt: 1
scenario: fire_rescue_2
brains:
  navigator: {algorithm: ppo, observations: [target, self], actions: move4}
root:
  Learn: {brain: navigator, goal: hold, target: victim}
"""


def test_hold_of_something_that_is_no_item_is_a_diagnostic_at_the_target(
    tmp_path: Path,
) -> None:
    path = tmp_path / "hold.yaml"
    path.write_text(HOLD_VICTIM, encoding="utf-8")
    message = (
        f"{path}:6:41: error: Learn: goal 'hold' needs an item of scenario fire_rescue_2 as its "
        "target, got 'victim' (valid: extinguisher)"
    )
    with pytest.raises(DiagnosticError, match=f"^{re.escape(message)}$") as raised:
        prepare(path, n_envs=1, seed=0)
    assert [d.code for d in raised.value.diagnostics] == ["learning-goal"]  # as validate says


@pytest.mark.parametrize("name", ["exp2_bt_ppo.yaml", "exp3_mixed.yaml"])
def test_trees_fetching_with_hold_validate(name: str) -> None:
    result = CliRunner().invoke(cli.app, ["validate", str(TREES / name)])
    assert (result.exit_code, result.stderr) == (0, "")
