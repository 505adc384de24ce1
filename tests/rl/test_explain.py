"""``explain``: what a learner would answer, for the viewer. Its probabilities are those the
learner acts from (greedy = the most probable allowed action, masked actions 0, rows sum to
1), its value a finite number per request, and asking draws no noise and changes nothing."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from mdrlbt.rl import presets
from mdrlbt.rl.algorithms import make_learner
from mdrlbt.rl.transitions import ActionSpace

OBS = np.random.default_rng(5).normal(size=(6, 4)).astype(np.float32)
MASK = np.array([[True, True, False], [False, True, True]] * 3)


@pytest.mark.parametrize("settings", [presets.cartpole_ppo, presets.cartpole_discrete_sac])
@pytest.mark.parametrize("mask", [None, MASK], ids=["unmasked", "masked"])
def test_discrete_probabilities_are_the_ones_acted_from(settings, mask) -> None:  # noqa: ANN001
    learner = make_learner(settings(), 4, ActionSpace(discrete=True, size=3))
    state = learner.generator.get_state()
    explained = learner.explain(OBS, mask)
    assert torch.equal(learner.generator.get_state(), state)
    np.testing.assert_allclose(explained.probs.sum(axis=1), 1.0, rtol=1e-5)
    if mask is not None:
        assert (explained.probs[~mask] == 0).all()
    greedy = learner.act(OBS, mask, deterministic=True).actions
    np.testing.assert_array_equal(greedy, explained.probs.argmax(axis=1))
    assert explained.values.shape == (6,) and np.isfinite(explained.values).all()


@pytest.mark.parametrize("settings", [presets.pendulum_sac, presets.cartpole_ppo])
def test_continuous_actions_have_no_probabilities_but_a_value(settings) -> None:  # noqa: ANN001
    learner = make_learner(settings(), 4, ActionSpace(discrete=False, size=2))
    explained = learner.explain(OBS)
    assert explained.probs.shape == (6, 2) and np.isnan(explained.probs).all()
    assert explained.values.shape == (6,) and np.isfinite(explained.values).all()
