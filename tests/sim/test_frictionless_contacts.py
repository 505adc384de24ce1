"""Frictionless walls push back and nothing else: no contact launches the agent."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from mdrlbt.sim.scenario_catalog import SCENARIOS_DIR
from mdrlbt.sim.world import MOVE4, World

CORNER = ((-7.6426887, -7.64869614), 0.06772782, (-0.22343548, -0.03889895, -1.46799759))
"""An agent of fire_rescue_1 backing, spinning, into the south-west corner: with the default
contact dimension (a friction pyramid at friction 0) the next step sent it off at 36 km/s."""


def _back_into_the_corner(world: World) -> float:
    """The agent's fastest speed over five decisions backing from ``CORNER``."""
    xy, yaw, velocity = CORNER
    world.pose_agent(0, xy, yaw)
    world.agent_velocity[0] = velocity
    fastest = 0.0
    for _ in range(5):
        world.set_actions(np.array([MOVE4.index("backward")]))
        world.step()
        fastest = max(fastest, float(np.hypot(*world.agent_velocity[0, :2])))
    return fastest


def test_an_agent_backing_into_a_corner_stays_in_the_arena() -> None:
    world = World("fire_rescue_1", 1)
    assert _back_into_the_corner(world) < 2.0
    assert np.all(np.abs(world.agent_xy[0]) < 8.0)


def test_a_scene_of_frictionless_geoms_with_the_default_contact_dimension_is_as_safe(
    tmp_path: Path,
) -> None:
    folder = tmp_path / "mine"
    shutil.copytree(SCENARIOS_DIR / "fire_rescue_1", folder)
    scene = folder / "scene.xml"
    text = scene.read_text(encoding="utf-8")
    assert ' condim="1"' in text
    scene.write_text(text.replace(' condim="1"', ""), encoding="utf-8")
    world = World(folder, 1)
    model = world.scene.model
    collidable = (model.geom_contype != 0) | (model.geom_conaffinity != 0)
    assert set(model.geom_condim[collidable].tolist()) == {1}
    assert _back_into_the_corner(world) < 2.0
