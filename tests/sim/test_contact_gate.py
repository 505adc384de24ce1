"""Skipping contacts for copies far from every wall changes no number of the simulation."""

from __future__ import annotations

import mujoco
import mujoco.batch
import numpy as np
import pytest

from mdrlbt.sim.contact_gate import ContactGate, agent_reach, contacts_are_only_constraints
from mdrlbt.sim.geometry import Walls
from mdrlbt.sim.world import World


@pytest.mark.parametrize("scenario", ["fire_rescue_1", "fire_rescue_3"])
def test_gated_and_ungated_worlds_step_bit_identically(scenario: str) -> None:
    gated, plain = World(scenario, 24, seed=5), World(scenario, 24, seed=5)
    plain.contact_gate.keep_on()
    rng = np.random.default_rng(0)
    some_off = some_on = False
    for _ in range(250):
        # mostly forward, so that agents run into walls and slide along them
        actions = np.where(rng.random(24) < 0.7, 0, rng.integers(0, 4, 24))
        gated.set_actions(actions)
        plain.set_actions(actions)
        gated.step()
        plain.step()
        on = gated.contact_gate.contacts_on()
        some_off |= not on.all()
        some_on |= on.any()
    assert some_off and some_on
    assert gated.state.wall_contacts.sum() > 0
    np.testing.assert_array_equal(gated.batch.bind("qpos"), plain.batch.bind("qpos"))
    np.testing.assert_array_equal(gated.batch.bind("qvel"), plain.batch.bind("qvel"))
    np.testing.assert_array_equal(gated.state.wall_contacts, plain.state.wall_contacts)
    np.testing.assert_array_equal(gated.state.episode_return, plain.state.episode_return)


SCENE = """
<mujoco>
  <worldbody>
    <geom name="wall" type="box" group="1" pos="0 5 0.5" size="5 0.1 0.5"/>
    <geom name="rock" type="sphere" pos="3 0 0.3" size="0.3" contype="{rock}" conaffinity="0"/>
    <body name="agent" pos="0 0 0.3">
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0" {limited}/>
      <joint type="hinge" axis="0 0 1"/>
      <geom type="cylinder" pos="0.1 0 0" size="0.3 0.4" mass="1"/>
    </body>
  </worldbody>
</mujoco>
"""


def _gate(rock: int, limited: str = "") -> ContactGate:
    model = mujoco.MjModel.from_xml_string(SCENE.format(rock=rock, limited=limited))
    walls = Walls(np.array([[0.0, 5.0]]), np.array([[5.0, 0.1]]), np.ones(1), np.zeros(1))
    batch = mujoco.batch.Batch(model, 2, 1)
    return ContactGate(model, batch, 1, np.array([0]), walls, 0.1)


def test_the_gate_stays_off_when_something_else_can_collide() -> None:
    assert _gate(rock=0).enabled
    assert not _gate(rock=1).enabled


def test_reach_and_constraint_sources_come_from_the_model() -> None:
    model = mujoco.MjModel.from_xml_string(SCENE.format(rock=0, limited=""))
    assert agent_reach(model, 1) == pytest.approx(0.1 + np.hypot(0.3, 0.4))
    assert contacts_are_only_constraints(model)
    limited = 'limited="true" range="-1 1"'
    assert not contacts_are_only_constraints(
        mujoco.MjModel.from_xml_string(SCENE.format(rock=0, limited=limited))
    )
