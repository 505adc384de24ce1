"""A masked action is never chosen, by sampling or greedily, by PPO or discrete SAC."""

import re

import numpy as np
import pytest
import torch

from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.off_policy import SampledBatch
from mdrlbt.rl.ppo import PPO
from mdrlbt.rl.sac_discrete import DiscreteSAC
from mdrlbt.rl.transitions import ActionSpace, Transitions

SPACE = ActionSpace(discrete=True, size=4)
OBS_SIZE = 3


def _learner(kind: str):
    if kind == "ppo":
        return PPO(BrainSettings(algorithm="ppo"), OBS_SIZE, SPACE, seed=0)
    return DiscreteSAC(BrainSettings(algorithm="sac"), OBS_SIZE, SPACE, seed=0)


def _favouring_masked_action(learner) -> None:
    """Make the masked action 2 the most likely one, so only the mask can keep it out."""
    last = learner.actor[-1] if isinstance(learner, DiscreteSAC) else None
    with torch.no_grad():
        if last is not None:
            last.bias[2] = 50.0
        else:
            learner.network.layers[-1].bias[0, 0, 2] = 50.0


@pytest.mark.parametrize("kind", ["ppo", "discrete_sac"])
@pytest.mark.parametrize("deterministic", [False, True])
def test_masked_actions_are_never_chosen(kind: str, deterministic: bool) -> None:
    learner = _learner(kind)
    _favouring_masked_action(learner)
    obs = np.random.default_rng(0).normal(size=(4096, OBS_SIZE)).astype(np.float32)
    mask = np.ones((4096, 4), dtype=bool)
    mask[:, 2] = False
    mask[::2, 0] = False  # even rows may choose only 1 or 3
    actions = learner.act(obs, mask, deterministic).actions
    assert not np.any(actions == 2)
    assert not np.any(actions[::2] == 0)
    if not deterministic:
        assert set(np.unique(actions[1::2])) == {0, 1, 3}


@pytest.mark.parametrize("kind", ["ppo", "discrete_sac"])
def test_log_prob_of_the_only_allowed_action_is_zero(kind: str) -> None:
    learner = _learner(kind)
    mask = np.zeros((5, 4), dtype=bool)
    mask[:, 3] = True
    decision = learner.act(np.zeros((5, OBS_SIZE), dtype=np.float32), mask)
    np.testing.assert_array_equal(decision.actions, [3] * 5)
    np.testing.assert_allclose(decision.log_probs, 0.0, atol=1e-6)


def test_discrete_sac_expectations_ignore_masked_actions() -> None:
    learner = DiscreteSAC(BrainSettings(algorithm="sac"), OBS_SIZE, SPACE, seed=0)
    size = 8
    rng = np.random.default_rng(0)
    mask = np.ones((size, 4), dtype=bool)
    mask[:, 1] = False
    learner.record(
        Transitions(
            slots=np.arange(size),
            obs=rng.normal(size=(size, OBS_SIZE)).astype(np.float32),
            actions=np.zeros(size, dtype=np.int64),
            rewards=np.ones(size, dtype=np.float32),
            steps=np.ones(size, dtype=np.float32),
            terminated=np.zeros(size, dtype=bool),
            truncated=np.zeros(size, dtype=bool),
            next_obs=rng.normal(size=(size, OBS_SIZE)).astype(np.float32),
            masks=mask,
            next_masks=mask,
        )
    )
    batch = SampledBatch(learner, np.arange(size))
    pi, log_pi = learner._policy(batch.next_obs, batch.next_masks)
    assert torch.all(pi[:, 1] == 0.0)
    with torch.no_grad():
        learner.critic_target.layers[-1].bias[:, 0, 1] = 1.0e6  # a masked action's huge Q
    stats = learner.gradient_step(batch)
    assert np.isfinite(stats["critic_loss"]) and stats["critic_loss"] < 1.0e3


@pytest.mark.parametrize("kind", ["ppo", "discrete_sac"])
def test_a_row_without_allowed_actions_is_an_error(kind: str) -> None:
    mask = np.ones((3, 4), dtype=bool)
    mask[1] = False
    message = "action mask rows [1] allow no action; each row needs one True"
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        _learner(kind).act(np.zeros((3, OBS_SIZE), dtype=np.float32), mask)
