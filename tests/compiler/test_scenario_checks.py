"""A tree is checked against the scenario it names without MuJoCo: every name a scenario
node, a Learn node or a brain gives must exist in that scenario, each problem at its place
in the tree file with the valid choices."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from mdrlbt.compiler.scenario_checks import scenario_checks
from mdrlbt.dsl.loader import load_document

EXP3_OBJECTS = (
    "criminal, door, extinguisher1, extinguisher2, extinguisher3, fire1, fire2, victim1, "
    "victim2, victim3"
)
EXP3_TASKS = (
    "catch_criminal, enter_door, put_out_fire1, put_out_fire2, save_victim1, save_victim2, "
    "save_victim3"
)
EXP3_REACHED = "criminal, door, fire1, fire2, victim1, victim2, victim3"
HEADER = "mdrlbt: 1\nscenario: fire_rescue_3\nroot:\n"

CASES = [
    pytest.param(
        "  TaskDone: {task: save_victim}\n",
        [
            "4:14: error: TaskDone: task 'save_victim' is not in scenario fire_rescue_3 "
            f"(did you mean 'save_victim3'? valid: {EXP3_TASKS})"
        ],
        id="task",
    ),
    pytest.param(
        "  Holding: {item: fire1}\n",
        [
            "4:13: error: Holding: item 'fire1' is not in scenario fire_rescue_3 "
            "(valid: extinguisher1, extinguisher2, extinguisher3)"
        ],
        id="item",
    ),
    pytest.param(
        "  MoveTo: {object: dor}\n",
        [
            "4:12: error: MoveTo: object 'dor' is not in scenario fire_rescue_3 "
            f"(did you mean 'door'? valid: {EXP3_OBJECTS})"
        ],
        id="object",
    ),
    pytest.param(
        '  SetNearest: {objects: "victim1, victm2,door", output_key: "{next}"}\n',
        [
            "4:35: error: SetNearest: object 'victm2' is not in scenario fire_rescue_3 "
            f"(did you mean 'victim2'? valid: {EXP3_OBJECTS})"
        ],
        id="one-name-of-a-list-at-its-column",
    ),
    pytest.param(
        '  MoveTo: {object: "{next}"}\n',
        [],
        id="blackboard-entries-are-not-checked",
    ),
    pytest.param(
        "  Learn: {brain: nav, goal: reach, target: extinguisher1}\n",
        [
            "4:36: error: Learn: goal 'reach' needs an object a task reaches of scenario "
            f"fire_rescue_3 as its target, got 'extinguisher1' (valid: {EXP3_REACHED})"
        ],
        id="reach-target",
    ),
    pytest.param(
        "  Learn: {brain: nav, goal: task, target: door}\n",
        [
            "4:35: error: Learn: goal 'task' needs a task of scenario fire_rescue_3 as its "
            f"target, got 'door' (valid: {EXP3_TASKS})"
        ],
        id="task-target",
    ),
    pytest.param(
        "  Learn: {brain: nav, goal: hold, target: fire1}\n",
        [
            "4:35: error: Learn: goal 'hold' needs an item of scenario fire_rescue_3 as its "
            "target, got 'fire1' (valid: extinguisher1, extinguisher2, extinguisher3)"
        ],
        id="hold-target",
    ),
    pytest.param(
        "  Learn: {brain: nav, goal: rech, target: door}\n",
        [
            "4:23: error: Learn: unknown goal 'rech' "
            "(did you mean 'reach'? valid: complete, hold, reach, task)"
        ],
        id="goal",
    ),
    pytest.param(
        "  Learn: {brain: nav, goal: complete}\n",
        [],
        id="complete-needs-no-target",
    ),
]


def _checked(tmp_path: Path, text: str) -> list[str]:
    path = tmp_path / "tree.yaml"
    path.write_text(text, encoding="utf-8")
    prefix = f"{path}:"
    return [str(d).removeprefix(prefix) for d in scenario_checks(load_document(str(path)))]


@pytest.mark.parametrize(("root", "expected"), CASES)
def test_scenario_node_and_learn_names_are_checked(
    tmp_path: Path, root: str, expected: list[str]
) -> None:
    assert _checked(tmp_path, HEADER + root) == expected


def test_brain_observation_groups_and_action_spaces_are_checked(tmp_path: Path) -> None:
    text = (
        "mdrlbt: 1\nscenario: fire_rescue_1\nbrains:\n  nav:\n    algorithm: ppo\n"
        "    observations: [rays, targt, self]\n    actions: move5\n"
        "root:\n  Learn: {brain: nav, goal: reach, target: victim}\n"
    )
    assert _checked(tmp_path, text) == [
        "6:26: error: brain 'nav': unknown observation group 'targt' "
        "(did you mean 'target'? valid: rays, self, target, targets, tasks, waypoint, "
        "waypoints)",
        "7:5: error: brain 'nav': unknown action space 'move5' "
        "(did you mean 'move4'? valid: move4, thrust_turn)",
    ]


@pytest.mark.parametrize("groups", ["rays, waypoint, target, self", "waypoints, tasks"])
def test_waypoint_groups_are_valid_observations(tmp_path: Path, groups: str) -> None:
    text = (
        "mdrlbt: 1\nscenario: fire_rescue_3\nbrains:\n  nav:\n    algorithm: ppo\n"
        f"    observations: [{groups}]\n"
        "root:\n  Learn: {brain: nav, goal: reach, target: victim1}\n"
    )
    assert _checked(tmp_path, text) == []


@pytest.mark.parametrize(
    ("scenario_line", "expected"),
    [
        (
            "scenario: fire_rescue_9\n",
            [
                "2:11: error: unknown scenario 'fire_rescue_9' (did you mean 'fire_rescue_3'? "
                "valid: coins_2d, fire_rescue_1, fire_rescue_2, fire_rescue_3)"
            ],
        ),
        (
            "",
            [
                "3:3: error: MoveTo runs in a scenario, but the tree names none (add 'scenario: "
                "NAME' at the top (built-in: coins_2d, fire_rescue_1, fire_rescue_2, "
                "fire_rescue_3; or a path to a scenario folder of your own))"
            ],
        ),
    ],
    ids=["unknown", "none-named"],
)
def test_the_scenario_itself(tmp_path: Path, scenario_line: str, expected: list[str]) -> None:
    text = f"mdrlbt: 1\n{scenario_line}root:\n  MoveTo: {{object: nothing}}\n"
    assert _checked(tmp_path, text) == expected


def test_a_bad_task_file_is_reported_in_the_task_file(tmp_path: Path) -> None:
    scenario = tmp_path / "mine"
    scenario.mkdir()
    task_text = (
        "scenario: mine\ntime_limit: -1\nplacement: {x: [-7.5, 7.5], y: [-7.5, 7.5]}\n"
        "objects:\n  victim: {tag: victim}\ntasks:\n  save_victim: {reach: victim}\n"
        "rays: {detectable_tags: [wall, victim]}\n"
    )
    (scenario / "task.yaml").write_text(task_text, encoding="utf-8")
    text = f"mdrlbt: 1\nscenario: {scenario}\nroot:\n  MoveTo: {{object: a}}\n"
    tree = tmp_path / "tree.yaml"
    tree.write_text(text, encoding="utf-8")
    found = [str(d) for d in scenario_checks(load_document(str(tree)))]
    task = scenario / "task.yaml"
    assert found == [f"{task}:2:13: error: time_limit: Input should be greater than 0"]


VALIDATE_AND_REPORT = (
    "import sys\n"
    "from mdrlbt import cli\n"
    "try:\n"
    "    cli.main(['validate', sys.argv[1]])\n"
    "except SystemExit as done:\n"
    "    print('exit:', done.code, file=sys.stderr)\n"
    "heavy = sorted(m for m in ('torch', 'mujoco', 'gymnasium', 'numpy') if m in sys.modules)\n"
    "print('heavy:', heavy, file=sys.stderr)\n"
)


def test_validate_checks_the_scenario_without_loading_the_simulator(tmp_path: Path) -> None:
    path = tmp_path / "tree.yaml"
    path.write_text(HEADER + "  MoveTo: {object: dor}\n", encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-c", VALIDATE_AND_REPORT, str(path)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.stdout.splitlines() == [
        f"{path}:4:12: error: MoveTo: object 'dor' is not in scenario fire_rescue_3 "
        f"(did you mean 'door'? valid: {EXP3_OBJECTS})"
    ]
    assert done.stderr.splitlines()[-2:] == ["exit: 2", "heavy: []"]
