"""``mdrlbt eval RUN --backend onnx``: every brain acts through onnxruntime from its exported
model, and the evaluation plays the same episodes as with the learners."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.evaluation import prepare
from mdrlbt.export.onnx_backend import onnx_acting
from mdrlbt.export.onnx_policy import OnnxPolicy

pytest.importorskip("onnxruntime")
runner = CliRunner()


@pytest.mark.parametrize("run", ["discrete", "sac"])
@pytest.mark.parametrize("deterministic", [True, False], ids=["greedy", "stochastic"])
def test_onnx_plays_the_same_episodes_as_torch(run: str, deterministic: bool, exported) -> None:
    path = str(exported["runs"][run])
    logs = []
    for acting in (None, onnx_acting(path)):
        prepared = prepare(path, 16, 4, deterministic, acting=acting)
        logs.append(prepared.loop.run(48))
    torch_log, onnx_log = logs
    assert np.array_equal(onnx_log.scores, torch_log.scores)
    assert np.array_equal(onnx_log.times, torch_log.times)


def test_every_brain_acts_through_onnxruntime(exported) -> None:
    path = str(exported["runs"]["discrete"])
    seen = {}

    def acting(name, brain):  # noqa: ANN001, ANN202
        seen[name] = onnx_acting(path)(name, brain)
        return seen[name]

    prepare(path, 2, 0, acting=acting)
    assert sorted(seen) == ["navigator", "planner"]
    assert all(isinstance(policy, OnnxPolicy) for policy in seen.values())


def test_the_eval_command_takes_the_backend(exported) -> None:
    path = str(exported["runs"]["sac"])
    results = []
    for backend in ("torch", "onnx"):
        args = ["eval", path, "--episodes", "24", "--envs", "8", "--json", "--backend", backend]
        result = runner.invoke(cli.app, args)
        assert result.exit_code == 0, result.output
        results.append(json.loads(result.stdout))
    assert results[0]["score_mean"] == results[1]["score_mean"]
    assert results[0]["time_mean"] == results[1]["time_mean"]


def test_the_onnx_backend_needs_a_run(tmp_path) -> None:  # noqa: ANN001
    tree = "trees/exp1_bt.yaml"
    result = runner.invoke(cli.app, ["eval", tree, "--episodes", "4", "--backend", "onnx"])
    assert result.exit_code == 2
    assert result.stderr.endswith("is neither\n")
    assert "--backend onnx runs a trained run's brains" in result.stderr
