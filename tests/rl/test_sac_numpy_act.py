"""SAC acts through numpy: same actions and log-probabilities as the torch sampler, same noise."""

import numpy as np
import pytest
import torch

from mdrlbt.rl import presets
from mdrlbt.rl.algorithms import make_learner
from mdrlbt.rl.sampling import squashed_gaussian_sample
from mdrlbt.rl.transitions import ActionSpace

OBS = np.random.default_rng(3).normal(size=(7, 4)).astype(np.float32)


@pytest.mark.parametrize("deterministic", [False, True])
def test_numpy_act_matches_the_torch_actor(deterministic: bool) -> None:
    learner = make_learner(presets.pendulum_sac(), 4, ActionSpace(discrete=False, size=2))
    with torch.no_grad():  # the numpy views must follow in-place parameter changes
        for parameter in learner.actor.parameters():
            parameter.add_(0.1)
    generator = torch.Generator().manual_seed(0)
    generator.set_state(learner.generator.get_state())
    decision = learner.act(OBS, deterministic=deterministic)
    with torch.no_grad():
        mean, log_std = learner.actor(torch.from_numpy(learner.normalizer.normalize(OBS)))
        if deterministic:
            actions, log_probs = torch.tanh(mean), torch.zeros(7)
        else:
            actions, log_probs = squashed_gaussian_sample(mean, log_std, generator)
    assert decision.actions.dtype == decision.log_probs.dtype == np.float32
    np.testing.assert_allclose(decision.actions, actions.numpy(), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(decision.log_probs, log_probs.numpy(), rtol=1e-4, atol=1e-4)
    assert torch.equal(learner.generator.get_state(), generator.get_state())
