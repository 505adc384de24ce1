"""``mdrlbt validate`` refuses what ``train`` would: non-finite settings, buffers larger than
the machine's memory, learning nodes without a scenario; each at its key's file:line:col."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.compiler import memory_checks
from mdrlbt.compiler.memory_checks import machine_memory, size_text

runner = CliRunner()
TREE = """\
mdrlbt: 1
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [rays, target, self]
    actions: move4
    hyperparameters:
      buffer_size: 8192
      learning_rate: 3.0e-4
    rewards: {success_reward: 1.0}
root:
  Learn: {brain: navigator, goal: reach, target: victim}
"""


def _validate(tmp_path: Path, text: str) -> tuple[int, list[str]]:
    path = tmp_path / "t.yaml"
    path.write_text(text, encoding="utf-8")
    result = runner.invoke(cli.app, ["validate", str(path)])
    return result.exit_code, [line.removeprefix(f"{path}:") for line in result.stdout.splitlines()]


def test_the_tree_itself_is_ok(tmp_path: Path) -> None:
    assert _validate(tmp_path, TREE) == (0, [" ok"])


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        (
            "learning_rate: 3.0e-4",
            "learning_rate: .inf",
            "10:7: error: brain 'navigator': hyperparameters.learning_rate: Input should be a "
            "finite number, got inf",
        ),
        (
            "learning_rate: 3.0e-4",
            "learning_rate: -.inf",
            "10:7: error: brain 'navigator': hyperparameters.learning_rate: Input should be a "
            "finite number, got -inf",
        ),
        (
            "success_reward: 1.0",
            "success_reward: .nan",
            "11:15: error: brain 'navigator': rewards.success_reward: Input should be a finite "
            "number, got nan",
        ),
    ],
    ids=["inf", "minus-inf", "nan-reward"],
)
def test_non_finite_settings_are_refused(tmp_path: Path, old: str, new: str, expected: str) -> None:
    assert _validate(tmp_path, TREE.replace(old, new)) == (2, [expected])


def test_a_non_finite_port_number_is_refused(tmp_path: Path) -> None:
    text = TREE.replace("target: victim}", "target: victim, step_penalty: '1e999'}")
    code, lines = _validate(tmp_path, text)
    assert (code, lines) == (
        2,
        ["13:58: error: Learn: port 'step_penalty' expects a finite number, got '1e999'"],
    )


def test_buffers_larger_than_the_machines_memory_are_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(memory_checks, "machine_memory", lambda: 16 * 1024**3)
    code, lines = _validate(tmp_path, TREE.replace("buffer_size: 8192", "buffer_size: 1e11"))
    # 77 observations (55 ray floats, 4 target, 7 self) as two float32 rows, a 4-way action
    # with its two masks (16 bytes), rewards, steps, log-probabilities, slot and two flags
    row = 2 * 77 * 4 + 16 + 22
    assert (code, lines) == (
        2,
        [
            f"9:7: error: brain 'navigator': its buffers need {size_text(1e11 * row)} "
            "(100000000000 transitions of 77 observations): more than this machine's 16.0 GiB "
            "of memory (lower hyperparameters.buffer_size)"
        ],
    )


def test_the_machines_memory_is_read_from_the_system() -> None:
    memory = machine_memory()
    assert memory is not None and memory > 2**20


def test_a_learning_tree_without_a_scenario_is_refused(tmp_path: Path) -> None:
    text = TREE.replace("scenario: fire_rescue_1\n", "")
    assert _validate(tmp_path, text) == (
        2,
        [
            "12:3: error: Learn runs in a scenario, but the tree names none (add 'scenario: "
            "NAME' at the top (built-in: coins_2d, fire_rescue_1, fire_rescue_2, fire_rescue_3; "
            "or a path to a scenario folder of your own))"
        ],
    )


def test_train_refuses_the_same_buffers(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.run.prepare import prepare

    monkeypatch.setattr(memory_checks, "machine_memory", lambda: 16 * 1024**3)
    path = tmp_path / "t.yaml"
    path.write_text(TREE.replace("buffer_size: 8192", "buffer_size: 1e11"), encoding="utf-8")
    with pytest.raises(DiagnosticError) as raised:
        prepare(path, 4, 0)
    assert [d.code for d in raised.value.diagnostics] == ["brain.memory"]
    assert str(raised.value.diagnostics[0].pos) == f"{path}:9:7"


def test_the_estimate_counts_every_column_of_the_buffers() -> None:
    from mdrlbt.compiler.memory_checks import transition_bytes
    from mdrlbt.rl.buffers import TransitionStore
    from mdrlbt.rl.transitions import ActionSpace

    for discrete, size in ((True, 4), (False, 2)):
        store = TransitionStore(10, 77, ActionSpace(discrete=discrete, size=size))
        columns = [value for value in vars(store).values() if hasattr(value, "nbytes")]
        assert sum(column.nbytes for column in columns) == 10 * transition_bytes(77, discrete, size)


def test_a_learning_port_holding_a_blackboard_entry_is_refused(tmp_path: Path) -> None:
    text = TREE.replace("goal: reach, target: victim", "goal: reach, target: '{aim}'")
    assert _validate(tmp_path, text) == (
        2,
        [
            "13:42: error: Learn: port 'target' must be a value, not a blackboard entry "
            "(learning nodes read their settings once, when the tree is built)"
        ],
    )


CONTINUOUS_WITH_MOVE_TO = TREE.replace("actions: move4", "actions: thrust_turn").replace(
    "root:\n  Learn: {brain: navigator, goal: reach, target: victim}\n",
    "root:\n  Sequence:\n    children:\n"
    "      - Learn: {brain: navigator, goal: reach, target: victim}\n"
    "      - MoveTo: {object: fire}\n",
)


def test_move_to_beside_a_continuous_brain_is_refused(tmp_path: Path) -> None:
    assert _validate(tmp_path, CONTINUOUS_WITH_MOVE_TO) == (
        2,
        [
            "16:9: error: MoveTo steers with the move4 actions, but brain 'navigator' acts in "
            "thrust_turn: the tree's actions are all of one space (give brain 'navigator' "
            "'actions: move4', or leave MoveTo out)"
        ],
    )


def test_train_refuses_move_to_beside_a_continuous_brain(tmp_path: Path) -> None:
    from mdrlbt.dsl.diagnostics import DiagnosticError
    from mdrlbt.run.prepare import prepare

    path = tmp_path / "t.yaml"
    path.write_text(CONTINUOUS_WITH_MOVE_TO, encoding="utf-8")
    with pytest.raises(DiagnosticError) as raised:
        prepare(path, 2, 0)
    assert [(d.code, str(d.pos)) for d in raised.value.diagnostics] == [
        ("scenario-actions", f"{path}:16:9")
    ]
