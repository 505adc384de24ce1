"""What PPO records while acting is what its update recomputes (ratio 1 before any step)."""

import numpy as np
import pytest
import torch

from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.ppo import PPO
from mdrlbt.rl.sampling import categorical_log_prob, gaussian_log_prob
from mdrlbt.rl.transitions import ActionSpace, Transitions

SPACES = {
    "discrete": ActionSpace(discrete=True, size=3),
    "continuous": ActionSpace(
        discrete=False, size=2, low=np.full(2, -2.0, np.float32), high=np.full(2, 2.0, np.float32)
    ),
}


@pytest.mark.parametrize("kind", list(SPACES))
def test_recorded_log_probs_equal_recomputed_ones(kind: str) -> None:
    space = SPACES[kind]
    settings = BrainSettings(
        algorithm="ppo",
        hyperparameters={"buffer_size": 32, "batch_size": 32},
        network_settings={"normalize": True, "hidden_units": 16},
    )
    learner = PPO(settings, 5, space, seed=0)
    learner.normalizer.update(np.random.default_rng(1).normal(2.0, 3.0, size=(64, 5)))
    rng = np.random.default_rng(0)
    for _ in range(4):
        obs = rng.normal(size=(8, 5)).astype(np.float32)
        decision = learner.act(obs)
        learner.record(
            Transitions(
                slots=np.arange(8),
                obs=obs,
                actions=decision.actions,
                rewards=np.ones(8, dtype=np.float32),
                steps=np.ones(8, dtype=np.float32),
                terminated=np.zeros(8, dtype=bool),
                truncated=np.zeros(8, dtype=bool),
                next_obs=obs,
                log_probs=decision.log_probs,
            )
        )
    buf = learner.buffer
    obs = torch.from_numpy(learner.normalizer.normalize(buf.obs[: buf.size]))
    actions = torch.from_numpy(buf.actions[: buf.size])
    with torch.no_grad():
        out, _ = learner.network.split(learner.network(obs))
        if space.discrete:
            log_probs = categorical_log_prob(torch.log_softmax(out, -1), actions)
        else:
            log_probs = gaussian_log_prob(out, learner.network.log_std.expand_as(out), actions)
    np.testing.assert_allclose(log_probs.numpy(), buf.log_probs[: buf.size], atol=1e-5)


def test_continuous_actions_map_onto_the_environment_bounds() -> None:
    space = SPACES["continuous"]
    np.testing.assert_array_equal(
        space.to_env(np.array([[5.0, -5.0], [0.0, 0.5]], dtype=np.float32)),
        [[2.0, -2.0], [0.0, 1.0]],
    )
