"""``train`` on the real fire_rescue_1 scene with tiny budgets: resume, checkpoints, run dirs."""

from __future__ import annotations

import csv
import os
import re
import signal
from pathlib import Path

import pytest
import torch

from mdrlbt.dsl.diagnostics import DiagnosticError
from mdrlbt.evaluation import load_run
from mdrlbt.learning.checkpoints import latest_checkpoint, read_checkpoint
from mdrlbt.rl.errors import CheckpointError
from mdrlbt.training import RunDirError, train

TREE = """\
mdrlbt: 1
name: tiny
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [target, self]
    actions: move4
    hyperparameters: {batch_size: 32, buffer_size: 96, num_epoch: 2}
    network_settings: {hidden_units: 16, num_layers: 1, normalize: true}
  planner:
    algorithm: ppo
    observations: [tasks]
    hyperparameters: {batch_size: 4, buffer_size: 8, num_epoch: 1}
    network_settings: {hidden_units: 8, num_layers: 1}
root:
  LearningSequence:
    brain: planner
    time_reward: -0.1
    children:
      - Learn: {brain: navigator, goal: reach, target: victim, max_steps: 20}
      - Learn: {brain: navigator, goal: reach, target: fire, max_steps: 20}
"""
RUN = {"seed": 5, "n_envs": 4, "checkpoint_every": 400, "log_every": 200}


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(TREE)
    return path


def brain_weights(checkpoint: Path) -> dict[str, torch.Tensor]:
    brains = read_checkpoint(checkpoint)["brains"]
    return {
        f"{brain}.{module}.{key}": value
        for brain, state in brains.items()
        for module, weights in state["modules"].items()
        if "optimizer" not in module
        for key, value in weights.items()
    }


SAC_PLANNER = """\
  planner:
    algorithm: sac
    observations: [tasks]
    hyperparameters: {batch_size: 8, buffer_size: 500, buffer_init_steps: 0,
                      save_replay_buffer: true}
    network_settings: {hidden_units: 8, num_layers: 1}
"""


@pytest.mark.parametrize("planner", ["ppo", "sac"])
def test_resume_continues_counters_and_reproduces_the_next_update(
    planner: str, tmp_path: Path
) -> None:
    text = TREE
    if planner == "sac":
        start = TREE.index("  planner:")
        text = TREE[:start] + SAC_PLANNER + TREE[TREE.index("root:") :]
    # the schedules end at the same step in both runs (unset, they follow each budget)
    text = text.replace("num_layers: 1}\n", "num_layers: 1}\n    max_steps: 800\n")
    text = text.replace("normalize: true}\n", "normalize: true}\n    max_steps: 800\n")
    tree = tmp_path / "tiny.yaml"
    tree.write_text(text)
    whole = train(tree, 800, tmp_path / "whole", **RUN)
    first = train(tree, 400, tmp_path / "parts", **RUN)
    assert first.steps == 400
    resumed = train(None, 800, tmp_path / "parts", resume=True)
    assert resumed.steps == whole.steps == 800
    assert resumed.episodes == whole.episodes
    ours, theirs = read_checkpoint(resumed.checkpoint), read_checkpoint(whole.checkpoint)
    for name in ("navigator", "planner"):
        assert ours["brains"][name]["counters"] == theirs["brains"][name]["counters"]
    assert ours["brains"]["navigator"]["counters"]["updates"] > 1.0
    assert ours["brains"]["planner"]["counters"]["updates"] > 1.0
    a, b = brain_weights(resumed.checkpoint), brain_weights(whole.checkpoint)
    assert a.keys() == b.keys()
    assert all(torch.equal(a[k], b[k]) for k in a)
    with (tmp_path / "parts" / "metrics.csv").open() as rows:
        steps = [int(float(row["steps"])) for row in csv.DictReader(rows)]
    assert steps == [200, 400, 600, 800]


def test_corrupt_checkpoint_is_a_clear_error(tree: Path, tmp_path: Path) -> None:
    train(tree, 40, tmp_path / "run", **RUN)
    checkpoint = latest_checkpoint(tmp_path / "run")
    assert checkpoint is not None
    checkpoint.write_bytes(b"not a checkpoint")
    message = (
        f"checkpoint {checkpoint}: is damaged or not an mdrlbt checkpoint "
        "(choose an earlier one with --checkpoint STEP)"
    )
    with pytest.raises(CheckpointError, match=f"^{re.escape(message)}$"):
        train(None, 80, tmp_path / "run", resume=True)


def test_existing_run_directory_needs_force(tree: Path, tmp_path: Path) -> None:
    train(tree, 40, tmp_path / "run", **RUN)
    message = (
        f"run directory {tmp_path / 'run'} already exists; pass --force to overwrite it "
        "or --resume to continue it"
    )
    with pytest.raises(RunDirError, match=f"^{re.escape(message)}$"):
        train(tree, 40, tmp_path / "run", **RUN)
    again = train(tree, 40, tmp_path / "run", force=True, **RUN)
    assert again.steps == 40


def test_resume_needs_a_checkpoint(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    message = f"{tmp_path / 'empty'} is not a run directory (no config.json)"
    with pytest.raises(RunDirError, match=f"^{re.escape(message)}$"):
        train(None, 40, tmp_path / "empty", resume=True)


def test_run_directory_holds_config_tree_metrics_and_tensorboard(
    tree: Path, tmp_path: Path
) -> None:
    result = train(tree, 200, tmp_path / "run", **RUN)
    names = sorted(p.name for p in (tmp_path / "run").iterdir())
    assert names == [
        ".lock",
        "checkpoints",
        "config.json",
        "metrics.csv",
        "tensorboard",
        "tiny.yaml",
    ]
    assert any((tmp_path / "run" / "tensorboard").iterdir())
    assert result.checkpoint == latest_checkpoint(tmp_path / "run")
    trained = load_run(tmp_path / "run")
    assert (trained.checkpoint, trained.tree_path) == (
        result.checkpoint,
        tmp_path / "run/tiny.yaml",
    )


def test_evaluate_measures_a_run_directory(tree: Path, tmp_path: Path) -> None:
    from mdrlbt.evaluation import evaluate

    train(tree, 200, tmp_path / "run", **RUN)
    summary, log = evaluate(str(tmp_path / "run"), episodes=6, seed=0, envs=3)
    assert (summary.episodes, summary.envs, log.scores.shape) == (6, 3, (6,))


def test_unknown_goal_target_is_reported_at_its_place(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(TREE.replace("target: fire", "target: fyre"))
    with pytest.raises(DiagnosticError) as caught:
        train(path, 40, tmp_path / "run", **RUN)
    assert str(caught.value) == (
        f"{path}:22:48: error: Learn: goal 'reach' needs an object a task reaches of scenario "
        "fire_rescue_1 as its target, got 'fyre' (did you mean 'fire'? valid: criminal, fire, "
        "victim)"
    )
    assert [d.code for d in caught.value.diagnostics] == ["learning-goal"]


def test_ctrl_c_stops_between_steps_with_a_checkpoint(tree: Path, tmp_path: Path) -> None:
    def interrupt(progress: object) -> None:
        os.kill(os.getpid(), signal.SIGINT)

    result = train(tree, 4000, tmp_path / "run", progress=interrupt, **RUN)
    assert result.interrupted
    assert result.steps == 200  # the first log row, where the interrupt arrived
    assert result.checkpoint == latest_checkpoint(tmp_path / "run")
    resumed = train(None, 400, tmp_path / "run", resume=True)
    assert (resumed.steps, resumed.interrupted) == (400, False)


FROZEN_NAVIGATOR = """\
    init_from: {source}
    frozen: true
"""


def test_init_from_a_run_and_frozen_keeps_the_pretrained_weights(
    tree: Path, tmp_path: Path
) -> None:
    pretrained = train(tree, 400, tmp_path / "pre", **RUN)
    text = TREE.replace(
        "    network_settings: {hidden_units: 16, num_layers: 1, normalize: true}\n",
        "    network_settings: {hidden_units: 16, num_layers: 1, normalize: true}\n"
        + FROZEN_NAVIGATOR.format(source=tmp_path / "pre"),
    )
    option_pre = tmp_path / "option_pre.yaml"
    option_pre.write_text(text)
    result = train(option_pre, 400, tmp_path / "option", **RUN)
    before = read_checkpoint(pretrained.checkpoint)["brains"]
    after = read_checkpoint(result.checkpoint)["brains"]
    weights = before["navigator"]["modules"]["network"]
    assert all(
        torch.equal(value, after["navigator"]["modules"]["network"][key])
        for key, value in weights.items()
    )
    assert after["navigator"]["counters"]["updates"] == 0.0
    assert after["planner"]["counters"]["updates"] > 0.0


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            "observations: [target, self]",
            "observations: [target, selff]",
            "7:28: error: brain 'navigator': unknown observation group 'selff' (did you mean "
            "'self'? valid: rays, self, target, targets, tasks, waypoint, waypoints)",
        ),
        (
            "actions: move4",
            "actions: move5",
            "8:5: error: brain 'navigator': unknown action space 'move5' (did you mean "
            "'move4'? valid: move4, thrust_turn)",
        ),
    ],
)
def test_brain_spaces_the_scenario_lacks_are_reported(
    old: str, new: str, message: str, tmp_path: Path
) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(TREE.replace(old, new))
    with pytest.raises(DiagnosticError) as caught:
        train(path, 40, tmp_path / "run", **RUN)
    assert str(caught.value) == f"{path}:{message}"
    assert not (tmp_path / "run").exists()


def test_train_reports_every_scenario_problem_at_once_as_validate_does(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from mdrlbt import cli

    path = tmp_path / "bad.yaml"
    text = TREE.replace("target: fire", "target: fyre").replace("actions: move4", "actions: move5")
    path.write_text(text.replace("observations: [target, self]", "observations: [target, selff]"))
    with pytest.raises(DiagnosticError) as caught:
        train(path, 40, tmp_path / "run", **RUN)
    found = caught.value.diagnostics
    assert [d.code for d in found] == ["brain-observations", "brain-actions", "learning-goal"]
    validated = CliRunner().invoke(cli.app, ["validate", str(path)])
    assert validated.exit_code == 2
    assert validated.stdout.splitlines() == [str(d) for d in found]
    assert not (tmp_path / "run").exists()


def test_init_from_a_brain_of_other_sizes_names_the_mismatch(tree: Path, tmp_path: Path) -> None:
    train(tree, 40, tmp_path / "pre", **RUN)
    wider = TREE.replace("hidden_units: 16", "hidden_units: 24")
    path = tmp_path / "wider.yaml"
    path.write_text(wider)
    checkpoint = latest_checkpoint(tmp_path / "pre")
    message = (
        f"checkpoint {checkpoint}: navigator.network.layers.0.weight has shape (2, 11, 16) "
        "there but (2, 11, 24) in this tree (observations, actions or network_settings differ)"
    )
    with pytest.raises(CheckpointError, match=f"^{re.escape(message)}$"):
        train(path, 40, tmp_path / "run", init_from=tmp_path / "pre", **RUN)


def test_learning_settings_from_the_blackboard_are_refused(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(TREE.replace("max_steps: 20}", 'max_steps: "{limit}"}', 1))
    with pytest.raises(DiagnosticError) as caught:
        train(path, 40, tmp_path / "run", **RUN)
    assert str(caught.value) == (
        f"{path}:21:64: error: Learn: port 'max_steps' must be a value, not a blackboard "
        "entry (learning nodes read their settings once, when the tree is built)"
    )
