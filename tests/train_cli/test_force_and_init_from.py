"""``train --force`` replaces only a run directory; ``--init-from`` matches brains by name."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import typer
from train_helpers import SMALL, TREE, run_cli, same, summary_of, weights

from mdrlbt.learning.checkpoints import checkpoint_path, read_checkpoint
from mdrlbt.training import train
from mdrlbt.training.run_dir import RUN_MARKER

# ---- --force replaces only a run directory


def test_force_refuses_the_folder_holding_the_tree(app: typer.Typer, tmp_path: Path) -> None:
    folder = tmp_path / "work"
    folder.mkdir()
    tree = folder / "my_tree.yaml"
    tree.write_text(TREE)
    (folder / "notes.txt").write_text("mine")
    code, out, err = run_cli(app, "train", tree, "--run-dir", folder, "--force", "--steps", "50")
    assert (code, out) == (2, "")
    assert err.splitlines() == [
        f"mdrlbt train: --force refuses to replace {folder}: it holds the tree file {tree} "
        "(copy the tree elsewhere first, or choose another --run-dir)"
    ]
    assert sorted(p.name for p in folder.iterdir()) == ["my_tree.yaml", "notes.txt"]


def test_force_refuses_the_current_folder(
    app: typer.Typer, tree: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    here = tmp_path / "here"
    here.mkdir()
    (here / "thesis.tex").write_text("mine")
    monkeypatch.chdir(here)
    code, out, err = run_cli(app, "train", tree, "--run-dir", ".", "--force", "--steps", "50")
    assert (code, out) == (2, "")
    assert err.splitlines() == [
        "mdrlbt train: --force refuses to replace .: it is the current folder of this shell "
        "(give a run folder below it)"
    ]
    code, _, err = run_cli(app, "train", tree, "--run-dir", "..", "--force", "--steps", "50")
    assert code == 2
    assert err.splitlines() == [
        "mdrlbt train: --force refuses to replace ..: it is a parent folder of this shell "
        "(give a run folder below it)"
    ]
    assert (here / "thesis.tex").read_text() == "mine"


def test_force_refuses_a_folder_that_is_not_a_run(
    app: typer.Typer, tree: Path, tmp_path: Path
) -> None:
    photos = tmp_path / "photos"
    photos.mkdir()
    (photos / "a.jpg").write_bytes(b"jpg")
    (photos / "config.json").write_text('{"camera": "x"}')
    code, _, err = run_cli(app, "train", tree, "--run-dir", photos, "--force", "--steps", "50")
    assert code == 2
    assert err.splitlines() == [
        f"mdrlbt train: --force refuses to replace {photos}: it is not a run directory of "
        "mdrlbt (no config.json written by mdrlbt train); choose another --run-dir"
    ]
    assert sorted(p.name for p in photos.iterdir()) == ["a.jpg", "config.json"]


def test_force_refuses_a_run_holding_other_files(app: typer.Typer, tree: Path, run: Path) -> None:
    (run / "notes.txt").write_text("mine")
    (run / "checkpoints" / "best.pt").write_bytes(b"mine")
    code, _, err = run_cli(app, "train", tree, "--run-dir", run, "--force", "--steps", "50")
    assert code == 2
    assert err.splitlines() == [
        f"mdrlbt train: --force refuses to replace {run}: it holds files that are not the "
        "run's: checkpoints/best.pt, notes.txt (move them away first)"
    ]
    assert (run / "notes.txt").read_text() == "mine"
    assert checkpoint_path(run, 200).is_file()


def test_force_replaces_a_run_written_before_the_run_marker(
    app: typer.Typer, tree: Path, run: Path
) -> None:
    config = json.loads((run / "config.json").read_text())
    del config[RUN_MARKER]
    (run / "config.json").write_text(json.dumps(config))
    code, out, err = run_cli(
        app, "train", tree, "--run-dir", run, "--force", "--steps", "50", "--envs", "2"
    )
    assert code == 0, err
    assert summary_of(out)["steps"] == "50"
    assert json.loads((run / "config.json").read_text())[RUN_MARKER] == "mdrlbt-run/1"


def test_force_with_init_from_the_same_run_reads_it_first(
    app: typer.Typer, tree: Path, run: Path
) -> None:
    before = weights(checkpoint_path(run, 200), "navigator")
    args = ["--run-dir", run, "--force", "--init-from", run, "--steps", "20", "--envs", "2"]
    code, out, err = run_cli(app, "train", tree, *args)
    assert code == 0, err
    source = checkpoint_path(run, 200)
    assert err.splitlines()[0] == (
        f"mdrlbt train: init: brain 'navigator' starts from {source} brain 'navigator' "
        "(--init-from)"
    )
    assert sorted(p.name for p in (run / "checkpoints").iterdir()) == ["step_000000000020.pt"]
    after = read_checkpoint(checkpoint_path(run, 20))["brains"]["navigator"]
    assert after["counters"]["updates"] == 0.0  # 20 steps: no update yet, the weights as loaded
    assert same(before, weights(checkpoint_path(run, 20), "navigator"))


# ---- --init-from matches brains by name

TWO_BRAINS = TREE.replace(
    "root:",
    """\
  helper:
    algorithm: ppo
    observations: [target, self]
    actions: move4
    hyperparameters: {batch_size: 32, buffer_size: 128, num_epoch: 1}
    network_settings: {hidden_units: 16, num_layers: 1, normalize: true}
root:""",
).replace(
    "{brain: navigator, goal: reach, target: fire}", "{brain: helper, goal: reach, target: fire}"
)


def test_init_from_a_run_loads_brains_of_the_same_name_only(
    app: typer.Typer, run: Path, tmp_path: Path
) -> None:
    tree = tmp_path / "two.yaml"
    tree.write_text(TWO_BRAINS)
    new = tmp_path / "new"
    args = ["--run-dir", new, "--init-from", run, "--steps", "20", "--envs", "2"]
    code, _, err = run_cli(app, "train", tree, *args)
    assert code == 0, err
    source = checkpoint_path(run, 200)
    assert err.splitlines()[:2] == [
        f"mdrlbt train: init: brain 'navigator' starts from {source} brain 'navigator' "
        "(--init-from)",
        f"mdrlbt train: init: brain 'helper' starts fresh ({run} has no brain 'helper'; map "
        f"one with --init-from {run}:SOURCE=helper)",
    ]
    trained = weights(source, "navigator")
    assert same(trained, weights(checkpoint_path(new, 20), "navigator"))
    assert not same(trained, weights(checkpoint_path(new, 20), "helper"))


def test_init_from_maps_a_brain_of_another_name_explicitly(
    app: typer.Typer, run: Path, tmp_path: Path
) -> None:
    tree = tmp_path / "two.yaml"
    tree.write_text(TWO_BRAINS)
    new = tmp_path / "new"
    args = ["--init-from", f"{run}:navigator=helper", "--init-from", run]
    code, _, err = run_cli(
        app, "train", tree, "--run-dir", new, *args, "--steps", "20", "--envs", "2"
    )
    assert code == 0, err
    source = checkpoint_path(run, 200)
    assert err.splitlines()[:2] == [
        f"mdrlbt train: init: brain 'navigator' starts from {source} brain 'navigator' "
        "(--init-from)",
        f"mdrlbt train: init: brain 'helper' starts from {source} brain 'navigator' (--init-from)",
    ]
    trained = weights(source, "navigator")
    assert same(trained, weights(checkpoint_path(new, 20), "helper"))


def test_a_brains_own_init_from_names_the_brain_to_start_from(
    app: typer.Typer, run: Path, tmp_path: Path
) -> None:
    tree = tmp_path / "two.yaml"
    own = f"    init_from: {run}:navigator\nroot:"
    tree.write_text(TWO_BRAINS.replace("root:", own))
    new = tmp_path / "new"
    args = ["--run-dir", new, "--steps", "20", "--envs", "2"]
    code, _, err = run_cli(app, "train", tree, *args)
    assert code == 0, err
    source = checkpoint_path(run, 200)
    assert err.splitlines()[:2] == [
        "mdrlbt train: init: brain 'navigator' starts fresh (no init_from names it)",
        f"mdrlbt train: init: brain 'helper' starts from {source} brain 'navigator' (its "
        "init_from)",
    ]
    assert same(weights(source, "navigator"), weights(checkpoint_path(new, 20), "helper"))


INIT_ERRORS = [
    (
        "{run}:navigator=pilot",
        "mdrlbt train: --init-from {run}:navigator=pilot: this tree has no brain 'pilot' (its "
        "brains: navigator)",
    ),
    (
        "{run}:pilot=navigator",
        "mdrlbt train: checkpoint {checkpoint}: has no brain 'pilot' (it has: navigator)",
    ),
    (
        "{run}:navigator",
        "mdrlbt train: --init-from {run}:navigator: give RUN, or RUN:SOURCE=BRAIN to start this "
        "tree's brain BRAIN from RUN's brain SOURCE",
    ),
]


@pytest.mark.parametrize(("value", "message"), INIT_ERRORS)
def test_init_from_mappings_that_cannot_work_exit_2(
    app: typer.Typer, tree: Path, run: Path, tmp_path: Path, value: str, message: str
) -> None:
    args = ["--init-from", value.format(run=run), "--steps", "20"]
    code, _, err = run_cli(app, "train", tree, "--run-dir", tmp_path / "new", *args)
    assert code == 2
    checkpoint = checkpoint_path(run, 200)
    assert err.splitlines() == [message.format(run=run, checkpoint=checkpoint)]
    assert not (tmp_path / "new").exists()


def test_init_from_a_run_with_none_of_the_brains_says_how_to_map(
    app: typer.Typer, run: Path, tmp_path: Path
) -> None:
    tree = tmp_path / "other.yaml"
    tree.write_text(TREE.replace("navigator", "pilot"))
    args = ["--init-from", run, "--steps", "20"]
    code, _, err = run_cli(app, "train", tree, "--run-dir", tmp_path / "new", *args)
    assert code == 2
    assert err.splitlines() == [
        f"mdrlbt train: checkpoint {checkpoint_path(run, 200)}: has none of this tree's "
        f"brains (pilot; it has: navigator); map one with --init-from {run}:SOURCE=BRAIN"
    ]


SAC_TREE = """\
mdrlbt: 1
name: sac
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [target, self]
    actions: move4
    hyperparameters: {batch_size: 32, buffer_size: 96, num_epoch: 1}
    network_settings: {hidden_units: 16, num_layers: 1, normalize: true}
  planner:
    algorithm: sac
    observations: [tasks]
    hyperparameters: {batch_size: 8, buffer_size: 500}
    network_settings: {hidden_units: 8, num_layers: 1}
root:
  LearningSequence:
    brain: planner
    children:
      - Learn: {brain: navigator, goal: reach, target: victim, max_steps: 20}
      - Learn: {brain: navigator, goal: reach, target: fire, max_steps: 20}
"""


def test_init_from_loads_sac_brains(tmp_path: Path) -> None:
    tree = tmp_path / "sac.yaml"
    tree.write_text(SAC_TREE)
    first = train(tree, 400, tmp_path / "first", **SMALL)
    lines: list[str] = []
    source = tmp_path / "first"
    again = train(tree, 2, tmp_path / "again", n_envs=2, init_from=source, notice=lines.append)
    assert lines == [
        f"init: brain 'navigator' starts from {first.checkpoint} brain 'navigator' (--init-from)",
        f"init: brain 'planner' starts from {first.checkpoint} brain 'planner' (--init-from)",
    ]
    for brain in ("navigator", "planner"):
        assert same(weights(first.checkpoint, brain), weights(again.checkpoint, brain))


def test_init_from_a_one_brain_run_leaves_the_sac_planner_fresh(
    app: typer.Typer, run: Path, tmp_path: Path
) -> None:
    tree = tmp_path / "sac.yaml"
    tree.write_text(SAC_TREE)
    new = tmp_path / "new"
    args = ["--init-from", run, "--steps", "2", "--envs", "2"]
    code, _, err = run_cli(app, "train", tree, "--run-dir", new, *args)
    assert code == 0, err
    source = checkpoint_path(run, 200)
    assert err.splitlines()[:2] == [
        f"mdrlbt train: init: brain 'navigator' starts from {source} brain 'navigator' "
        "(--init-from)",
        f"mdrlbt train: init: brain 'planner' starts fresh ({run} has no brain 'planner'; map "
        f"one with --init-from {run}:SOURCE=planner)",
    ]
    assert same(weights(source, "navigator"), weights(checkpoint_path(new, 2), "navigator"))


def test_init_from_a_brain_of_another_algorithm_says_so(
    app: typer.Typer, run: Path, tmp_path: Path
) -> None:
    tree = tmp_path / "sac.yaml"
    tree.write_text(SAC_TREE)
    args = ["--init-from", f"{run}:navigator=planner", "--steps", "20"]
    code, _, err = run_cli(app, "train", tree, "--run-dir", tmp_path / "new", *args)
    assert code == 2
    assert err.splitlines() == [
        f"mdrlbt train: checkpoint {checkpoint_path(run, 200)}: brain 'navigator' there learns "
        "with ppo, brain 'planner' here with sac (start it from a brain of the same algorithm)"
    ]
