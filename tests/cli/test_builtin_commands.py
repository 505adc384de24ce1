"""The built-in scenarios and trees by name: a tree argument that is no file names one,
``mdrlbt scenarios`` lists them and ``mdrlbt init`` copies one (``tests/test_wheel.py`` runs
the same from an installed wheel)."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.package_data import (
    builtin_path,
    builtin_scenarios,
    builtin_trees,
    existing_or_builtin,
    scenarios_dir,
    trees_dir,
)

CHECKOUT = Path(__file__).resolve().parents[2]
runner = CliRunner()


@pytest.fixture(autouse=True)
def elsewhere(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Every test runs in an empty folder outside the checkout."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_the_checkout_reads_its_own_folders() -> None:
    assert scenarios_dir() == CHECKOUT / "scenarios"
    assert trees_dir() == CHECKOUT / "trees"


@pytest.mark.parametrize(
    ("given", "found"),
    [
        ("trees/exp1_bt.yaml", "trees/exp1_bt.yaml"),
        ("./trees/exp1_bt.yaml", "trees/exp1_bt.yaml"),
        ("exp1_bt", "trees/exp1_bt.yaml"),
        ("exp1_bt.yaml", "trees/exp1_bt.yaml"),
        ("examples/counter", "trees/examples/counter.yaml"),
        ("experiments/table1.yaml", "experiments/table1.yaml"),
        ("scenarios/coins_2d", "scenarios/coins_2d"),
    ],
)
def test_a_path_that_is_no_file_names_a_builtin(given: str, found: str) -> None:
    assert builtin_path(given) == CHECKOUT / found


@pytest.mark.parametrize("given", ["trees/exp9.yaml", "exp9", "fire_rescue_1", "runs/x"])
def test_other_paths_name_none(given: str) -> None:
    assert builtin_path(given) is None
    assert existing_or_builtin(Path(given)) == Path(given)


def test_a_file_of_the_user_wins(elsewhere: Path) -> None:
    (elsewhere / "trees").mkdir()
    own = elsewhere / "trees" / "exp1_bt.yaml"
    own.write_text("mdrlbt: 1\nroot: AlwaysSuccess\n", encoding="utf-8")
    assert existing_or_builtin(Path("trees/exp1_bt.yaml")) == Path("trees/exp1_bt.yaml")


def test_validate_reads_a_builtin_tree_from_elsewhere() -> None:
    result = runner.invoke(cli.app, ["validate", "trees/exp1_bt.yaml", "exp1_bt_ppo"])
    assert result.exit_code == 0
    assert result.stdout == (
        f"{CHECKOUT / 'trees/exp1_bt.yaml'}: ok\n{CHECKOUT / 'trees/exp1_bt_ppo.yaml'}: ok\n"
    )


def test_convert_never_rewrites_a_builtin_tree() -> None:
    result = runner.invoke(cli.app, ["convert", "trees/exp1_bt.yaml", "--in-place"])
    assert result.exit_code == 2
    assert result.stderr == (
        f"mdrlbt convert: {CHECKOUT / 'trees/exp1_bt.yaml'} is a built-in tree; copy it first "
        "(mdrlbt init exp1_bt)\n"
    )


def test_scenarios_lists_every_builtin() -> None:
    result = runner.invoke(cli.app, ["scenarios"])
    assert result.exit_code == 0
    listed = [line.split()[0] for line in result.stdout.splitlines() if line.startswith("  ")]
    assert listed == [each.name for each in builtin_scenarios() + builtin_trees()]
    assert "exp1_bt" in listed
    assert "examples/multi_file" in listed


def test_init_copies_a_scenario_that_a_tree_then_uses(elsewhere: Path) -> None:
    result = runner.invoke(cli.app, ["init", "coins_2d"])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in (elsewhere / "coins_2d").iterdir()) == ["scene.xml", "task.yaml"]
    assert runner.invoke(cli.app, ["init", "coins_bt_ppo"]).exit_code == 0
    tree = elsewhere / "coins_bt_ppo.yaml"
    text = tree.read_text(encoding="utf-8").replace("scenario: coins_2d", "scenario: ./coins_2d")
    tree.write_text(text, encoding="utf-8")
    result = runner.invoke(cli.app, ["validate", "coins_bt_ppo.yaml"])
    assert (result.exit_code, result.stdout) == (0, "coins_bt_ppo.yaml: ok\n")


def test_init_copies_a_multi_file_example_whole(elsewhere: Path) -> None:
    assert runner.invoke(cli.app, ["init", "examples/multi_file"]).exit_code == 0
    original = CHECKOUT / "trees" / "examples" / "multi_file"
    files = sorted(p.relative_to(original) for p in original.rglob("*.xml"))
    assert files == sorted(
        p.relative_to(elsewhere / "multi_file") for p in elsewhere.rglob("*.xml")
    )


def test_init_refuses_an_unknown_name() -> None:
    result = runner.invoke(cli.app, ["init", "fire_rescue_9"])
    assert result.exit_code == 2
    assert result.stderr.startswith(
        "mdrlbt init: no built-in scenario or tree 'fire_rescue_9'; did you mean 'fire_rescue_3'?"
    )


def test_init_never_overwrites(elsewhere: Path) -> None:
    (elsewhere / "exp1_bt.yaml").write_text("mine\n", encoding="utf-8")
    result = runner.invoke(cli.app, ["init", "exp1_bt"])
    assert result.exit_code == 2
    assert result.stderr == (
        "mdrlbt init: exp1_bt.yaml exists already; remove it or copy into another --to folder\n"
    )
    assert (elsewhere / "exp1_bt.yaml").read_text(encoding="utf-8") == "mine\n"
