"""``mdrlbt experiment`` end to end on a two-row table with a tiny budget and two seeds:
training, evaluation on shared placements, keeping finished seeds, the table files, figures
and the claims."""

from __future__ import annotations

import csv
import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from mdrlbt.cli import main
from mdrlbt.dsl.diagnostics import DiagnosticError
from mdrlbt.evaluation import evaluate
from mdrlbt.experiment import load_table
from mdrlbt.experiment.plan import RunOptions
from mdrlbt.experiment.runner import run_experiment
from mdrlbt.testing import small_tree

TREES = Path(__file__).resolve().parents[2] / "trees"
TINY_TREE = small_tree(max_steps=30)
TABLE = """\
mdrlbt_experiment: 1
name: Tiny table
defaults: {{episodes: 6, n_envs: 2, eval_envs: 3, seeds: [3, 5], eval_seed: 4{extra}}}
rows:
  - {{id: plain_bt, experiment: 1, model: BT, tree: {bt},
     paper: {{score: 92.4365, time: 13.2821}}}}
  - {{id: tiny_ppo, experiment: 1, model: BT_ppo, tree: tiny.yaml, steps: {steps},
     paper: {{score: 96.5513, time: 9.5955, steps: 1.0e7}}}}
claims:
  - {{text: learning beats the script, kind: beats, rows: [tiny_ppo], others: [plain_bt]}}
  - {{text: only the script scores positive, kind: only_positive, rows: [plain_bt],
     others: [tiny_ppo]}}
"""
DONE = [("plain_bt", 3, "done"), ("tiny_ppo", 3, "done"), ("tiny_ppo", 5, "done")]
KEPT = [(row, seed, "kept") for row, seed, _ in DONE]


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def write_table(folder: Path, steps: int | str = 1000, extra: str = "") -> Path:
    (folder / "tiny.yaml").write_text(TINY_TREE)
    shutil.copyfile(TREES / "exp1_bt.yaml", folder / "bt.yaml")
    path = folder / "table.yaml"
    path.write_text(TABLE.format(bt="bt.yaml", steps=steps, extra=extra))
    return path


def outcomes(table: Path, out: Path, lines: list[str] | None = None, **options) -> list:
    lines = [] if lines is None else lines
    result = run_experiment(load_table(table), RunOptions(out, **options), lines.append)
    return [(o.row, o.seed, o.status) for o in result]


def stored(out: Path, row: str, seed: int) -> dict:
    return json.loads((out / "results" / row / f"seed_{seed}.json").read_text())


def test_every_seed_trains_plays_its_block_then_is_kept(tmp_path: Path) -> None:
    table, out = write_table(tmp_path), tmp_path / "out"
    assert outcomes(table, out) == DONE
    first, second = stored(out, "tiny_ppo", 3), stored(out, "tiny_ppo", 5)
    assert first["trained_steps"] >= 1000 and first["run_dir"] == "runs/tiny_ppo/seed_3"
    blocks = [(r["greedy"]["first_episode"], r["greedy"]["episodes"]) for r in (first, second)]
    assert blocks == [(0, 3), (3, 3)]
    assert first["stochastic"]["stochastic"] is True and first["greedy"]["stochastic"] is False
    script = stored(out, "plain_bt", 3)
    assert (script["greedy"]["episodes"], script["stochastic"], script["run_dir"]) == (
        6,
        None,
        None,
    )
    # every row plays episodes 0-5 of the one evaluation seed: the same placements
    _, whole = evaluate(str(tmp_path / "bt.yaml"), 6, seed=4, envs=2)
    _, block = evaluate(str(out / "runs" / "tiny_ppo" / "seed_5"), 3, seed=4, first_episode=3)
    with np.load(out / "results" / "plain_bt" / "seed_3.npz") as data:
        np.testing.assert_array_equal(data["greedy_scores"], whole.scores)
    with np.load(out / "results" / "tiny_ppo" / "seed_5.npz") as data:
        np.testing.assert_array_equal(data["greedy_times"], block.times)
    saved = (out / "results" / "tiny_ppo" / "seed_5.json").read_bytes()
    assert outcomes(table, out) == KEPT
    assert (out / "results" / "tiny_ppo" / "seed_5.json").read_bytes() == saved


def test_a_failing_row_keeps_the_first_and_a_rerun_resumes(tmp_path: Path) -> None:
    table, out = write_table(tmp_path), tmp_path / "out"
    (tmp_path / "tiny.yaml").write_text(TINY_TREE.replace("target: fire", "target: fyre"))
    assert [o[2] for o in outcomes(table, out)] == ["done", "failed", "failed"]
    (tmp_path / "tiny.yaml").write_text(TINY_TREE)
    assert outcomes(table, out) == [("plain_bt", 3, "kept"), *DONE[1:]]


def test_a_finished_seed_is_kept_when_the_next_is_interrupted(tmp_path: Path) -> None:
    table, out = write_table(tmp_path), tmp_path / "out"
    assert outcomes(table, out, only=("tiny_ppo",)) == DONE[1:]
    # as if the second seed had stopped after its training: its result was never written
    (out / "results" / "tiny_ppo" / "seed_5.json").unlink()
    lines: list[str] = []
    assert outcomes(table, out, lines, only=("tiny_ppo",)) == [KEPT[1], DONE[2]]
    assert not any("tiny_ppo seed 5: training" in line for line in lines)
    assert "tiny_ppo seed 5: evaluating episodes 3-5 (greedy)" in lines


def test_more_seeds_than_episodes_is_a_diagnostic(tmp_path: Path) -> None:
    table, out = write_table(tmp_path), tmp_path / "out"
    message = f"{table}:1:1: error: --episodes 1: fewer episodes than seeds (2) (give at least 2 "
    message += "episodes: each seed plays its share of them)"
    with pytest.raises(DiagnosticError, match=f"^{re.escape(message)}$"):
        outcomes(table, out, episodes=1)


def test_command_writes_the_table_beside_the_paper(tmp_path: Path, capsys) -> None:
    table, out = write_table(tmp_path), tmp_path / "out"
    with pytest.raises(SystemExit) as exited:
        main(["experiment", str(table), "--out", str(out), "--episodes", "4"])
    assert exited.value.code == 0
    printed = capsys.readouterr().out
    assert "learning beats the script: greedy: " in printed
    with (out / "table.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert [(r["row"], r["model"], r["paper_score"], r["episodes"], r["seeds_done"])
            for r in rows] == [("plain_bt", "BT", "92.4365", "4", "1"),
                               ("tiny_ppo", "BT_ppo", "96.5513", "4", "2")]  # fmt: skip
    assert rows[1]["budget"] == "1000" and rows[0]["budget"] == "0"
    seed_means = [stored(out, "tiny_ppo", seed)["stochastic"]["score_mean"] for seed in (3, 5)]
    assert float(rows[1]["score_stochastic"]) == pytest.approx(np.mean(seed_means))
    assert float(rows[1]["score_stochastic_spread"]) == pytest.approx(np.std(seed_means, ddof=1))
    assert (
        rows[0]["score_stochastic"] == rows[0]["score_greedy"] and not rows[0]["time_greedy_spread"]
    )
    document = json.loads((out / "table.json").read_text())
    beats = document["claims"][0]
    comparison = beats["modes"]["greedy"]["comparisons"][0]
    assert (comparison["row"], comparison["other"], comparison["metric"]) == (
        "tiny_ppo",
        "plain_bt",
        "score",
    )
    assert comparison["low"] <= comparison["difference"] <= comparison["high"]
    markdown = (out / "table.md").read_text()
    assert markdown.startswith("# Tiny table\n")
    assert (
        "| Exp | Model | Paper S | Paper T | Paper train | S greedy | S stochastic | T greedy | "
        "T stochastic | Seeds | Train | Wall (min) |" in markdown
    )
    assert "| 1 | BT | 92.4365 | 13.2821 | - |" in markdown
    units = [stored(out, row, seed) for row, seed, _ in DONE]
    steps = sum(unit["trained_steps"] for unit in units)
    hours = sum(unit["train_seconds"] + unit["eval_seconds"] for unit in units) / 3600
    assert steps == 2 * 1000
    assert (
        f"In all, the 3 (row, seed) units done trained {steps:,} control steps and took "
        f"{hours:.1f} hours of training and evaluation, summed over the units." in markdown
    )
    for figure in ("training_1.png", "scores_1.png"):
        assert (out / "figures" / figure).read_bytes().startswith(b"\x89PNG")


def test_a_row_started_from_a_trained_row_is_evaluated_seed_by_seed(tmp_path: Path) -> None:
    """A frozen copy of tiny_ppo's navigator, 0 steps: each seed starts from the same seed of
    tiny_ppo, so it plays its block exactly as tiny_ppo's seed does."""
    table = write_table(tmp_path)
    frozen = TINY_TREE.replace("num_layers: 1}\n", "num_layers: 1}\n    frozen: true\n")
    (tmp_path / "frozen.yaml").write_text(frozen)
    text = table.read_text().replace(
        "claims:\n",
        "  - {id: copied, experiment: 1, model: c, "
        "tree: frozen.yaml, init_from: {navigator: tiny_ppo}}\nclaims:\n",
    )
    table.write_text(text)  # fmt: skip
    out = tmp_path / "out"
    assert outcomes(table, out, only=("copied",)) == [*DONE[1:], ("copied", 3, "done"),
                                                      ("copied", 5, "done")]  # fmt: skip
    for seed in (3, 5):
        assert stored(out, "copied", seed)["trained_steps"] == 0
        results = out / "results"
        with (
            np.load(results / "copied" / f"seed_{seed}.npz") as copy,
            np.load(results / "tiny_ppo" / f"seed_{seed}.npz") as source,
        ):
            for key in ("greedy_scores", "greedy_times", "stochastic_times"):
                np.testing.assert_array_equal(copy[key], source[key])


def test_a_changed_scene_makes_the_rows_on_it_run_again(tmp_path: Path) -> None:
    shutil.copytree(TREES.parent / "scenarios" / "fire_rescue_1", tmp_path / "arena")
    tree = (
        (TREES / "exp1_bt.yaml").read_text().replace("scenario: fire_rescue_1", "scenario: ./arena")
    )
    (tmp_path / "bt.yaml").write_text(tree)
    table = tmp_path / "table.yaml"
    table.write_text(TABLE.split("  - {{id: tiny_ppo")[0].format(bt="bt.yaml", extra=""))
    out = tmp_path / "out"
    assert outcomes(table, out) == [("plain_bt", 3, "done")]
    assert outcomes(table, out) == [("plain_bt", 3, "kept")]
    scene = tmp_path / "arena" / "scene.xml"
    scene.write_text(scene.read_text().replace('timestep="0.02"', 'timestep="0.01"'))
    assert outcomes(table, out) == [("plain_bt", 3, "done")]
