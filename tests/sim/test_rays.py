"""The ray fan against an independent computation: ``mujoco.mj_ray`` per ray for one copy,
encoded by hand in ML-Agents' layout (per ray: one-hot of tag, miss flag, hit fraction)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from mdrlbt.sim.rays import encode_hits, ray_offsets
from mdrlbt.sim.task_config import RaySpec
from mdrlbt.sim.world import World


def ml_agents_encoding(world: World, row: int) -> np.ndarray:
    model = world.scene.model
    data = world.batch.get_data(row)
    mujoco.mj_forward(model, data)
    spec = world.config.rays
    tags = spec.detectable_tags
    tag_of_body = {model.body(o.body or name).id: o.tag for name, o in world.config.objects.items()}
    x, y = world.agent_xy[row]
    yaw = world.agent_yaw[row]
    per_side = spec.rays_per_direction
    delta = math.radians(spec.max_ray_degrees) / per_side
    encoded = []
    for i in range(2 * per_side + 1):
        angle = yaw + (i - per_side) * delta
        geom = np.array([-1], dtype=np.int32)
        dist = mujoco.mj_ray(
            model, data, np.array([x, y, spec.height]),
            np.array([math.cos(angle), math.sin(angle), 0.0]),
            np.array([0, 1, 1, 0, 0, 0], dtype=np.uint8), True, world.scene.agent_body, geom,
        )  # fmt: skip
        ray = [0.0] * (len(tags) + 2)
        hit = 0 <= dist <= spec.length
        if hit:
            body = int(model.geom_bodyid[geom[0]])
            tag = "wall" if model.geom_group[geom[0]] == 1 else tag_of_body.get(body)
            if tag in tags:
                ray[tags.index(tag)] = 1.0
        ray[len(tags)] = 0.0 if hit else 1.0
        ray[len(tags) + 1] = dist / spec.length if hit else 1.0
        encoded += ray
    return np.array(encoded, dtype=np.float32)


@pytest.mark.parametrize("scenario", ["fire_rescue_1", "fire_rescue_3"])
def test_ray_fan_matches_mj_ray_per_ray(scenario: str) -> None:
    world = World(scenario, n_envs=16, seed=2)
    actions = np.random.default_rng(0).integers(0, 4, size=(30, 16))
    for action in actions:
        world.set_actions(action)
        world.step()
    observed = world.observe_rays()
    assert observed[:, -1].min() >= 0.0
    for row in (0, 7, 15):
        np.testing.assert_allclose(observed[row], ml_agents_encoding(world, row), atol=1e-6)
    tags_seen = observed.reshape(16, -1, len(world.config.rays.detectable_tags) + 2)
    assert tags_seen[..., 0].sum() > 0  # some rays hit walls
    assert tags_seen[..., 1:-2].sum() > 0  # and some hit objects


def test_encoding_layout_is_one_hot_then_miss_flag_then_fraction() -> None:
    # three rays: a tagged hit (tag 1 at 3 m), an untagged hit at 6 m, a miss; tags: 2
    dist = np.array([[3.0, 6.0, -1.0]])
    geom = np.array([[0, 1, -1]])
    geom_tag = np.array([1, -1, -1])  # geom 0 has tag 1, geom 1 none, the miss slot none
    out = np.zeros((1, 12), dtype=np.float32)
    encode_hits(dist, geom, geom_tag, length=12.0, tag_count=2, out=out)
    assert out.tolist() == [[0, 1, 0, 0.25, 0, 0, 0, 0.5, 0, 0, 1, 1]]


def test_hits_beyond_the_ray_length_are_misses() -> None:
    out = np.zeros((1, 3), dtype=np.float32)
    encode_hits(np.array([[13.0]]), np.array([[0]]), np.array([0, -1]), 12.0, 1, out)
    assert out.tolist() == [[0, 1, 1]]


def test_ray_angles_run_from_right_to_left_as_ml_agents() -> None:
    spec = RaySpec(rays_per_direction=2, max_ray_degrees=60.0, detectable_tags=["wall"])
    assert np.rad2deg(ray_offsets(spec)).tolist() == pytest.approx([-60, -30, 0, 30, 60])


def test_casting_some_fans_gives_their_rows_of_a_full_cast_and_keeps_the_others() -> None:
    world = World("fire_rescue_3", n_envs=16, seed=4)
    for action in np.random.default_rng(1).integers(0, 4, size=(20, 16)):
        world.set_actions(action)
        world.step()
    before = world.observe_rays().copy()  # every copy, at this pose
    for action in np.random.default_rng(2).integers(0, 4, size=(5, 16)):
        world.set_actions(action)
        world.step()
    rows = np.array([11, 2, 7, 2])  # in any order, repeated: cast once each, sorted
    world.rays.always = np.array([5])
    some = world.observe_rays(rows).copy()
    cast = [2, 5, 7, 11]
    world.rays.always = np.zeros(0, dtype=np.intp)
    np.testing.assert_array_equal(some[cast], world.observe_rays()[cast])  # at the same poses
    kept = np.setdiff1d(np.arange(16), cast)
    np.testing.assert_array_equal(some[kept], before[kept])
    assert not np.array_equal(some[cast], before[cast])  # the cast rows did move
