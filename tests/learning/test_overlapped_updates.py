"""``overlap_updates``: a PPO update runs in a thread while the next rollout is collected with
the weights from before it; checkpoints wait for it, so that a resumed run continues exactly;
its errors reach the training thread; SAC refuses the setting."""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.rl.algorithms import make_learner
from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.errors import TrainingDiverged
from mdrlbt.rl.ppo import PPO
from mdrlbt.rl.transitions import ActionSpace, Transitions
from mdrlbt.testing import small_tree
from mdrlbt.training import train

SPACE = ActionSpace(discrete=True, size=4)
SLOTS = 4
ROWS = 16
PROBE = np.random.default_rng(1).normal(size=(8, 3)).astype(np.float32)


def _overlapped_ppo() -> PPO:
    settings = BrainSettings.model_validate(
        {
            "algorithm": "ppo",
            "overlap_updates": True,
            "hyperparameters": {"buffer_size": ROWS * SLOTS, "batch_size": 16},
            "network_settings": {"hidden_units": 16, "normalize": True},
        }
    )
    learner = make_learner(settings, 3, SPACE, max_batch=SLOTS)
    assert isinstance(learner, PPO)
    return learner


def _rollout(seed: int, rewards: float | None = None) -> list[Transitions]:
    """``ROWS`` batches of ``SLOTS`` transitions: one full buffer."""
    rng = np.random.default_rng(seed)
    obs = rng.normal(2.0, 3.0, size=(ROWS + 1, SLOTS, 3)).astype(np.float32)
    return [
        Transitions(
            slots=np.arange(SLOTS),
            obs=obs[row],
            actions=rng.integers(0, 4, SLOTS),
            rewards=(rng.normal(size=SLOTS) if rewards is None else np.full(SLOTS, rewards)).astype(
                np.float32
            ),
            steps=np.ones(SLOTS, dtype=np.float32),
            terminated=np.zeros(SLOTS, dtype=bool),
            truncated=np.zeros(SLOTS, dtype=bool),
            next_obs=obs[row + 1],
            log_probs=np.full(SLOTS, -np.log(4.0), dtype=np.float32),
        )
        for row in range(ROWS)
    ]


def _record(learner: PPO, batches: list[Transitions]) -> None:
    for batch in batches:
        learner.record(batch)


def _greedy(learner: PPO) -> np.ndarray:
    return learner.act(PROBE, deterministic=True).actions


def _logits(learner: PPO) -> np.ndarray:
    return learner.policy(learner.normalizer.normalize(PROBE))


def test_acting_keeps_the_old_weights_until_the_update_is_finished() -> None:
    learner = _overlapped_ppo()
    _record(learner, _rollout(0))
    assert learner.ready()
    before = _logits(learner)
    normalizer_before = learner.normalizer.state_dict()
    learner.start_update()
    # recording goes on into the other buffer meanwhile, acting on the weights it had
    assert not learner.ready() and learner.buffer.size == 0
    _record(learner, _rollout(1)[:4])
    for _ in range(20):
        np.testing.assert_array_equal(_logits(learner), before)
    statistics = learner.finish_update()
    assert statistics is not None and math.isfinite(statistics["value_loss"])
    assert learner.updates == 1 and learner.buffer.size == 4 * SLOTS
    assert learner.finish_update() is None  # nothing in flight any more
    # now acting is on the updated weights and the normalizer has absorbed the first rollout
    assert learner.normalizer.state_dict()["count"] > normalizer_before["count"]
    live = learner.network.numpy_policy()  # views of the parameters as they are now
    np.testing.assert_array_equal(_logits(learner), live(learner.normalizer.normalize(PROBE)))
    assert not np.allclose(_logits(learner), before)


def test_a_second_update_waits_for_the_first() -> None:
    learner = _overlapped_ppo()
    _record(learner, _rollout(0))
    learner.start_update()
    with pytest.raises(RuntimeError, match="finish_update"):
        learner.start_update()
    learner.finish_update()
    _record(learner, _rollout(1))
    learner.start_update()
    assert learner.finish_update() is not None and learner.updates == 2


def test_a_diverged_update_is_raised_in_the_thread_that_waits_for_it() -> None:
    learner = _overlapped_ppo()
    _record(learner, _rollout(0, rewards=float("nan")))
    learner.start_update()
    message = (
        "value loss is nan at update 1; training stopped before the optimizer applied it "
        "(check rewards and observations for NaN/inf, or lower the learning rate)"
    )
    with pytest.raises(TrainingDiverged, match=f"^{re.escape(message)}$"):
        learner.finish_update()


SAC_MESSAGE = (
    "overlap_updates has no effect with algorithm 'sac': its updates interleave with the "
    "steps it records, with no rollout to overlap (remove it: it only overlaps PPO's updates "
    "with collecting)"
)


def test_sac_refuses_the_setting() -> None:
    settings = BrainSettings.model_validate({"algorithm": "sac", "overlap_updates": True})
    with pytest.raises(ValueError, match=f"^{re.escape(SAC_MESSAGE)}$"):
        make_learner(settings, 3, SPACE)


def test_validate_reports_it_at_its_key(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    text = small_tree(hyperparameters="{}", extra_settings=("overlap_updates: true",))
    path.write_text(text.replace("algorithm: ppo", "algorithm: sac"), encoding="utf-8")
    result = CliRunner().invoke(cli.app, ["validate", str(path)])
    assert result.exit_code == 2
    assert result.stdout.splitlines() == [f"{path}:11:5: error: brain 'navigator': {SAC_MESSAGE}"]


TREE = small_tree(
    hyperparameters="{batch_size: 32, buffer_size: 128, num_epoch: 1}",
    normalize=True,
    extra_settings=("overlap_updates: true", "max_steps: 2000"),
    max_steps=None,
)
RUN = {"seed": 0, "n_envs": 4, "checkpoint_every": 400, "log_every": 200}


def _saved(checkpoint: Path) -> tuple[dict[str, torch.Tensor], dict[str, float]]:
    """Every tensor of the checkpoint's brains by its path, and the navigator's counters."""
    brains = torch.load(checkpoint, weights_only=True)["brains"]
    found: dict[str, torch.Tensor] = {}

    def walk(value: object, prefix: str) -> None:
        if isinstance(value, dict):
            for key, item in value.items():
                walk(item, f"{prefix}/{key}")
        elif isinstance(value, torch.Tensor):
            found[prefix] = value

    walk(brains, "")
    return found, brains["navigator"]["counters"]


def test_an_overlapped_run_updates_logs_and_resumes_exactly(tmp_path: Path) -> None:
    tree = tmp_path / "tree.yaml"
    tree.write_text(TREE, encoding="utf-8")
    whole = train(tree, 1000, tmp_path / "whole", **RUN)
    with (tmp_path / "whole" / "metrics.csv").open(newline="") as rows:
        logged = list(csv.DictReader(rows))
    assert [int(row["steps"]) for row in logged] == [200, 400, 600, 800, 1000]
    assert int(logged[-1]["updates_navigator"]) == 1000 // 128
    assert all(math.isfinite(float(row["value_loss_navigator"])) for row in logged[1:])
    tensors, counters = _saved(whole.checkpoint)
    assert counters["updates"] == 1000 // 128

    # stopped at the checkpoint of step 800 and resumed: the same run
    train(tree, 800, tmp_path / "resumed", **RUN)
    resumed = train(None, 1000, tmp_path / "resumed", resume=True)
    again, _ = _saved(resumed.checkpoint)
    assert tensors.keys() == again.keys() and len(tensors) > 10
    assert [name for name in tensors if not torch.equal(tensors[name], again[name])] == []
