"""A non-editable install works outside the checkout: the wheel built from the checkout is
installed into a fresh virtual environment, and its ``mdrlbt`` finds the built-in scenarios
and trees as package data from a folder that holds none of them: ``validate``, ``eval``,
``train`` and ``experiment`` (a table of its own naming built-in trees, and the built-in
Table 1 by name).

The wheel is built and installed once for the module (about a minute and a half, most of
it installing torch from pip's cache without compiling its bytecode)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import zipfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

CHECKOUT = Path(__file__).resolve().parents[1]
SOURCES = ("mdrlbt", "scenarios", "trees", "pyproject.toml", "setup.py", "MANIFEST.in", "README.md")


@dataclass(frozen=True)
class Installed:
    wheel: Path
    bin: Path
    work: Path
    """An empty folder outside the checkout, the commands' working directory."""

    def run(self, *args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
        env["OMP_NUM_THREADS"] = "1"
        done = subprocess.run(
            [str(self.bin / "mdrlbt"), *args],
            cwd=self.work,
            env=env,
            capture_output=True,
            text=True,
            timeout=300,
        )
        if check:
            assert done.returncode == 0, done.stdout + done.stderr
        return done


def _copy_sources(target: Path) -> None:
    """The files a wheel is built from (the working tree as it is, caches left out)."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "_data")
    for name in SOURCES:
        source = CHECKOUT / name
        if source.is_dir():
            shutil.copytree(source, target / name, ignore=ignore)
        else:
            shutil.copyfile(source, target / name)
    (target / "experiments").mkdir()
    for table in (CHECKOUT / "experiments").glob("*.yaml"):
        shutil.copyfile(table, target / "experiments" / table.name)


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Installed]:
    root = tmp_path_factory.mktemp("wheel")
    source, dist, venv, work = root / "src", root / "dist", root / "venv", root / "work"
    for folder in (source, work):
        folder.mkdir()
    _copy_sources(source)
    pip = [sys.executable, "-m", "pip"]
    subprocess.run(
        [*pip, "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(dist), str(source)],
        check=True,
        capture_output=True,
    )
    wheel = next(dist.glob("mdrlbt-*.whl"))
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    subprocess.run(
        [*pip, "--python", str(venv / "bin" / "python"), "install", "-q", "--no-compile"]
        + ["-c", str(CHECKOUT / "constraints.txt"), str(wheel)],
        check=True,
        capture_output=True,
    )
    yield Installed(wheel, venv / "bin", work)


def test_the_wheel_carries_every_builtin_file(installed: Installed) -> None:
    names = set(zipfile.ZipFile(installed.wheel).namelist())
    for folder in ("scenarios", "trees"):
        for path in (CHECKOUT / folder).rglob("*"):
            if path.suffix in (".yaml", ".xml"):
                relative = path.relative_to(CHECKOUT).as_posix()
                assert f"mdrlbt/_data/{relative}" in names
    assert "mdrlbt/_data/experiments/table1.yaml" in names
    assert {name.split("/")[0] for name in names} == {"mdrlbt", "mdrlbt-0.1.0.dist-info"}


def test_validate_finds_a_builtin_tree_by_its_checkout_path(installed: Installed) -> None:
    done = installed.run("validate", "trees/exp1_bt.yaml", "exp1_option_sac")
    lines = done.stdout.splitlines()
    assert [line.rsplit("/", 1)[-1] for line in lines] == [
        "exp1_bt.yaml: ok",
        "exp1_option_sac.yaml: ok",
    ]
    assert all("/site-packages/mdrlbt/_data/trees/" in line for line in lines)


def test_eval_of_a_builtin_tree_matches_the_checkout(installed: Installed) -> None:
    from mdrlbt.evaluation import evaluate

    done = installed.run("eval", "trees/exp1_bt.yaml", "--episodes", "64", "--json")
    there = json.loads(done.stdout)
    here, _ = evaluate(str(CHECKOUT / "trees" / "exp1_bt.yaml"), 64, seed=0, envs=64)
    assert there["episodes"] == 64
    assert (there["score_mean"], there["time_mean"]) == (here.score_mean, here.time_mean)


def test_train_finds_the_default_tree(installed: Installed) -> None:
    installed.run("train", "--steps", "256", "--envs", "2", "--run-dir", "runs/default")
    config = json.loads((installed.work / "runs/default/config.json").read_text("utf-8"))
    assert config["scenario"] == "fire_rescue_1"
    assert list((installed.work / "runs/default/checkpoints").glob("step_*.pt"))


TINY_TABLE = """\
mdrlbt_experiment: 1
name: tiny
defaults: {episodes: 8, seeds: [0], eval_seed: 1, n_envs: 2, eval_envs: 8}
rows:
  - {id: bt, experiment: 1, model: BT, tree: trees/exp1_bt.yaml}
  - {id: bt_ppo, experiment: 1, model: BT_ppo, tree: exp1_bt_ppo, steps: 256}
"""


def test_experiment_finds_the_builtin_trees_and_tables(installed: Installed) -> None:
    from mdrlbt.evaluation import evaluate

    (installed.work / "tiny.yaml").write_text(TINY_TABLE, encoding="utf-8")
    installed.run("experiment", "tiny.yaml", "--out", "runs/tiny")
    rows = json.loads((installed.work / "runs/tiny/tiny.json").read_text("utf-8"))["rows"]
    assert [(row["row"], row["seeds_done"], row["trained_steps"]) for row in rows] == [
        ("bt", 1, 0),
        ("bt_ppo", 1, 256),
    ]
    result = json.loads((installed.work / "runs/tiny/results/bt/seed_0.json").read_text("utf-8"))
    assert "/site-packages/mdrlbt/_data/trees/exp1_bt.yaml" in result["greedy"]["tree"]
    here, _ = evaluate(str(CHECKOUT / "trees" / "exp1_bt.yaml"), 8, seed=1, envs=8)
    assert rows[0]["score_greedy"] == here.score_mean
    installed.run("experiment", "experiments/table1.yaml", "--only", "exp1_bt", "--episodes", "8")
    table = json.loads((installed.work / "runs/table1/table1.json").read_text("utf-8"))
    done = [(row["row"], row["score_greedy"]) for row in table["rows"] if row["seeds_done"]]
    assert done == [("exp1_bt", rows[0]["score_greedy"])]


def test_scenarios_lists_and_init_copies_the_package_data(installed: Installed) -> None:
    listed = json.loads(installed.run("scenarios", "--json").stdout)
    names = [each["name"] for each in listed["scenarios"]]
    assert names == sorted(p.name for p in (CHECKOUT / "scenarios").iterdir() if p.is_dir())
    assert all("/site-packages/mdrlbt/_data/" in each["path"] for each in listed["scenarios"])
    installed.run("init", "fire_rescue_1")
    installed.run("init", "exp1_bt")
    tree = installed.work / "exp1_bt.yaml"
    tree.write_text(
        tree.read_text("utf-8").replace("scenario: fire_rescue_1", "scenario: ./fire_rescue_1"),
        encoding="utf-8",
    )
    assert installed.run("validate", "exp1_bt.yaml").stdout == "exp1_bt.yaml: ok\n"
    again = installed.run("init", "exp1_bt", check=False)
    assert again.returncode == 2
    assert again.stderr == (
        "mdrlbt init: exp1_bt.yaml exists already; remove it or copy into another --to folder\n"
    )
