"""Runs made to fail get the hint their settings call for; the progress view prints hints."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

from mdrlbt.cli.train import ProgressView
from mdrlbt.training import Progress, train
from mdrlbt.training.trainer import BrainProgress

TREE = """\
mdrlbt: 1
name: stuck
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ALGORITHM
    observations: [target, self]
    actions: move4
    hyperparameters: HYPERPARAMETERS
    network_settings: {hidden_units: 16, num_layers: 1, normalize: true}
    rewards: {wall_penalty: -10.0, step_penalty: -0.01}
root:
  KeepRunningUntilFailure:
    child:
      ForceSuccess:
        child:
          Learn: {brain: navigator, goal: reach, target: victim, max_steps: 60}
"""
"""The tree never finishes, so every episode runs out of time; options last 60 steps at
most, so the brain's reward is seen often; random wall contacts make returns noisy."""
PREFIX = "hint: brain 'navigator' has not improved after 50% of the budget (2000 steps): "
NUMBER = r"-?\d+\.\d+"
ENTROPY = (
    "its policy entropy is {n} of uniform: it still acts almost at random; lower {setting}, "
    "or train more steps"
)
CRITIC = (
    "its explained variance is {n}: the critic predicts the returns no better than their mean; "
    "raise num_epoch, or change learning_rate"
)
KL = (
    "its approx-KL is {n} per update, far above 0.02: each update moves the policy too far; "
    "lower learning_rate"
)
TIMEOUTS = (
    "100% of the episodes ended at the time limit: nothing in the reward makes finishing "
    "worth it; raise success_reward, or set a step_penalty so that time costs"
)


pytestmark = pytest.mark.usefixtures("one_torch_thread")


def pattern(message: str, setting: str = "") -> re.Pattern[str]:
    text = re.escape(PREFIX + message.replace("{setting}", setting))
    return re.compile(text.replace(re.escape("{n}"), NUMBER))


def hints_of_run(tmp_path: Path, algorithm: str, hyperparameters: str) -> list[str]:
    tree = tmp_path / "stuck.yaml"
    text = TREE.replace("ALGORITHM", algorithm).replace("HYPERPARAMETERS", hyperparameters)
    tree.write_text(text)
    hints: list[str] = []

    def collect(progress: Progress) -> None:
        hints.extend(progress.hints)

    train(tree, 4000, tmp_path / "run", n_envs=4, log_every=200, progress=collect)
    return [hint for hint in hints if hint.startswith(PREFIX)]


def test_a_ppo_brain_that_cannot_learn_hears_of_its_entropy_critic_and_time_limit(
    tmp_path: Path,
) -> None:
    hints = hints_of_run(
        tmp_path,
        "ppo",
        "{batch_size: 128, buffer_size: 512, num_epoch: 1, learning_rate: 1.0e-9, lambd: 1.0}",
    )
    expected = [
        pattern(ENTROPY, "beta (the entropy bonus)"),
        pattern(CRITIC),
        re.compile(re.escape(PREFIX + TIMEOUTS)),
    ]
    assert len(hints) == 3
    for hint, wanted in zip(hints, expected, strict=True):
        assert wanted.fullmatch(hint), hint
    # the same lines in TensorBoard, for runs nobody watched
    events = EventAccumulator(str(tmp_path / "run" / "tensorboard"), size_guidance={"tensors": 0})
    events.Reload()
    logged = {
        e.step: e.tensor_proto.string_val[0].decode() for e in events.Tensors("hints/text_summary")
    }
    assert logged[2000].split("\n\n")[-3:] == hints


def test_a_ppo_brain_with_a_huge_learning_rate_hears_of_its_approx_kl(tmp_path: Path) -> None:
    hints = hints_of_run(
        tmp_path, "ppo", "{batch_size: 16, buffer_size: 256, num_epoch: 8, learning_rate: 0.05}"
    )
    assert any(pattern(KL).fullmatch(hint) for hint in hints), hints
    kl = float(re.search(r"approx-KL is (\S+) per", " ".join(hints))[1])
    assert kl > 0.05


def test_a_sac_brain_kept_near_uniform_hears_of_target_entropy_scale(tmp_path: Path) -> None:
    hints = hints_of_run(
        tmp_path,
        "sac",
        "{batch_size: 32, buffer_size: 5000, buffer_init_steps: 0, "
        "target_entropy_scale: 1.0, learning_rate: 1.0e-9, steps_per_update: 10}",
    )
    assert any(pattern(ENTROPY, "target_entropy_scale").fullmatch(hint) for hint in hints), hints
    assert not any("explained variance" in hint or "approx-KL" in hint for hint in hints)


def test_the_progress_view_prints_each_hint_on_one_line(
    capsys: pytest.CaptureFixture[str],
) -> None:
    hint = PREFIX + TIMEOUTS
    brain = BrainProgress("navigator", 100, math.nan, 1, (("entropy_fraction", 0.5),))
    view = ProgressView()
    view(Progress(1000, 4000, 0, math.nan, math.nan, 10.0, (brain,), (hint,)))
    view.close()
    lines = capsys.readouterr().err.splitlines()
    assert hint in lines
    brain_line = next(line for line in lines if "updates 1" in line)
    assert "100 steps  reward —  updates 1  entropy/uniform 0.50" in brain_line
