"""``mdrlbt train`` and ``mdrlbt plot``: exit codes, exact messages, a tiny run, resuming."""

from __future__ import annotations

import errno
import json
import os
from pathlib import Path

import pytest
import typer
from train_helpers import TREE, metric_steps, run_cli, summary_of

from mdrlbt.training import Progress, train


def test_a_tree_trains_into_runs_stem_for_its_brains_max_steps(
    app: typer.Typer, tree: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    tree.write_text(TREE.replace("# no max_steps: the brain follows --steps", "max_steps: 300"))
    code, out, err = run_cli(app, "train", tree, "--envs", "4", "--seed", "3")
    assert (code, err.count("Traceback")) == (0, 0), err
    found = summary_of(out)
    run = Path("runs/tiny")
    assert (found["run"], found["steps"]) == (str(run), "300")
    assert found["checkpoint"] == str(run / "checkpoints" / "step_000000000300.pt")
    assert sorted(p.name for p in run.iterdir()) == [
        ".lock", "checkpoints", "config.json", "metrics.csv", "tensorboard", "tiny.yaml",
    ]  # fmt: skip
    assert metric_steps(run) == [300]


def test_resume_continues_the_run_to_the_new_budget(
    app: typer.Typer, tree: Path, tmp_path: Path
) -> None:
    run = tmp_path / "run"
    first = run_cli(app, "train", tree, "--steps", "200", "--envs", "4", "--run-dir", run)
    assert first[0] == 0, first[2]
    code, out, err = run_cli(app, "train", "--resume", "--steps", "400", "--run-dir", run)
    assert code == 0, err
    assert summary_of(out)["steps"] == "400"
    assert metric_steps(run) == [200, 400]
    names = sorted(p.name for p in (run / "checkpoints").iterdir())
    assert names == ["step_000000000200.pt", "step_000000000400.pt"]


def test_a_trained_run_evaluates_through_eval(app: typer.Typer, tree: Path, tmp_path: Path) -> None:
    run = tmp_path / "run"
    assert run_cli(app, "train", tree, "--steps", "100", "--envs", "2", "--run-dir", run)[0] == 0
    code, out, err = run_cli(app, "eval", run, "--episodes", "3", "--envs", "3", "--json")
    assert code == 0, err
    assert '"episodes": 3' in out


def test_stochastic_eval_samples_where_greedy_eval_does_not(
    app: typer.Typer, tree: Path, tmp_path: Path
) -> None:
    run = tmp_path / "run"
    assert run_cli(app, "train", tree, "--steps", "100", "--envs", "2", "--run-dir", run)[0] == 0
    args = ("eval", run, "--episodes", "4", "--envs", "4", "--seed", "3", "--json")
    greedy = [run_cli(app, *args)[1] for _ in range(2)]
    sampled = [run_cli(app, *args, "--stochastic")[1] for _ in range(2)]
    assert greedy[0] == greedy[1]  # seeded: both modes repeat exactly
    assert sampled[0] == sampled[1]
    assert greedy[0] != sampled[0]


def write_run(app: typer.Typer, tree: Path, run: Path) -> None:
    code, _, err = run_cli(app, "train", tree, "--steps", "100", "--envs", "2", "--run-dir", run)
    assert code == 0, err


RUN_DIR_ERRORS = [
    (
        "exists",
        ["--steps", "100"],
        "mdrlbt train: run directory {run} already exists; pass --force to overwrite it or "
        "--resume to continue it",
    ),
    (
        "trained",
        ["--resume", "--steps", "100"],
        "mdrlbt train: {run} has already trained 100 steps; pass --steps above 100 to train "
        "it further",
    ),
    (
        "damaged",
        ["--resume", "--steps", "200"],
        "mdrlbt train: checkpoint {checkpoint}: is damaged or not an mdrlbt checkpoint "
        "(choose an earlier one with --checkpoint STEP)",
    ),
    (
        "no config",
        ["--resume"],
        "mdrlbt train: {run} is not a run directory (no config.json)",
    ),
]


@pytest.mark.parametrize(
    ("case", "args", "message"), RUN_DIR_ERRORS, ids=[c[0] for c in RUN_DIR_ERRORS]
)
def test_run_directories_that_cannot_be_used_exit_2_with_one_line(
    app: typer.Typer, tree: Path, tmp_path: Path, case: str, args: list[str], message: str
) -> None:
    run = tmp_path / "run"
    write_run(app, tree, run)
    checkpoint = run / "checkpoints" / "step_000000000100.pt"
    if case == "damaged":
        checkpoint.write_bytes(b"not a checkpoint")
    if case == "no config":
        (run / "config.json").unlink()
    code, out, err = run_cli(app, "train", tree, "--run-dir", run, *args)
    assert (code, out) == (2, "")
    assert err.splitlines() == [message.format(run=run, checkpoint=checkpoint)]


TAMPERED_CONFIGS = [
    ("tree_file", "../../etc/passwd.yaml", "'tree_file' is '../../etc/passwd.yaml', not the name "
     "of a file in the run directory"),
    ("tree_file", 5, "'tree_file' is 5, not the name of a file in the run directory"),
    ("n_envs", -3, "'n_envs' is -3, not a whole number of at least 1"),
    ("seed", 1.5, "'seed' is 1.5, not a whole number of at least 0"),
    ("checkpoint_every", "10", "'checkpoint_every' is '10', not a whole number of at least 1"),
    ("steps", True, "'steps' is True, not a whole number of at least 0"),
    ("scenario_file", ["a"], "'scenario_file' is ['a'], not a path"),
]  # fmt: skip


def test_a_changed_config_is_one_line_for_train_and_eval(
    app: typer.Typer, tree: Path, tmp_path: Path
) -> None:
    run = tmp_path / "run"
    write_run(app, tree, run)
    config = run / "config.json"
    written = json.loads(config.read_text())
    for key, value, problem in TAMPERED_CONFIGS:
        config.write_text(json.dumps({**written, key: value}))
        for command in (["train", "--resume", "--steps", "200", "--run-dir", run], ["eval", run]):
            code, out, err = run_cli(app, *command)
            assert (code, out) == (2, ""), key
            assert err.splitlines() == [
                f"mdrlbt {command[0]}: {config}: {problem} (mdrlbt train wrote it otherwise; "
                "it was changed)"
            ]


def test_resume_without_a_checkpoint_says_to_start_it_fresh(
    app: typer.Typer, tree: Path, tmp_path: Path
) -> None:
    run = tmp_path / "run"
    write_run(app, tree, run)
    for checkpoint in (run / "checkpoints").iterdir():
        checkpoint.unlink()
    code, _, err = run_cli(app, "train", "--resume", "--run-dir", run)
    assert code == 2
    assert err.splitlines() == [
        f"mdrlbt train: cannot resume {run}: it holds no checkpoint (start it without --resume)"
    ]


def test_force_replaces_an_existing_run(app: typer.Typer, tree: Path, tmp_path: Path) -> None:
    run = tmp_path / "run"
    write_run(app, tree, run)
    code, out, err = run_cli(
        app, "train", tree, "--steps", "50", "--envs", "2", "--run-dir", run, "--force"
    )
    assert code == 0, err
    assert summary_of(out)["steps"] == "50"
    assert sorted(p.name for p in (run / "checkpoints").iterdir()) == ["step_000000000050.pt"]


CONFLICTS = [
    (
        ["--resume", "--force"],
        "mdrlbt train: --resume and --force contradict each other (give one)",
    ),
    (
        ["--resume", "--init-from", "runs/other"],
        "mdrlbt train: --init-from starts a new run; a resumed run continues from its own "
        "checkpoint",
    ),
    (
        ["--checkpoint", "100"],
        "mdrlbt train: --checkpoint chooses where --resume continues (a new run starts brains "
        "from another run with --init-from)",
    ),
]


@pytest.mark.parametrize(("args", "message"), CONFLICTS)
def test_contradicting_options_exit_2(
    app: typer.Typer, tmp_path: Path, args: list[str], message: str
) -> None:
    code, out, err = run_cli(app, "train", "--run-dir", tmp_path / "run", *args)
    assert (code, out, err.splitlines()) == (2, "", [message])


def test_init_from_a_run_without_checkpoints_exits_2(
    app: typer.Typer, tree: Path, tmp_path: Path
) -> None:
    empty = tmp_path / "empty"
    empty.mkdir()
    args = ["--steps", "50", "--envs", "2", "--run-dir", tmp_path / "run", "--init-from", empty]
    code, _, err = run_cli(app, "train", tree, *args)
    assert code == 2
    assert err.splitlines() == [
        f"mdrlbt train: checkpoint {empty}: holds no checkpoint (checkpoints/*.pt)"
    ]


BAD_TREES = [
    (
        "observations: [target, self]",
        "observations: [target, selfie]",
        "{tree}:7:28: error: brain 'navigator': unknown observation group 'selfie' (did you "
        "mean 'self'? valid: rays, self, target, targets, tasks, waypoint, waypoints)",
    ),
    (
        "target: fire}",
        "target: water}",
        "{tree}:16:48: error: Learn: goal 'reach' needs an object a task reaches of scenario "
        "fire_rescue_1 as its target, got 'water' (valid: criminal, fire, victim)",
    ),
    (
        "actions: move4",
        "actions: move5",
        "{tree}:8:5: error: brain 'navigator': unknown action space 'move5' (did you mean "
        "'move4'? valid: move4, thrust_turn)",
    ),
]


@pytest.mark.parametrize(("old", "new", "message"), BAD_TREES)
def test_bad_trees_print_diagnostics_and_exit_2(
    app: typer.Typer, tmp_path: Path, old: str, new: str, message: str
) -> None:
    tree = tmp_path / "bad.yaml"
    tree.write_text(TREE.replace(old, new))
    code, out, err = run_cli(app, "train", tree, "--run-dir", tmp_path / "run")
    assert (code, out) == (2, "")
    assert err.splitlines() == [message.format(tree=tree)]
    assert not (tmp_path / "run").exists()


def test_a_missing_tree_file_is_a_diagnostic(app: typer.Typer, tmp_path: Path) -> None:
    missing = tmp_path / "missing.yaml"
    code, _, err = run_cli(app, "train", missing, "--run-dir", tmp_path / "run")
    assert code == 2
    assert err.splitlines() == [f"{missing}:1:1: error: file not found (check the path)"]


def test_a_run_directory_the_file_system_refuses_exits_2(
    app: typer.Typer, tree: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # a read-only or special file system (/proc) passes the permission check, even for root
    def read_only(self: Path, *args: object, **kwargs: object) -> None:
        raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(self))

    monkeypatch.setattr(Path, "mkdir", read_only)
    run = tmp_path / "run"
    code, out, err = run_cli(app, "train", tree, "--steps", "100", "--run-dir", run)
    assert (code, out) == (2, "")
    assert err.splitlines() == [
        f"mdrlbt train: --run-dir: {run} cannot be made (Read-only file system)"
    ]


def test_progress_reports_every_brain(tree: Path, tmp_path: Path) -> None:
    seen: list[Progress] = []
    train(tree, 240, tmp_path / "run", n_envs=4, progress=seen.append, log_every=120)
    assert [p.steps for p in seen] == [120, 240]
    (brain,) = seen[-1].brains
    assert (brain.name, brain.updates) == ("navigator", 1)  # one buffer of 128 transitions
    assert 128 <= brain.steps <= 240


def test_plot_writes_a_png_of_several_runs(app: typer.Typer, tree: Path, tmp_path: Path) -> None:
    runs = [tmp_path / "a", tmp_path / "b"]
    for run in runs:
        write_run(app, tree, run)
    out = tmp_path / "curves.png"
    code, stdout, err = run_cli(app, "plot", *runs, "--out", out)
    assert code == 0, err
    assert stdout.splitlines() == [f"{out}: curves of a, b"]
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


PLOT_ERRORS = [
    ("missing", "mdrlbt plot: {run} has no metrics.csv (train it first with mdrlbt train)"),
    (
        "header only",
        "mdrlbt plot: {csv}: no rows yet (the first is written after one log interval)",
    ),
    ("short row", "mdrlbt plot: {csv}:2: 2 values, the header has 3"),
    ("text", "mdrlbt plot: {csv}:2: score_mean is 'high', not a number"),
]
PLOT_FILES = {
    "header only": "steps,episodes,score_mean\n",
    "short row": "steps,episodes,score_mean\n100,4\n",
    "text": "steps,episodes,score_mean\n100,4,high\n",
}


@pytest.mark.parametrize(("case", "message"), PLOT_ERRORS, ids=[c[0] for c in PLOT_ERRORS])
def test_plot_of_unreadable_metrics_exits_2(
    app: typer.Typer, tmp_path: Path, case: str, message: str
) -> None:
    run = tmp_path / "run"
    run.mkdir()
    if case in PLOT_FILES:
        (run / "metrics.csv").write_text(PLOT_FILES[case])
    code, _, err = run_cli(app, "plot", run, "--out", tmp_path / "c.png")
    assert code == 2
    assert err.splitlines() == [message.format(run=run, csv=run / "metrics.csv")]
    assert not (tmp_path / "c.png").exists()
