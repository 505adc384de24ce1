"""Checkpoints (the run's format, ``learning.checkpoints``) restore identical behaviour of a
brain's learner; bad files give a CheckpointError saying why."""

import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import torch

from mdrlbt.learning.brain_specs import BrainKind, BrainSpec
from mdrlbt.learning.brains import ActionBrain
from mdrlbt.learning.checkpoints import read_checkpoint, restore_brains, save_checkpoint
from mdrlbt.learning.transitions import RewardLedger
from mdrlbt.rl.algorithms import make_learner
from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.driver import make_vector_env, train
from mdrlbt.rl.errors import CheckpointError, TrainingDiverged
from mdrlbt.rl.transitions import ActionSpace, Transitions

CARTPOLE = ActionSpace(discrete=True, size=2)
SETTINGS = BrainSettings.model_validate(
    {
        "algorithm": "ppo",
        "hyperparameters": {"buffer_size": 64, "batch_size": 32, "num_epoch": 2},
        "network_settings": {"hidden_units": 16, "normalize": True},
        "reward_signals": {"rnd": {"encoding_size": 8}, "curiosity": {"encoding_size": 8}},
    }
)
SAC_SETTINGS = BrainSettings.model_validate(
    {
        "algorithm": "sac",
        "hyperparameters": {"batch_size": 16, "buffer_init_steps": 16},
        "network_settings": {"hidden_units": 16},
    }
)
PROBE = np.random.default_rng(0).normal(size=(32, 4)).astype(np.float32)


def _brains(learner: Any) -> dict[str, ActionBrain]:
    """The learner as the one brain of a run, as checkpoints hold brains."""
    spec = BrainSpec("nav", learner.settings, BrainKind.ACTION, CARTPOLE, 4)
    brain = ActionBrain(spec, RewardLedger(1))
    brain.finalize(lambda obs_size, space, max_batch: learner, None)
    return {"nav": brain}


def save_checkpoint_of(learner: Any, path: Path) -> Path:
    save_checkpoint(path, _brains(learner), {"steps": learner.steps})
    return path


def load_checkpoint_into(learner: Any, path: Path) -> None:
    """Restore as resuming does: buffers and torch's random state too."""
    restore_brains(read_checkpoint(path), _brains(learner), path, with_buffers=True)


def _trained(settings: BrainSettings, seed: int, steps: int):
    learner = make_learner(settings, 4, CARTPOLE)
    train(learner, make_vector_env("CartPole-v1", 4), steps, seed)
    return learner


def _optimizer_tensors(learner) -> list[torch.Tensor]:
    tensors = []
    for part in learner.modules().values():
        if isinstance(part, torch.optim.Optimizer):
            for state in part.state_dict()["state"].values():
                tensors += [value for value in state.values() if isinstance(value, torch.Tensor)]
    return tensors


@pytest.mark.parametrize("settings", [SETTINGS, SAC_SETTINGS], ids=["ppo", "discrete_sac"])
def test_round_trip_restores_outputs_and_optimizer_state(settings, tmp_path: Path) -> None:
    source = _trained(settings, seed=0, steps=128)
    save_checkpoint_of(source, tmp_path / "brain.pt")
    restored = make_learner(settings, 4, CARTPOLE)
    load_checkpoint_into(restored, tmp_path / "brain.pt")
    for deterministic in (True, False):
        expected = source.act(PROBE, deterministic=deterministic)
        got = restored.act(PROBE, deterministic=deterministic)
        np.testing.assert_array_equal(got.actions, expected.actions)
        np.testing.assert_array_equal(got.log_probs, expected.log_probs)
    for got, expected in zip(_optimizer_tensors(restored), _optimizer_tensors(source), strict=True):
        torch.testing.assert_close(got, expected, rtol=0, atol=0)
    assert (restored.steps, restored.updates) == (source.steps, source.updates)


@pytest.mark.parametrize("settings", [SETTINGS, SAC_SETTINGS], ids=["ppo", "discrete_sac"])
def test_an_acting_only_learner_acts_as_the_saved_one_without_optimizers(
    settings, tmp_path: Path
) -> None:
    source = _trained(settings, seed=0, steps=128)
    path = save_checkpoint_of(source, tmp_path / "brain.pt")
    acting = make_learner(settings, 4, CARTPOLE, acting_only=True)
    restore_brains(read_checkpoint(path), _brains(acting), path, with_buffers=False)
    assert not any(isinstance(p, torch.optim.Optimizer) for p in acting.modules().values())
    assert set(acting.modules()) == {
        name for name, p in source.modules().items() if isinstance(p, torch.nn.Module)
    }
    for deterministic in (True, False):
        expected = source.act(PROBE, deterministic=deterministic)
        got = acting.act(PROBE, deterministic=deterministic)
        np.testing.assert_array_equal(got.actions, expected.actions)
        np.testing.assert_array_equal(got.log_probs, expected.log_probs)
    assert acting.inference_policy().layers[0][0].tolist() == (
        source.inference_policy().layers[0][0].tolist()
    )


def test_training_continues_identically_after_a_reload(tmp_path: Path) -> None:
    uninterrupted = _trained(SETTINGS, seed=3, steps=128)
    train(uninterrupted, make_vector_env("CartPole-v1", 4), 128, seed=4)
    first_half = _trained(SETTINGS, seed=3, steps=128)
    save_checkpoint_of(first_half, tmp_path / "half.pt")
    resumed = make_learner(SETTINGS, 4, CARTPOLE)
    load_checkpoint_into(resumed, tmp_path / "half.pt")
    train(resumed, make_vector_env("CartPole-v1", 4), 128, seed=4)
    for got, expected in zip(
        resumed.network.parameters(), uninterrupted.network.parameters(), strict=True
    ):
        torch.testing.assert_close(got, expected, rtol=0, atol=0)


def test_corrupt_file_is_a_checkpoint_error(tmp_path: Path) -> None:
    path = tmp_path / "brain.pt"
    save_checkpoint_of(make_learner(SETTINGS, 4, CARTPOLE), path)
    path.write_bytes(path.read_bytes()[:200])
    message = (
        f"checkpoint {path}: is damaged or not an mdrlbt checkpoint (choose an earlier one "
        "with --checkpoint STEP)"
    )
    with pytest.raises(CheckpointError, match=f"^{re.escape(message)}$"):
        load_checkpoint_into(make_learner(SETTINGS, 4, CARTPOLE), path)


@pytest.mark.parametrize(
    ("other", "problem"),
    [
        (
            BrainSettings(algorithm="ppo", network_settings={"hidden_units": 16}),
            "nav.network.layers.4.weight has shape (2, 16, 3) there but (2, 16, 2) in this "
            "tree (observations, actions or network_settings differ)",
        ),
        (
            SETTINGS.model_copy(
                update={
                    "network_settings": SETTINGS.network_settings.model_copy(
                        update={"hidden_units": 32}
                    )
                }
            ),
            "nav.network.layers.0.weight has shape (2, 4, 16) there but (2, 4, 32) in this "
            "tree (observations, actions or network_settings differ)",
        ),
        (
            SAC_SETTINGS,
            "brain 'nav' there learns with ppo, brain 'nav' here with sac (start it from a "
            "brain of the same algorithm)",
        ),
    ],
)
def test_mismatched_checkpoint_is_a_checkpoint_error(other, problem, tmp_path: Path) -> None:
    path = tmp_path / "brain.pt"
    save_checkpoint_of(make_learner(SETTINGS, 4, CARTPOLE), path)
    with pytest.raises(CheckpointError, match=f"^{re.escape(f'checkpoint {path}: {problem}')}$"):
        load_checkpoint_into(make_learner(other, 4, CARTPOLE), path)


def test_missing_and_foreign_files(tmp_path: Path) -> None:
    missing = tmp_path / "nothing.pt"
    with pytest.raises(
        CheckpointError, match=f"^{re.escape(f'checkpoint {missing}: no such file')}$"
    ):
        load_checkpoint_into(make_learner(SETTINGS, 4, CARTPOLE), missing)
    foreign = tmp_path / "foreign.pt"
    torch.save({"weights": torch.zeros(2)}, foreign)
    message = (
        f"checkpoint {foreign}: is not an mdrlbt checkpoint (expected format mdrlbt-checkpoint/1)"
    )
    with pytest.raises(CheckpointError, match=f"^{re.escape(message)}$"):
        load_checkpoint_into(make_learner(SETTINGS, 4, CARTPOLE), foreign)


def _nan_batch(size: int) -> Transitions:
    rewards = np.zeros(size, dtype=np.float32)
    rewards[3] = np.nan
    return Transitions(
        slots=np.zeros(size, dtype=np.int64),
        obs=np.zeros((size, 4), dtype=np.float32),
        actions=np.zeros(size, dtype=np.int64),
        rewards=rewards,
        steps=np.ones(size, dtype=np.float32),
        terminated=np.zeros(size, dtype=bool),
        truncated=np.zeros(size, dtype=bool),
        next_obs=np.zeros((size, 4), dtype=np.float32),
        log_probs=np.full(size, np.log(0.5), dtype=np.float32),
    )


def _diverges_keeping_weights_and_checkpoint(
    learner: Any, path: Path, weights: list[torch.Tensor], message: str
) -> None:
    """The update raises ``message``; the checkpoint at ``path`` and the weights stay."""
    saved = path.read_bytes()
    before = [p.detach().clone() for p in weights]
    with pytest.raises(TrainingDiverged, match=f"^{re.escape(message)}$"):
        learner.update()
    assert path.read_bytes() == saved
    for got, expected in zip(weights, before, strict=True):
        torch.testing.assert_close(got, expected, rtol=0, atol=0)


def test_nan_loss_stops_training_and_keeps_the_previous_checkpoint(tmp_path: Path) -> None:
    learner = _trained(SETTINGS, seed=0, steps=128)
    path = save_checkpoint_of(learner, tmp_path / "brain.pt")
    learner.record(_nan_batch(64))
    message = (
        "value loss is nan at update 3; training stopped before the optimizer applied it "
        "(check rewards and observations for NaN/inf, or lower the learning rate)"
    )
    weights = list(learner.network.parameters())
    _diverges_keeping_weights_and_checkpoint(learner, path, weights, message)


def test_nan_loss_stops_discrete_sac_before_its_optimizer_steps(tmp_path: Path) -> None:
    learner = make_learner(SAC_SETTINGS, 4, CARTPOLE)
    learner.record(_nan_batch(16))
    path = save_checkpoint_of(learner, tmp_path / "sac.pt")
    message = (
        "critic loss is nan at update 1; training stopped before the optimizer applied it "
        "(check rewards and observations for NaN/inf, or lower the learning rate)"
    )
    weights = list(learner.critic.parameters())
    _diverges_keeping_weights_and_checkpoint(learner, path, weights, message)
