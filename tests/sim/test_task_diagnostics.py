"""Bad task files and scenes give exact file:line:col diagnostics, never a traceback."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from mdrlbt.dsl.diagnostics import DiagnosticError
from mdrlbt.sim.task_loader import load_task
from mdrlbt.sim.world import SCENARIOS_DIR, World

VALID = """\
scenario: tiny
time_limit: 30.0
placement: {x: [-7.5, 7.5], y: [-7.5, 7.5]}
objects:
  victim: {tag: victim}
tasks:
  save_victim: {reach: victim}
rays: {detectable_tags: [wall, victim]}
"""

CASES = [
    (
        VALID.replace("time_limit: 30.0", "time_limit: -1"),
        ["2:13: error: time_limit: Input should be greater than 0"],
    ),
    (
        VALID.replace("{tag: victim}", "{tag: victim, radus: 1}"),
        [
            "5:25: error: unknown key 'radus' in objects.victim (did you mean 'radius'? valid: "
            "body, fits, item, motion, placement, presence, radius, reach_radius, tag)"
        ],
    ),
    (
        VALID.replace("{reach: victim}", "{reach: victm}"),
        [
            "7:24: error: tasks.save_victim.reach: unknown object 'victm' "
            "(did you mean 'victim'? valid: victim)"
        ],
    ),
    (
        VALID.replace("x: [-7.5, 7.5]", "x: [7.5, -7.5]"),
        ["3:16: error: placement.x: must be [low, high] with low < high"],
    ),
    (
        VALID.replace("time_limit: 30.0\n", ""),
        ["1:1: error: missing key 'time_limit' in <top level>"],
    ),
    (
        VALID.replace("[wall, victim]", "[wall, vicitm]"),
        [
            "8:32: error: rays.detectable_tags: no object has tag 'vicitm' "
            "(did you mean 'victim'? valid: victim, wall)"
        ],
    ),
    (
        VALID + "gym: {observations: [rays, selfs]}\n",
        [
            "9:28: error: gym.observations: unknown observation group 'selfs' "
            "(did you mean 'self'? valid: rays, self, target, targets, tasks, waypoint, "
            "waypoints)"
        ],
    ),
    (
        VALID.replace("{reach: victim}", "{reach: victim, needs_item: true}"),
        [
            "7:44: error: tasks.save_victim needs an item but no item fits 'victim' "
            "(add 'victim' to the fits of an item object)"
        ],
    ),
    (
        VALID + "scene: !!python/object/apply:os.system [echo]\n",
        [
            "9:8: error: scene: YAML tag '!!python/object/apply:os.system' is not allowed "
            "(write plain values: task files hold mappings, lists, numbers and strings)"
        ],
    ),
    (
        "objects: [1, 2\ntasks: {}\n",
        ["2:6: error: invalid YAML: expected ',' or ']', but got ':'"],
    ),
    (
        "- 1\n- 2\n",
        [
            "1:1: error: a task file must be a mapping of keys to values "
            "(start with 'scenario: <name>')"
        ],
    ),
]


@pytest.mark.parametrize(("text", "expected"), CASES)
def test_bad_task_files_give_exact_diagnostics(
    tmp_path: Path, text: str, expected: list[str]
) -> None:
    path = tmp_path / "task.yaml"
    path.write_text(text)
    with pytest.raises(DiagnosticError) as raised:
        load_task(path)
    assert [str(d) for d in raised.value.diagnostics] == [f"{path}:{e}" for e in expected]


def _scenario_copy(tmp_path: Path) -> Path:
    folder = tmp_path / "fire_rescue_1"
    shutil.copytree(SCENARIOS_DIR / "fire_rescue_1", folder)
    return folder


def test_broken_mjcf_names_the_file_and_mujocos_message(tmp_path: Path) -> None:
    folder = _scenario_copy(tmp_path)
    scene = folder / "scene.xml"
    lines = scene.read_text().splitlines()
    lines.insert(20, "    <bogus/>")
    scene.write_text("\n".join(lines))
    with pytest.raises(DiagnosticError) as raised:
        World(folder, n_envs=1)
    assert [str(d) for d in raised.value.diagnostics] == [
        f"{scene}:21:1: error: MuJoCo cannot load the scene: XML Error: Schema violation: "
        "unrecognized element Element 'bogus', line 21"
    ]


def test_task_objects_must_be_mocap_bodies_of_the_scene(tmp_path: Path) -> None:
    folder = _scenario_copy(tmp_path)
    scene = folder / "scene.xml"
    text = scene.read_text().replace('name="fire" mocap="true"', 'name="blaze" mocap="true"')
    scene.write_text(text.replace('name="criminal" mocap="true"', 'name="criminal"'))
    with pytest.raises(DiagnosticError) as raised:
        World(folder, n_envs=1)
    task = folder / "task.yaml"
    assert [str(d) for d in raised.value.diagnostics] == [
        f"{task}:17:3: error: objects.fire: scene.xml has no body 'fire' (valid: agent, "
        "blaze, criminal, victim, world)",
        f"{task}:18:3: error: objects.criminal: body 'criminal' of scene.xml is not a mocap "
        'body (add mocap="true" to the body: the task code moves and hides objects)',
    ]


def test_unknown_scenario_lists_the_valid_ones() -> None:
    with pytest.raises(DiagnosticError) as raised:
        World("fire_rescue_9", n_envs=1)
    assert [str(d) for d in raised.value.diagnostics] == [
        "fire_rescue_9:1:1: error: unknown scenario 'fire_rescue_9' "
        "(did you mean 'fire_rescue_3'? valid: coins_2d, fire_rescue_1, fire_rescue_2, "
        "fire_rescue_3)"
    ]
