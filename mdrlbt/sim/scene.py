"""Compile a scenario's MJCF scene and index what the task code needs from it.

The scene's conventions (checked here, each with a diagnostic naming the file):
- the agent body (``agent.body`` in task.yaml) has three joints, slide x, slide y and hinge z,
  in that order, and the scene has actuators named ``thrust`` and ``turn``;
- every object of task.yaml is a mocap body (its geoms carry the object's tag for rays);
- walls are boxes in geom group 1 of static bodies; they carry the tag ``wall``;
- group 0 (floor, decoration) and group 3 (the agent) are never cast against.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.dsl.names import choices_hint
from mdrlbt.sim.geometry import Walls, yaw_of_quaternion
from mdrlbt.sim.scene_file import scene_path, scene_text_problems, timestep_problem
from mdrlbt.sim.task_loader import WALL_TAG, LoadedTask

WALL_GROUP = 1
OBJECT_GROUP = 2
RAY_GROUPS = np.array([0, 1, 1, 0, 0, 0], dtype=np.uint8)
"""Geom groups rays see: walls and objects (the floor and the agent are excluded)."""
UNTAGGED = -1


@dataclass(frozen=True)
class Scene:
    """A compiled scene with the indices the world reads and writes every step."""

    model: mujoco.MjModel
    agent_body: int
    agent_qpos: int
    """Address of the agent's slide-x joint in qpos; y and yaw follow it."""
    agent_dof: int
    thrust_actuator: int
    turn_actuator: int
    object_mocap: npt.NDArray[np.intp]
    """Mocap index of each object, in task.yaml order."""
    object_home: npt.NDArray[np.float64]
    """Each object's position in the scene file (O, 3): where fixed objects stay."""
    geom_ray_tag: npt.NDArray[np.intp]
    """Ray tag index (into ``rays.detectable_tags``) of each geom, ``UNTAGGED`` otherwise;
    one extra last entry, for geom id -1 (a miss), is ``UNTAGGED``."""
    walls: Walls
    wall_geoms: npt.NDArray[np.intp]
    """Geom ids of the walls, in the order of ``walls``."""
    decision_seconds: float


def _mujoco_line(message: str) -> int:
    found = re.search(r"line(?: number=| )(\d+)", message)
    return int(found.group(1)) if found else 1


def compile_scene_file(path: str) -> mujoco.MjModel:
    """``MjModel`` of an MJCF file; a broken file raises ``DiagnosticError`` with MuJoCo's
    message at the line MuJoCo names."""
    try:
        return mujoco.MjModel.from_xml_path(path)
    except ValueError as error:
        message = " ".join(str(error).split())
        pos = SourcePos(path, _mujoco_line(str(error)), 1)
        raise DiagnosticError(
            [Diagnostic(pos, f"MuJoCo cannot load the scene: {message}", code="mjcf")]
        ) from None


def frictionless_contacts_normal_only(model: mujoco.MjModel) -> None:
    """Geoms (and explicit contact pairs) without any friction make contacts of the normal
    force alone (``condim`` 1). With friction 0 MuJoCo's friction pyramid (``condim`` 3, 4
    or 6) is degenerate: its edges coincide up to MuJoCo's smallest friction (1e-5), and an
    agent pressed into a corner of the fire_rescue arenas was launched at 36 km/s in one
    step. Without friction the two are the same contact, so a scene written with the
    default ``condim`` simulates as it means to. A pair's ``condim`` is the larger of its
    geoms', so a geom with friction keeps its friction against a frictionless one."""
    model.geom_condim[~model.geom_friction.any(axis=1)] = 1
    if model.npair:
        model.pair_dim[~model.pair_friction.any(axis=1)] = 1


def _body_names(model: mujoco.MjModel) -> list[str]:
    return [model.body(i).name for i in range(model.nbody) if model.body(i).name]


def _agent_indices(
    loaded: LoadedTask, model: mujoco.MjModel, problems: list[Diagnostic]
) -> tuple[int, int, int]:
    name = loaded.config.agent.body
    scene_file = loaded.config.scene
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    if body < 0:
        problems.append(
            Diagnostic(
                loaded.pos(("agent", "body")),
                f"agent.body: {scene_file} has no body {name!r}",
                choices_hint(name, _body_names(model), sort=True),
                code="scene-agent",
            )
        )
        return -1, -1, -1
    first, count = int(model.body_jntadr[body]), int(model.body_jntnum[body])
    slide, hinge = mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_HINGE
    expected = [(slide, (1, 0, 0)), (slide, (0, 1, 0)), (hinge, (0, 0, 1))]
    found = [
        (int(model.jnt_type[first + k]), tuple(np.round(model.jnt_axis[first + k], 6)))
        for k in range(count)
    ]
    if found != [(int(kind), axis) for kind, axis in expected]:
        problems.append(
            Diagnostic(
                loaded.pos(("agent", "body")),
                f"agent.body: body {name!r} of {scene_file} must have exactly three joints: "
                "slide along x, slide along y, hinge about z, in that order",
                "planar agents move on slide x, slide y and hinge z joints",
                code="scene-agent",
            )
        )
        return body, -1, -1
    return body, int(model.jnt_qposadr[first]), int(model.jnt_dofadr[first])


def _actuator(loaded: LoadedTask, model: mujoco.MjModel, name: str, problems: list) -> int:
    index = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name)
    if index < 0:
        problems.append(
            Diagnostic(
                loaded.pos(("scene",)),
                f"scene: {loaded.config.scene} has no actuator named {name!r}",
                "the agent needs actuators named 'thrust' (along its heading) and 'turn'",
                code="scene-actuator",
            )
        )
    return index


def _objects(loaded: LoadedTask, model: mujoco.MjModel, problems: list) -> list[int]:
    bodies = []
    for name, spec in loaded.config.objects.items():
        body_name = spec.body or name
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body_name)
        loc = ("objects", name, "body") if spec.body else ("objects", name)
        if body < 0:
            problems.append(
                Diagnostic(
                    loaded.pos(loc, key=spec.body is None),
                    f"objects.{name}: {loaded.config.scene} has no body {body_name!r}",
                    choices_hint(body_name, _body_names(model), sort=True),
                    code="scene-object",
                )
            )
        elif model.body_mocapid[body] < 0:
            problems.append(
                Diagnostic(
                    loaded.pos(loc, key=spec.body is None),
                    f"objects.{name}: body {body_name!r} of {loaded.config.scene} is not a "
                    "mocap body",
                    'add mocap="true" to the body: the task code moves and hides objects',
                    code="scene-object",
                )
            )
        bodies.append(body)
    return bodies


def _wall_geoms(model: mujoco.MjModel) -> npt.NDArray[np.intp]:
    is_wall = (
        (model.geom_group == WALL_GROUP)
        & (model.geom_type == mujoco.mjtGeom.mjGEOM_BOX)
        & (model.body_mocapid[model.geom_bodyid] < 0)
        & (model.body_weldid[model.geom_bodyid] == 0)
    )
    return np.flatnonzero(is_wall)


def _walls(model: mujoco.MjModel, ids: npt.NDArray[np.intp]) -> Walls:
    # static geoms of body 0 are in world coordinates; welded bodies are at their body_pos
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    quat = np.zeros((len(ids), 4))
    for row, geom in enumerate(ids):
        mujoco.mju_mat2Quat(quat[row], data.geom_xmat[geom])
    yaw = yaw_of_quaternion(quat)
    return Walls(
        centre=data.geom_xpos[ids, :2].copy(),
        half=model.geom_size[ids, :2].copy(),
        cos=np.cos(yaw),
        sin=np.sin(yaw),
    )


def _ray_tags(loaded: LoadedTask, model: mujoco.MjModel, object_bodies: list[int]) -> np.ndarray:
    tags = loaded.config.rays.detectable_tags
    tag_index = {tag: index for index, tag in enumerate(tags)}
    geom_tag = np.full(model.ngeom + 1, UNTAGGED, dtype=np.intp)
    if WALL_TAG in tag_index:
        geom_tag[:-1][model.geom_group == WALL_GROUP] = tag_index[WALL_TAG]
    for body, spec in zip(object_bodies, loaded.config.objects.values(), strict=True):
        if spec.tag in tag_index:
            geom_tag[:-1][model.geom_bodyid == body] = tag_index[spec.tag]
    return geom_tag


def _arena_bounds(model: mujoco.MjModel, walls: Walls) -> tuple[np.ndarray, np.ndarray]:
    """The box holding the walls and every finite floor plane (a plane's size is its half
    extents; size 0 is an infinite plane, which bounds nothing)."""
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    boxes = [walls.bounds()]
    for geom in np.flatnonzero(model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE):
        half = model.geom_size[geom, :2]
        if (half > 0).all():
            centre = data.geom_xpos[geom, :2]
            boxes.append((centre - half, centre + half))
    return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)


def _placement_problems(
    loaded: LoadedTask, model: mujoco.MjModel, walls: Walls
) -> list[Diagnostic]:
    """The placement region must lie inside the arena (the box holding the walls and the
    finite floor planes), where navigation and the scene's walls are; a scene without walls
    has no bounds to check."""
    if walls.count == 0:
        return []
    low, high = _arena_bounds(model, walls)
    placement, found = loaded.config.placement, []
    for axis, (given, lowest, highest) in enumerate(
        ((placement.x, low[0], high[0]), (placement.y, low[1], high[1]))
    ):
        name = "xy"[axis]
        if given[0] < lowest - BOUNDS_SLACK or given[1] > highest + BOUNDS_SLACK:
            found.append(
                Diagnostic(
                    loaded.pos(("placement", name)),
                    f"placement.{name}: [{given[0]:g}, {given[1]:g}] reaches outside the arena "
                    f"of {loaded.config.scene} ({name} from {lowest:g} to {highest:g})",
                    "keep the region inside the walls and the floor",
                    code="placement-arena",
                )
            )
    return found


BOUNDS_SLACK = 1e-6
"""Metres a placement region may pass the walls' bounds by (rounding of the wall boxes)."""


def build_scene(loaded: LoadedTask) -> Scene:
    """Compile ``loaded``'s scene and check it against the task file."""
    text_problems = scene_text_problems(loaded)
    if text_problems:
        raise DiagnosticError(text_problems)
    path = str(scene_path(loaded))
    model = compile_scene_file(path)
    frictionless_contacts_normal_only(model)
    problems: list[Diagnostic] = []
    timestep = timestep_problem(float(model.opt.timestep), SourcePos(path, 1, 1))
    if timestep is not None:
        problems.append(timestep)
    agent_body, agent_qpos, agent_dof = _agent_indices(loaded, model, problems)
    thrust = _actuator(loaded, model, "thrust", problems)
    turn = _actuator(loaded, model, "turn", problems)
    bodies = _objects(loaded, model, problems)
    if problems:
        raise DiagnosticError(problems)
    walls = _wall_geoms(model)
    boxes = _walls(model, walls)
    outside = _placement_problems(loaded, model, boxes)
    if outside:
        raise DiagnosticError(outside)
    return Scene(
        model=model,
        agent_body=agent_body,
        agent_qpos=agent_qpos,
        agent_dof=agent_dof,
        thrust_actuator=thrust,
        turn_actuator=turn,
        object_mocap=np.array([model.body_mocapid[b] for b in bodies], dtype=np.intp),
        object_home=np.array([model.body_pos[b] for b in bodies], dtype=np.float64),
        geom_ray_tag=_ray_tags(loaded, model, bodies),
        walls=boxes,
        wall_geoms=walls,
        decision_seconds=float(model.opt.timestep) * loaded.config.substeps,
    )
