"""Which scenario a tree names, and scenarios whose files are broken: each gives a diagnostic
at its place in the scenario's own files, never a traceback or an endless run."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from mdrlbt.compiler.scenario_checks import scenario_checks, scenario_task_file
from mdrlbt.dsl.diagnostics import DiagnosticError
from mdrlbt.dsl.loader import load_document
from mdrlbt.evaluation import evaluate
from mdrlbt.sim.scenario_catalog import SCENARIOS_DIR, find_task_file
from mdrlbt.sim.task_loader import load_task
from mdrlbt.sim.world import World

BUILT_IN = SCENARIOS_DIR / "fire_rescue_1"
MOVE_TO_VICTIM = "mdrlbt: 1\nscenario: {scenario}\nroot:\n  MoveTo: {{object: victim}}\n"


def _copy(folder: Path) -> Path:
    shutil.copytree(BUILT_IN, folder)
    return folder


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert old in text
    path.write_text(text.replace(old, new), encoding="utf-8")


def _diagnostics(raised: pytest.ExceptionInfo[DiagnosticError]) -> list[str]:
    return [str(d) for d in raised.value.diagnostics]


def test_a_bare_name_is_the_built_in_scenario_even_beside_a_folder_of_that_name(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    local = _copy(tmp_path / "fire_rescue_1")
    (local / "task.yaml").write_text("scenario: broken\n", encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    tree = tmp_path / "t.yaml"
    tree.write_text(MOVE_TO_VICTIM.format(scenario="fire_rescue_1"), encoding="utf-8")
    assert find_task_file("fire_rescue_1") == BUILT_IN / "task.yaml"
    assert scenario_task_file(load_document(str(tree))) == BUILT_IN / "task.yaml"
    assert scenario_checks(load_document(str(tree))) == []
    assert find_task_file("./fire_rescue_1") == Path("fire_rescue_1/task.yaml")


def test_a_relative_scenario_path_is_read_from_the_tree_files_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    mine = _copy(tmp_path / "trees" / "mine")
    _edit(mine / "task.yaml", "time_limit: 30.0", "time_limit: 2.0")
    tree = tmp_path / "trees" / "t.yaml"
    tree.write_text(MOVE_TO_VICTIM.format(scenario="./mine"), encoding="utf-8")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert scenario_task_file(load_document(str(tree))) == mine / "task.yaml"
    summary, _ = evaluate(str(tree), episodes=2, envs=2, seed=0)
    assert summary.time_max == pytest.approx(2.0)


def test_a_scenario_path_that_is_not_there_says_where_it_looked(tmp_path: Path) -> None:
    tree = tmp_path / "t.yaml"
    tree.write_text(MOVE_TO_VICTIM.format(scenario="../nowhere"), encoding="utf-8")
    with pytest.raises(DiagnosticError) as raised:
        scenario_task_file(load_document(str(tree)))
    assert _diagnostics(raised) == [
        f"{tree}:2:11: error: unknown scenario '../nowhere' (no folder with a task.yaml (nor a "
        f"task file) at {tmp_path / '../nowhere'}; a relative path is read from the tree "
        "file's folder; built-in scenarios: coins_2d, fire_rescue_1, fire_rescue_2, "
        "fire_rescue_3)"
    ]


@pytest.mark.parametrize(
    ("data", "expected"),
    [
        (
            b"scenario: x\nsc\x00ene: scene.xml\n",
            "2:3: error: binary file: it contains a NUL byte (task files are UTF-8 text (.yaml))",
        ),
        (
            b"scenario: x\nscene: \xff\n",
            "2:8: error: invalid UTF-8: byte 0xff cannot start or continue a character "
            "(save the file as UTF-8)",
        ),
        (
            b"scenario: x\nscene: a\x01b\n",
            "2:9: error: invalid YAML: character U+0001 is not allowed",
        ),
        (
            b"scenario: &a x\nscene: *a\n",
            "2:8: error: YAML aliases (*name) are not allowed (write the value out in full: "
            "task files hold plain values)",
        ),
    ],
    ids=["nul", "utf8", "control", "alias"],
)
def test_an_unreadable_task_file_is_a_diagnostic_at_its_place(
    tmp_path: Path, data: bytes, expected: str
) -> None:
    path = tmp_path / "task.yaml"
    path.write_bytes(data)
    with pytest.raises(DiagnosticError) as raised:
        load_task(path)
    assert _diagnostics(raised) == [f"{path}:{expected}"]


def test_a_nul_byte_in_the_scene_is_a_diagnostic_at_its_line(tmp_path: Path) -> None:
    folder = _copy(tmp_path / "mine")
    scene = folder / "scene.xml"
    _edit(scene, '<option timestep="0.02"', '<option\x00 timestep="0.02"')
    with pytest.raises(DiagnosticError) as raised:
        World(folder, n_envs=1)
    assert _diagnostics(raised) == [
        f"{scene}:6:10: error: binary file: it contains a NUL byte (scene files are UTF-8 text "
        "(MJCF .xml))"
    ]


@pytest.mark.parametrize("value", ["nan", "inf", "-0.02", "0", "soon"])
def test_a_timestep_that_is_not_a_finite_positive_number_is_refused(
    tmp_path: Path, value: str
) -> None:
    folder = _copy(tmp_path / "mine")
    scene = folder / "scene.xml"
    _edit(scene, 'timestep="0.02"', f'timestep="{value}"')
    tree = tmp_path / "t.yaml"
    tree.write_text(MOVE_TO_VICTIM.format(scenario="./mine"), encoding="utf-8")
    expected = [
        f"{scene}:6:21: error: option timestep must be a finite number of seconds above 0, "
        f"got '{value}' (e.g. <option timestep=\"0.02\"/>)"
    ]
    assert [str(d) for d in scenario_checks(load_document(str(tree)))] == expected
    with pytest.raises(DiagnosticError) as raised:
        World(folder, n_envs=1)
    assert _diagnostics(raised) == expected


def test_infinite_numbers_in_a_task_file_are_refused(tmp_path: Path) -> None:
    folder = _copy(tmp_path / "mine")
    task = folder / "task.yaml"
    _edit(task, "time_limit: 30.0", "time_limit: .inf")
    with pytest.raises(DiagnosticError) as raised:
        load_task(task)
    assert _diagnostics(raised) == [
        f"{task}:8:13: error: time_limit: Input should be a finite number"
    ]


def test_a_placement_region_with_no_room_is_refused(tmp_path: Path) -> None:
    task = _copy(tmp_path / "mine") / "task.yaml"
    _edit(task, "y: [-7.5, 7.5]", "y: [-0.3, 0.3]")
    with pytest.raises(DiagnosticError) as raised:
        load_task(task)
    assert _diagnostics(raised) == [
        f"{task}:12:6: error: placement.y: the region [-0.3, 0.3] has no room for object "
        "'victim' (radius 0.4 m needs more than 0.8 m) (widen the placement region or make "
        "the footprints smaller)"
    ]


def test_a_placement_region_outside_the_arena_is_refused(tmp_path: Path) -> None:
    folder = _copy(tmp_path / "mine")
    _edit(folder / "task.yaml", "x: [-7.5, 7.5]", "x: [-7.5, 30]")
    with pytest.raises(DiagnosticError) as raised:
        World(folder, n_envs=1)
    assert _diagnostics(raised) == [
        f"{folder / 'task.yaml'}:11:6: error: placement.x: [-7.5, 30] reaches outside the "
        "arena of scene.xml (x from -8.5 to 8.5) (keep the region inside the walls and the "
        "floor)"
    ]


def test_a_placement_region_the_walls_fill_is_a_diagnostic(tmp_path: Path) -> None:
    folder = _copy(tmp_path / "mine")
    _edit(folder / "task.yaml", "x: [-7.5, 7.5]", "x: [7.2, 8.2]")
    with pytest.raises(DiagnosticError) as raised:
        World(folder, n_envs=1)
    assert _diagnostics(raised) == [
        f"{folder / 'task.yaml'}:10:1: error: cannot place 'agent' clear of the walls and of "
        "the other objects in 1024 tries: enlarge the placement region or reduce radii and "
        "distances"
    ]


def test_move_to_in_a_scene_without_walls_reaches_its_object(tmp_path: Path) -> None:
    folder = _copy(tmp_path / "open")
    scene = folder / "scene.xml"
    kept = [line for line in scene.read_text().splitlines() if 'class="wall" pos=' not in line]
    scene.write_text("\n".join(kept) + "\n", encoding="utf-8")
    _edit(folder / "task.yaml", "[wall, victim, fire, criminal]", "[victim, fire, criminal]")
    _edit(folder / "task.yaml", "time_limit: 30.0", "time_limit: 20.0")
    tree = tmp_path / "t.yaml"
    tree.write_text(
        MOVE_TO_VICTIM.format(scenario="./open").replace(
            "  MoveTo: {object: victim}\n",
            "  Sequence:\n    children:\n"
            + "".join(f"      - MoveTo: {{object: {o}}}\n" for o in ("victim", "fire", "criminal")),
        ),
        encoding="utf-8",
    )
    summary, _ = evaluate(str(tree), episodes=4, envs=2, seed=0)
    assert summary.completion_rate == 1.0


def test_a_non_finite_number_anywhere_in_the_scene_is_refused(tmp_path: Path) -> None:
    folder = _copy(tmp_path / "mine")
    scene = folder / "scene.xml"
    _edit(
        scene,
        '<body name="victim" mocap="true" pos="-4 4 0.3">',
        '<body name="victim" mocap="true" pos="-4 nan 0.3">',
    )
    _edit(scene, 'gravity="0 0 -9.81"', 'gravity="0 0 -1e999"')
    tree = tmp_path / "t.yaml"
    tree.write_text(MOVE_TO_VICTIM.format(scenario="./mine"), encoding="utf-8")
    expected = [
        f"{scene}:6:62: error: <option> gravity='0 0 -1e999' holds a number that is not finite "
        "(write finite numbers: MuJoCo would simulate nan)",
        f"{scene}:40:43: error: <body> pos='-4 nan 0.3' holds a number that is not finite "
        "(write finite numbers: MuJoCo would simulate nan)",
    ]
    assert [str(d) for d in scenario_checks(load_document(str(tree)))] == expected
    with pytest.raises(DiagnosticError) as raised:
        World(folder, n_envs=1)
    assert _diagnostics(raised) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("", "1:1: error: empty file (an MJCF scene starts with <mujoco>)"),
        (
            '<root BTCPP_format="4"/>\n',
            "1:1: error: the document element is <root> (an MJCF scene starts with <mujoco>)",
        ),
        (
            '<!DOCTYPE m [<!ENTITY a "b">]>\n<mujoco/>\n',
            "1:1: error: a <!DOCTYPE> is not allowed (scene files cannot declare entities or "
            "load external files; remove the DOCTYPE)",
        ),
    ],
    ids=["empty", "not-mjcf", "doctype"],
)
def test_a_scene_that_is_not_mjcf_is_a_diagnostic(tmp_path: Path, text: str, expected: str) -> None:
    folder = _copy(tmp_path / "mine")
    scene = folder / "scene.xml"
    scene.write_text(text, encoding="utf-8")
    with pytest.raises(DiagnosticError) as raised:
        World(folder, n_envs=1)
    assert _diagnostics(raised) == [f"{scene}:{expected}"]


def test_a_ray_fan_larger_than_ml_agents_allows_is_refused(tmp_path: Path) -> None:
    task = _copy(tmp_path / "mine") / "task.yaml"
    _edit(task, "rays_per_direction: 5", "rays_per_direction: 100000000")
    with pytest.raises(DiagnosticError) as raised:
        load_task(task)
    assert _diagnostics(raised) == [
        f"{task}:34:23: error: rays.rays_per_direction: Input should be less than or equal to 50"
    ]


def test_the_files_a_scene_includes_are_checked_too(tmp_path: Path) -> None:
    folder = _copy(tmp_path / "mine")
    scene = folder / "scene.xml"
    _edit(
        scene,
        "  <worldbody>",
        '  <include file="parts.xml"/>\n  <include file="zero"/>\n  <worldbody>',
    )
    (folder / "parts.xml").write_text('<mujoco>\n  <option timestep="inf"/>\n</mujoco>\n')
    os.symlink("/dev/zero", folder / "zero")
    with pytest.raises(DiagnosticError) as raised:
        World(folder, n_envs=1)
    assert _diagnostics(raised) == [
        f"{scene}:20:18: error: <include> file 'zero' is not a regular file (looked for "
        f"{folder / 'zero'})",
        f"{folder / 'parts.xml'}:2:21: error: option timestep must be a finite number of "
        "seconds above 0, got 'inf' (e.g. <option timestep=\"0.02\"/>)",
    ]


def test_an_open_floor_with_one_obstacle_bounds_the_arena_by_the_floor(tmp_path: Path) -> None:
    folder = _copy(tmp_path / "open")
    scene = folder / "scene.xml"
    kept = [
        line
        for line in scene.read_text().splitlines()
        if 'class="wall" pos=' not in line or "wall_north" in line
    ]
    text = "\n".join(kept).replace(
        'pos="0 8.125 0.5" size="8.25 0.125 0.5"', 'pos="0 0 0.5" size="1 0.125 0.5"'
    )
    scene.write_text(text + "\n", encoding="utf-8")
    world = World(folder, n_envs=2)
    assert world.scene.walls.count == 1


def test_a_task_file_that_is_not_a_regular_file_is_named(tmp_path: Path) -> None:
    folder = tmp_path / "mine"
    folder.mkdir()
    os.symlink("/dev/zero", folder / "task.yaml")
    tree = tmp_path / "t.yaml"
    tree.write_text(MOVE_TO_VICTIM.format(scenario="./mine"), encoding="utf-8")
    assert [str(d) for d in scenario_checks(load_document(str(tree)))] == [
        f"{folder / 'task.yaml'}:1:1: error: not a regular file (give a .yaml file)"
    ]


def test_an_agent_distance_beyond_the_region_is_refused(tmp_path: Path) -> None:
    task = _copy(tmp_path / "mine") / "task.yaml"
    _edit(task, "min_agent_distance: 2.0", "min_agent_distance: 30")
    with pytest.raises(DiagnosticError) as raised:
        load_task(task)
    assert _diagnostics(raised) == [
        f"{task}:14:23: error: placement.min_agent_distance: 30 m is as far as the region "
        "reaches (21.2 m corner to corner): no object can be placed that far from the agent "
        "(lower min_agent_distance or widen the placement region)"
    ]
