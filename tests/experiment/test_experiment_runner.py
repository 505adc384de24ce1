"""``mdrlbt experiment`` end to end on a two-row table with a tiny budget: training,
evaluation, resume, the table files, figures and the claims."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import pytest
import torch

from mdrlbt.cli import main
from mdrlbt.experiment import load_table
from mdrlbt.experiment.plan import RunOptions
from mdrlbt.experiment.runner import run_experiment

TREES = Path(__file__).resolve().parents[2] / "trees"
TINY_TREE = """\
mdrlbt: 1
name: tiny
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [target, self]
    actions: move4
    hyperparameters: {batch_size: 32, buffer_size: 96, num_epoch: 1}
    network_settings: {hidden_units: 16, num_layers: 1}
root:
  Sequence:
    children:
      - Learn: {brain: navigator, goal: reach, target: victim, max_steps: 30}
      - Learn: {brain: navigator, goal: reach, target: fire, max_steps: 30}
"""
TABLE = """\
mdrlbt_experiment: 1
name: Tiny table
defaults: {{episodes: 6, n_envs: 2, eval_envs: 3, seed: 3, eval_seed: 4}}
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


@pytest.fixture(autouse=True)
def one_torch_thread():
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)


def write_table(folder: Path, steps: int | str = 2000) -> Path:
    (folder / "tiny.yaml").write_text(TINY_TREE)
    shutil.copyfile(TREES / "exp1_bt.yaml", folder / "bt.yaml")
    path = folder / "table.yaml"
    path.write_text(TABLE.format(bt="bt.yaml", steps=steps))
    return path


def outcomes(table: Path, out: Path, **options) -> list[tuple[str, str]]:
    lines: list[str] = []
    result = run_experiment(load_table(table), RunOptions(out, **options), lines.append)
    return [(o.row, o.status) for o in result]


def test_both_rows_run_then_are_kept(tmp_path: Path) -> None:
    table, out = write_table(tmp_path), tmp_path / "out"
    assert outcomes(table, out) == [("plain_bt", "done"), ("tiny_ppo", "done")]
    result = json.loads((out / "results" / "tiny_ppo.json").read_text())
    assert result["trained_steps"] >= 2000
    assert result["summary"]["episodes"] == 6
    assert result["run_dir"] == "runs/tiny_ppo"
    assert (out / "runs" / "tiny_ppo" / "metrics.csv").is_file()
    first = (out / "results" / "tiny_ppo.json").read_bytes()
    assert outcomes(table, out) == [("plain_bt", "kept"), ("tiny_ppo", "kept")]
    assert (out / "results" / "tiny_ppo.json").read_bytes() == first


def test_a_failing_row_keeps_the_first_and_a_rerun_resumes(tmp_path: Path) -> None:
    table, out = write_table(tmp_path), tmp_path / "out"
    (tmp_path / "tiny.yaml").write_text(TINY_TREE.replace("target: fire", "target: fyre"))
    assert outcomes(table, out) == [("plain_bt", "done"), ("tiny_ppo", "failed")]
    (tmp_path / "tiny.yaml").write_text(TINY_TREE)
    assert outcomes(table, out) == [("plain_bt", "kept"), ("tiny_ppo", "done")]


def test_an_interrupted_training_resumes_from_its_checkpoint(tmp_path: Path) -> None:
    table, out = write_table(tmp_path), tmp_path / "out"
    options = {"only": ("tiny_ppo",)}
    assert outcomes(table, out, budget_scale=0.5, **options) == [("tiny_ppo", "done")]
    checkpoints = sorted(p.name for p in (out / "runs" / "tiny_ppo" / "checkpoints").iterdir())
    # the same run directory, trained on: as if the first attempt had stopped at 1000 steps
    config_path = out / "results" / "tiny_ppo.training.json"
    record = json.loads(config_path.read_text())
    record["config"]["steps"] = 2000
    config_path.write_text(json.dumps(record))
    (out / "results" / "tiny_ppo.json").unlink()
    lines: list[str] = []
    run_experiment(load_table(table), RunOptions(out, **options), lines.append)
    assert "tiny_ppo: resuming at 1000 (2000 steps)" in lines
    after = sorted(p.name for p in (out / "runs" / "tiny_ppo" / "checkpoints").iterdir())
    assert after[: len(checkpoints)] == checkpoints and len(after) > len(checkpoints)


def test_command_writes_the_table_beside_the_paper(tmp_path: Path, capsys) -> None:
    table, out = write_table(tmp_path), tmp_path / "out"
    with pytest.raises(SystemExit) as exited:
        main(["experiment", str(table), "--out", str(out), "--episodes", "4"])
    assert exited.value.code == 0
    printed = capsys.readouterr().out
    assert "learning beats the script: " in printed
    with (out / "table.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert [(r["row"], r["model"], r["paper_score"], r["episodes"]) for r in rows] == [
        ("plain_bt", "BT", "92.4365", "4"),
        ("tiny_ppo", "BT_ppo", "96.5513", "4"),
    ]
    assert rows[1]["budget"] == "2000" and rows[0]["budget"] == "0"
    document = json.loads((out / "table.json").read_text())
    scores = {r["row"]: r["score_mean"] for r in document["rows"]}
    verdicts = [(c["text"], c["verdict"]) for c in document["claims"]]
    beats = "holds" if scores["tiny_ppo"] > scores["plain_bt"] else "does not hold"
    positive = scores["plain_bt"] > 0 >= scores["tiny_ppo"]
    assert verdicts == [
        ("learning beats the script", beats),
        ("only the script scores positive", "holds" if positive else "does not hold"),
    ]
    markdown = (out / "table.md").read_text()
    assert markdown.startswith("# Tiny table\n")
    assert "| Exp | Model | Paper S | Paper T | Paper train | Mean S |" in markdown
    assert "| 1 | BT | 92.4365 | 13.2821 | - |" in markdown
    for figure in ("training_1.png", "scores_1.png"):
        assert (out / "figures" / figure).read_bytes().startswith(b"\x89PNG")
