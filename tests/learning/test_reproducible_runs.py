"""The same seed gives the same run bit for bit, whatever the torch and BLAS thread counts."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch

TREE = """\
mdrlbt: 1
name: threads
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: {algorithm}
    observations: [rays, target, self]
    actions: move4
    hyperparameters: {hyperparameters}
    network_settings: {{hidden_units: 128, num_layers: 2, normalize: true}}
root:
  Sequence:
    children:
      - Learn: {{brain: navigator, goal: reach, target: victim}}
      - Learn: {{brain: navigator, goal: reach, target: fire}}
"""
SETTINGS = {
    "ppo": "{batch_size: 256, buffer_size: 1024, num_epoch: 2}",
    "sac": "{batch_size: 256, buffer_init_steps: 256, steps_per_update: 4}",
}


def tensors(payload: object, prefix: str = "") -> dict[str, torch.Tensor]:
    found: dict[str, torch.Tensor] = {}
    if isinstance(payload, dict):
        for key, value in payload.items():
            found.update(tensors(value, f"{prefix}/{key}"))
    elif isinstance(payload, torch.Tensor):
        found[prefix] = payload
    return found


def train_with_threads(tree: Path, run_dir: Path, threads: int) -> dict[str, torch.Tensor]:
    env = {**os.environ, "OMP_NUM_THREADS": str(threads), "MKL_NUM_THREADS": str(threads)}
    env.pop("OPENBLAS_NUM_THREADS", None)
    command = [sys.executable, "-m", "mdrlbt.cli", "train", str(tree), "--steps", "3000"]
    command += ["--run-dir", str(run_dir), "--envs", "16", "--seed", "3"]
    subprocess.run(command, env=env, check=True, capture_output=True, timeout=600)
    checkpoints = sorted((run_dir / "checkpoints").glob("*.pt"))
    brains = torch.load(checkpoints[-1], weights_only=True)["brains"]
    assert brains["navigator"]["counters"]["updates"] > 0  # the threads meet in the updates
    return tensors(brains)


@pytest.mark.parametrize("algorithm", ["ppo", "sac"])
def test_one_and_two_torch_threads_give_identical_checkpoints(
    tmp_path: Path, algorithm: str
) -> None:
    tree = tmp_path / "tree.yaml"
    tree.write_text(
        TREE.format(algorithm=algorithm, hyperparameters=SETTINGS[algorithm]), encoding="utf-8"
    )
    one = train_with_threads(tree, tmp_path / "one", 1)
    two = train_with_threads(tree, tmp_path / "two", 2)
    assert one.keys() == two.keys() and len(one) > 10
    assert [name for name in one if not torch.equal(one[name], two[name])] == []
