"""Bad table files give diagnostics at file:line:col (exit 2, no traceback); every tree of
Table 1 validates and prepares for training."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from mdrlbt.cli import main
from mdrlbt.dsl.diagnostics import DiagnosticError
from mdrlbt.dsl.loader import load_document
from mdrlbt.experiment import load_table

ROOT = Path(__file__).resolve().parents[2]
OWN_TREES = (
    "exp1_sac", "exp1_bt_sac", "exp1_option_ppo", "exp1_option_pre", "exp2_ppo", "exp2_sac",
    "exp2_bt_ppo", "exp3_ppo", "exp3_sac", "exp3_bt_ppo", "exp3_mixed", "coins_bt_ppo",
    "coins_bt_ppo_curiosity", "exp1_bt_nearest",
)  # fmt: skip
GOOD = """\
mdrlbt_experiment: 1
name: t
rows:
  - {id: a, experiment: 1, model: BT, tree: bt.yaml}
  - {id: b, experiment: 1, model: BT_ppo, tree: ppo.yaml, steps: 10}
"""


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    shutil.copyfile(ROOT / "trees" / "exp1_bt.yaml", tmp_path / "bt.yaml")
    shutil.copyfile(ROOT / "trees" / "exp1_bt_ppo.yaml", tmp_path / "ppo.yaml")
    return tmp_path


BAD_TABLES = [
    (GOOD.replace("steps: 10", "stepz: 10"),
     "5:59: error: unknown key 'stepz' in rows.1 (did you mean 'steps'? valid: after, "
     "experiment, id, init_from, model, paper, seeds, steps, tree)"),
    (GOOD.replace("mdrlbt_experiment: 1", "mdrlbt_experiment: 2"),
     "1:20: error: mdrlbt_experiment: Input should be 1"),
    (GOOD.replace("id: b", "id: a"),
     "5:10: error: rows: duplicate id 'a' (its first use is at line 4; give every row its own "
     "id)"),
    (GOOD.replace("steps: 10", "steps: 10, after: [c]"),
     "5:78: error: after: unknown row 'c' (valid: a, b)"),
    (GOOD.replace("steps: 10", "steps: 10, init_from: {planner: a}"),
     "5:82: error: init_from: the tree has no brain 'planner' (valid: navigator)\n"
     "{table}:5:91: error: init_from.planner: row 'a' trains nothing (start from a row with "
     "'steps:' (a trained run))"),
    (GOOD.replace("steps: 10", "steps: 10, init_from: {navigator: a}"),
     "5:93: error: init_from.navigator: row 'a' trains nothing (start from a row with "
     "'steps:' (a trained run))"),
    (GOOD.replace(", steps: 10", ""),
     "5:10: error: row 'b': its tree has learning nodes but no training budget (give the row "
     "'steps: N' (control steps to train), or start every brain from a trained row with "
     "'init_from:')"),
    (GOOD.replace("tree: bt.yaml", "tree: nope.yaml"),
     "4:45: error: tree: no such file 'nope.yaml' (paths are relative to the table file's "
     "folder ({folder}), or name a built-in tree: mdrlbt scenarios lists them)"),
    (GOOD.replace("steps: 10", "steps: -1"),
     "5:66: error: rows.1.steps: Input should be greater than or equal to 0"),
    (GOOD.replace("id: a,", "id: a, after: [b],").replace("steps: 10", "steps: 10, after: [a]"),
     "4:10: error: rows: dependency cycle a -> b -> a (a row can only start from rows that do "
     "not depend on it)"),
    (GOOD + "claims:\n  - {text: x, kind: beats, rows: [a], others: [bb]}\n",
     "7:48: error: others: unknown row 'bb' (did you mean 'b'? valid: a, b)"),
    (GOOD + "claims:\n  - {text: x, kind: wins, rows: [a]}\n",
     "7:21: error: claims.0.kind: Input should be 'beats', 'faster' or 'only_positive'"),
    (GOOD.replace("steps: 10", "steps: 10, seeds: [1, 2, 1]"),
     "5:77: error: seeds: 1 listed twice (list every training seed once)"),
    (GOOD.replace("tree: bt.yaml", "tree: bt.yaml, seeds: [0, 1]"),
     "4:61: error: row 'a' trains nothing: it is evaluated once, with one seed (give it one "
     "seed, or none)"),
    (GOOD.replace("steps: 10", "steps: 10, seeds: [-1]"),
     "5:78: error: rows.1.seeds.0: Input should be greater than or equal to 0"),
    (GOOD + "  - {id: c, experiment: 1, model: pre, tree: ppo.yaml, seeds: [0, 5],\n"
     "     init_from: {navigator: b}}\n",
     "7:29: error: init_from.navigator: row 'b' has no seed 5 (each seed starts from the same "
     "seed of 'b' (its seeds: 0, 1, 2))"),
    (GOOD.replace("steps: 10", "steps: 10, seeds: [0, 1]") + "  - {id: c, experiment: 1, "
     "model: c, tree: ppo.yaml, steps: 5}\nclaims:\n  - {text: x, kind: beats, rows: [b], "
     "others: [c, a]}\n",
     "8:34: error: claim 'x': its rows have different numbers of seeds (b 2, c 3, a 1) (rows "
     "compared seed by seed need as many seeds each (or one))"),
    (GOOD.replace("name: t", "name: !!python/object:os.system t"),
     "2:7: error: name: YAML tag '!!python/object:os.system' is not allowed (write plain "
     "values: mappings, lists, numbers and strings)"),
    ("rows: [\n", "2:1: error: invalid YAML: expected the node content, but found '<stream end>'"),
    ("- a\n", "1:1: error: a table file must be a mapping of keys to values (start with "
     "'mdrlbt_experiment: 1')"),
]  # fmt: skip


@pytest.mark.parametrize(("text", "expected"), BAD_TABLES)
def test_bad_table_is_a_diagnostic(folder: Path, text: str, expected: str) -> None:
    path = folder / "table.yaml"
    path.write_text(text)
    message = f"{path}:{expected.format(folder=folder, table=path)}"
    with pytest.raises(DiagnosticError, match=f"^{re.escape(message)}$"):
        load_table(path)


def test_command_prints_diagnostics_and_exits_2(folder: Path, capsys) -> None:
    path = folder / "table.yaml"
    path.write_text(GOOD.replace("steps: 10", "stepz: 10").replace("tree: bt", "tree: bad"))
    with pytest.raises(SystemExit) as exited:
        main(["experiment", str(path), "--out", str(folder / "out")])
    assert exited.value.code == 2
    assert capsys.readouterr().err == (
        f"{path}:5:59: error: unknown key 'stepz' in rows.1 (did you mean 'steps'? valid: "
        "after, experiment, id, init_from, model, paper, seeds, steps, tree)\n"
    )


def test_unknown_only_row_is_a_diagnostic(folder: Path, capsys) -> None:
    path = folder / "table.yaml"
    path.write_text(GOOD)
    with pytest.raises(SystemExit) as exited:
        main(["experiment", str(path), "--out", str(folder / "out"), "--only", "bb"])
    assert exited.value.code == 2
    assert capsys.readouterr().err == (
        f"{path}:1:1: error: --only: the table has no row 'bb' (did you mean 'b'? valid: a, b)\n"
    )


@pytest.mark.parametrize(
    ("option", "value", "bound"),
    [("--budget-scale", "inf", "less than or equal to 1000"),
     ("--episodes", "100000001", "less than or equal to 100000000")],
)  # fmt: skip
def test_options_beyond_what_a_run_can_reach_are_usage_errors(
    folder: Path, capsys, option: str, value: str, bound: str
) -> None:
    path = folder / "table.yaml"
    path.write_text(GOOD)
    with pytest.raises(SystemExit) as exited:
        main(["experiment", str(path), "--out", str(folder / "out"), option, value])
    assert exited.value.code == 2
    err = capsys.readouterr().err
    inside = [line.strip("│ ").rstrip() for line in err.splitlines() if "│" in line]
    assert " ".join(inside) == f"Invalid value for '{option}': Input should be {bound}"
    assert not (folder / "out").exists()


def test_a_row_started_from_trained_rows_may_train_nothing(folder: Path) -> None:
    path = folder / "table.yaml"
    path.write_text(GOOD + "  - {id: c, experiment: 1, model: c, tree: ppo.yaml, "
                    "init_from: {navigator: b}}\n")  # fmt: skip
    loaded = load_table(path)
    assert [loaded.table.seeds(row) for row in loaded.table.rows] == [[0], [0, 1, 2], [0, 1, 2]]


def test_a_row_names_a_builtin_tree_where_the_table_has_no_such_file(folder: Path) -> None:
    path = folder / "table.yaml"
    path.write_text(
        GOOD.replace("tree: bt.yaml", "tree: trees/exp1_bt.yaml").replace(
            "tree: ppo.yaml", "tree: exp1_bt_ppo.yaml"
        )
    )
    (folder / "ppo.yaml").unlink()
    loaded = load_table(path)
    assert [loaded.tree_path(row) for row in loaded.table.rows] == [
        (ROOT / "trees" / "exp1_bt.yaml").resolve(),
        (ROOT / "trees" / "exp1_bt_ppo.yaml").resolve(),
    ]
    shutil.copyfile(ROOT / "trees" / "exp1_bt_ppo.yaml", folder / "exp1_bt_ppo.yaml")
    loaded = load_table(path)  # a file beside the table wins
    assert loaded.tree_path(loaded.table.rows[1]) == (folder / "exp1_bt_ppo.yaml").resolve()


def test_table1_loads_and_names_every_tree_once() -> None:
    loaded = load_table(ROOT / "experiments" / "table1.yaml")
    trees = [Path(row.tree).stem for row in loaded.table.rows]
    assert len(trees) == len(set(trees))
    assert set(OWN_TREES) <= set(trees)


@pytest.mark.parametrize("name", OWN_TREES)
def test_tree_validates(name: str, capsys) -> None:
    path = ROOT / "trees" / f"{name}.yaml"
    with pytest.raises(SystemExit) as exited:
        main(["validate", str(path)])
    assert exited.value.code == 0
    assert capsys.readouterr().out == f"{path}: ok\n"


@pytest.mark.parametrize("name", OWN_TREES)
def test_tree_prepares_for_training(name: str) -> None:
    """Goals, targets, observation groups and action spaces exist in the scenario."""
    from mdrlbt.run.prepare import prepare

    prepared = prepare(ROOT / "trees" / f"{name}.yaml", 1, 0)
    assert prepared.specs


@pytest.mark.parametrize("name", ["exp1_option_pre", "exp1_bt_nearest"])
def test_navigator_matches_bt_ppo(name: str) -> None:
    """Option_pre and nearest-first start from BT_ppo's navigator: the same observations and
    network, frozen."""
    pre = load_document(str(ROOT / "trees" / f"{name}.yaml")).brains["navigator"]
    ppo = load_document(str(ROOT / "trees" / "exp1_bt_ppo.yaml")).brains["navigator"]
    for field in ("observations", "actions", "network_settings", "action_repeat"):
        assert pre.settings.get(field) == ppo.settings.get(field), field
    assert pre.settings.get("frozen") is True


@pytest.mark.parametrize(
    ("value", "text"),
    [(None, "-"), (0, "-"), (100000, "100,000"), (120000, "120,000"), (1e7, "1e7"),
     (3e7, "3e7"), (2500000, "2,500,000")],
)  # fmt: skip
def test_step_counts_print_as_the_paper_writes_them(value: float | None, text: str) -> None:
    from mdrlbt.experiment.outputs import _steps

    assert _steps(value) == text
