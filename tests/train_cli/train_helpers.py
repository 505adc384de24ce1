"""What the tests of the training commands share: a tiny tree, the app, running it."""

from __future__ import annotations

import csv
import re
from pathlib import Path

import torch
import typer
from typer.testing import CliRunner

from mdrlbt.cli.eval_render import register as register_eval
from mdrlbt.cli.plot import register as register_plot
from mdrlbt.cli.train import register as register_train
from mdrlbt.learning.checkpoints import read_checkpoint
from mdrlbt.testing import small_tree

TREE = small_tree(
    hyperparameters="{batch_size: 32, buffer_size: 128, num_epoch: 1}",
    normalize=True,
    extra_settings=("# no max_steps: the brain follows --steps",),
    max_steps=None,
)
SUMMARY = re.compile(
    r"(?P<run>\S+): (?P<steps>\d+) steps, (?P<episodes>\d+) episodes, last score "
    r"(?P<score>-?\d+\.\d|—); checkpoint (?P<checkpoint>\S+)"
)


def make_app() -> typer.Typer:
    app = typer.Typer(pretty_exceptions_enable=False)
    app.callback()(lambda: None)
    for register in (register_train, register_plot, register_eval):
        register(app)
    return app


def run_cli(app: typer.Typer, *args: str | Path) -> tuple[int, str, str]:
    result = CliRunner().invoke(app, [str(a) for a in args])
    return result.exit_code, result.stdout, result.stderr


def summary_of(stdout: str) -> re.Match[str]:
    first, second = stdout.splitlines()
    found = SUMMARY.fullmatch(first)
    assert found is not None, first
    assert second == f"evaluate it with: mdrlbt eval {found['run']}"
    return found


def metric_steps(run: Path) -> list[int]:
    with (run / "metrics.csv").open(newline="") as rows:
        return [int(row["steps"]) for row in csv.DictReader(rows)]


SMALL = {"n_envs": 2, "checkpoint_every": 100, "log_every": 100}


def weights(checkpoint: Path, brain: str) -> dict[str, torch.Tensor]:
    modules = read_checkpoint(checkpoint)["brains"][brain]["modules"]
    return {
        f"{module}.{key}": value
        for module, state in modules.items()
        if "optimizer" not in module
        for key, value in state.items()
    }


def same(a: dict[str, torch.Tensor], b: dict[str, torch.Tensor]) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
