"""``time_horizon`` and ``reward_signal_steps_per_update`` act as ML-Agents' do, or are refused
where they would do nothing; left out, nothing changes."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.rl.algorithms import make_learner
from mdrlbt.rl.buffers import horizon_cuts
from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.ppo import PPO
from mdrlbt.rl.transitions import ActionSpace, Transitions

SPACE = ActionSpace(discrete=True, size=4)
SLOTS = 4
ROWS = 16


def test_horizon_cuts_count_per_slot_and_restart_after_episode_ends() -> None:
    # two slots, rows of [slot 0, slot 1]; slot 1's episode ends at its 2nd transition
    slots = np.array([0, 1] * 5)
    ended = np.zeros(10, dtype=bool)
    ended[3] = True
    bounds = np.arange(0, 11, 2)
    cuts = horizon_cuts(slots, ended, 2, bounds)
    # slot 0: transitions 1, 2, 3, 4, 5 -> cut after the 2nd and the 4th
    assert cuts[slots == 0].tolist() == [False, True, False, True, False]
    # slot 1: the 2nd ends the episode (counted anew after it): 3rd, 4th -> cut after the 4th
    assert cuts[slots == 1].tolist() == [False, True, False, True, False]
    assert horizon_cuts(slots, ended, 1, bounds).all()
    assert not horizon_cuts(slots, ended, 100, bounds).any()


def _rollout(seed: int = 0) -> list[Transitions]:
    rng = np.random.default_rng(seed)
    obs = rng.normal(size=(ROWS + 1, SLOTS, 3)).astype(np.float32)
    batches = []
    for row in range(ROWS):
        batches.append(
            Transitions(
                slots=np.arange(SLOTS),
                obs=obs[row],
                actions=rng.integers(0, 4, SLOTS),
                rewards=rng.normal(size=SLOTS).astype(np.float32),
                steps=np.ones(SLOTS, dtype=np.float32),
                terminated=rng.random(SLOTS) < 0.05,
                truncated=np.zeros(SLOTS, dtype=bool),
                next_obs=obs[row + 1],
                log_probs=np.full(SLOTS, -np.log(4.0), dtype=np.float32),
            )
        )
    return batches


def _ppo(time_horizon: int | None) -> PPO:
    settings = BrainSettings.model_validate(
        {
            "algorithm": "ppo",
            "time_horizon": time_horizon,
            "hyperparameters": {"buffer_size": ROWS * SLOTS, "batch_size": 16},
        }
    )
    return PPO(settings, 3, SPACE, seed=0, max_batch=SLOTS)


def _trained(learner: PPO, batches: list[Transitions]) -> dict[str, torch.Tensor]:
    for batch in batches:
        learner.record(batch)
    assert learner.ready()
    learner.update()
    return {k: v.clone() for k, v in learner.network.state_dict().items()}


def test_time_horizon_is_a_truncation_every_horizon_decisions() -> None:
    """With time_horizon 5 the update is the one of the same rollout whose 5th, 10th and 15th
    transition of every slot (no episode ended in between) were recorded as truncated."""
    no_end = np.zeros(SLOTS, dtype=bool)
    clean = [Transitions(**{**vars(batch), "terminated": no_end}) for batch in _rollout()]
    marked = [
        Transitions(**{**vars(batch), "truncated": np.full(SLOTS, (row + 1) % 5 == 0)})
        for row, batch in enumerate(clean)
    ]
    with_horizon = _trained(_ppo(5), clean)
    by_hand = _trained(_ppo(None), marked)
    without = _trained(_ppo(None), clean)
    assert all(torch.equal(with_horizon[k], by_hand[k]) for k in by_hand)
    assert not all(torch.equal(with_horizon[k], without[k]) for k in without)


def test_a_horizon_longer_than_any_trajectory_changes_nothing() -> None:
    batches = _rollout(1)
    long_horizon = _trained(_ppo(ROWS), batches)
    unset = _trained(_ppo(None), batches)
    assert all(torch.equal(long_horizon[k], unset[k]) for k in unset)


def _sac_signal_steps(rate: float | None, gradient_steps: int) -> tuple[int, int]:
    hyperparameters: dict[str, object] = {"batch_size": 8, "buffer_size": 1000}
    if rate is not None:
        hyperparameters["reward_signal_steps_per_update"] = rate
    settings = BrainSettings.model_validate(
        {
            "algorithm": "sac",
            "hyperparameters": hyperparameters,
            "reward_signals": {"curiosity": {"strength": 0.1}},
            "network_settings": {"hidden_units": 8, "num_layers": 1},
        }
    )
    learner = make_learner(settings, 3, SPACE)
    rng = np.random.default_rng(0)
    for _ in range(gradient_steps):
        obs = rng.normal(size=(1, 3)).astype(np.float32)
        learner.record(
            Transitions(
                slots=np.zeros(1, dtype=np.int64),
                obs=obs,
                actions=rng.integers(0, 4, 1),
                rewards=np.zeros(1, dtype=np.float32),
                steps=np.ones(1, dtype=np.float32),
                terminated=np.zeros(1, dtype=bool),
                truncated=np.zeros(1, dtype=bool),
                next_obs=obs,
            )
        )
        if learner.buffer.size >= 8:
            learner.update()
    optimizer = learner.signals["curiosity"].optimizer
    signal_steps = {int(state["step"]) for state in optimizer.state.values()}
    assert len(signal_steps) == 1
    return learner.updates, signal_steps.pop()


@pytest.mark.parametrize(
    ("rate", "per_gradient_step"), [(None, 1.0), (1.0, 1.0), (4.0, 0.25), (0.5, 2.0)]
)
def test_reward_signals_update_once_per_reward_signal_steps_per_update(
    rate: float | None, per_gradient_step: float
) -> None:
    updates, signal_steps = _sac_signal_steps(rate, 48)
    assert updates == 48  # one gradient step per recorded step (buffer_init_steps 0)
    assert signal_steps == int(updates * per_gradient_step)


SAC_TREE = """\
mdrlbt: 1
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: sac
    observations: [target, self]
    actions: move4
    hyperparameters:
      reward_signal_steps_per_update: 2.0
    time_horizon: 64
root:
  Learn: {brain: navigator, goal: reach, target: victim}
"""


def test_validate_refuses_settings_that_would_do_nothing(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(SAC_TREE, encoding="utf-8")
    result = CliRunner().invoke(cli.app, ["validate", str(path)])
    assert result.exit_code == 2
    assert result.stdout.splitlines() == [
        f"{path}:9:7: error: brain 'navigator': reward_signal_steps_per_update has no effect "
        "without a curiosity or rnd reward signal (add reward_signals.curiosity or "
        "reward_signals.rnd, or remove it)",
        f"{path}:10:5: error: brain 'navigator': time_horizon has no effect with algorithm "
        "'sac': its one-step targets follow no trajectory (remove it: it only cuts PPO's "
        "advantage estimates)",
    ]


def test_building_a_learner_refuses_them_too() -> None:
    settings = BrainSettings.model_validate({"algorithm": "sac", "time_horizon": 32})
    message = (
        "time_horizon has no effect with algorithm 'sac': its one-step targets follow no "
        "trajectory (remove it: it only cuts PPO's advantage estimates)"
    )
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        make_learner(settings, 3, SPACE)


def test_ppo_accepts_a_time_horizon(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    text = SAC_TREE.replace("algorithm: sac", "algorithm: ppo")
    path.write_text(text.replace("      reward_signal_steps_per_update: 2.0\n", "      {}\n"))
    result = CliRunner().invoke(cli.app, ["validate", str(path)])
    assert (result.exit_code, result.stdout.strip()) == (0, f"{path}: ok")
