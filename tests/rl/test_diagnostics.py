"""Every learner's update reports its diagnostics, with values in their ranges, on small runs."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch

from mdrlbt.rl import presets
from mdrlbt.rl.algorithms import make_learner
from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.driver import action_space_of, make_vector_env, train
from mdrlbt.rl.ppo import PPO, explained_variance
from mdrlbt.rl.transitions import ActionSpace, Transitions

PPO_DIAGNOSTICS = (
    "entropy",
    "entropy_fraction",
    "approx_kl",
    "clip_fraction",
    "explained_variance",
    "value_loss",
    "policy_loss",
)


def _cartpole_updates(settings: BrainSettings, num_envs: int, steps: int) -> tuple:
    envs = make_vector_env("CartPole-v1", num_envs)
    obs_size = envs.single_observation_space.shape[0]
    learner = make_learner(settings, obs_size, action_space_of(envs.single_action_space))
    return learner, train(learner, envs, steps, seed=0).updates


def test_ppo_reports_its_diagnostics_and_its_critic_learns_cartpole() -> None:
    learner, updates = _cartpole_updates(presets.cartpole_ppo(20_480), 8, 20_480)
    assert learner.diagnostics == PPO_DIAGNOSTICS
    assert len(updates) == 20
    for stats in updates:
        assert set(PPO_DIAGNOSTICS) <= set(stats)
        assert 0.0 < stats["entropy_fraction"] <= 1.0
        assert stats["entropy_fraction"] == pytest.approx(stats["entropy"] / math.log(2))
        assert -1e-6 < stats["approx_kl"] < 0.5  # ≥ 0 up to rounding
        assert 0.0 <= stats["clip_fraction"] <= 1.0
        assert stats["value_loss"] > 0.0
    explained = [stats["explained_variance"] for stats in updates]
    assert all(value <= 1.0 for value in explained)
    assert np.mean(explained[-5:]) > np.mean(explained[:3]) + 0.2
    assert np.mean(explained[-5:]) > 0.5
    # the policy leaves the uniform one as it learns
    assert updates[-1]["entropy_fraction"] < updates[0]["entropy_fraction"]


def test_the_first_ppo_update_starts_from_the_behaviour_policy() -> None:
    """At the first minibatch π = π_old, so approx-KL and clip fraction start at 0 and stay
    0 (up to the rounding between the numpy policy that acted and the torch one)."""
    settings = presets.cartpole_ppo(20_000).model_copy(
        update={"hyperparameters": {"buffer_size": 256, "batch_size": 256, "num_epoch": 1}}
    )
    _, updates = _cartpole_updates(settings, 8, 256)
    assert updates[0]["approx_kl"] == pytest.approx(0.0, abs=1e-6)
    assert updates[0]["clip_fraction"] == 0.0


def test_ppo_entropy_fraction_counts_only_the_allowed_actions() -> None:
    """Half of the actions masked: a fresh (near uniform) policy has nearly all the entropy
    it can have over the two allowed ones, not half of log 4."""
    settings = BrainSettings.model_validate(
        {"algorithm": "ppo", "hyperparameters": {"buffer_size": 64, "batch_size": 64}}
    )
    learner = PPO(settings, 3, ActionSpace(discrete=True, size=4), seed=0)
    rng = np.random.default_rng(0)
    obs = rng.normal(size=(64, 3)).astype(np.float32)
    masks = np.zeros((64, 4), dtype=bool)
    masks[:, :2] = True
    decision = learner.act(obs, masks)
    learner.record(
        Transitions(
            slots=np.arange(64),
            obs=obs,
            actions=decision.actions,
            rewards=rng.normal(size=64).astype(np.float32),
            steps=np.ones(64, dtype=np.float32),
            terminated=np.zeros(64, dtype=bool),
            truncated=np.ones(64, dtype=bool),
            next_obs=obs,
            log_probs=decision.log_probs,
            masks=masks,
            next_masks=masks,
        )
    )
    stats = learner.update()
    assert stats["entropy"] <= math.log(2) + 1e-6
    assert 0.99 < stats["entropy_fraction"] <= 1.0


def test_continuous_ppo_has_no_uniform_entropy_to_compare_with() -> None:
    settings = BrainSettings.model_validate({"algorithm": "ppo"})
    learner = PPO(settings, 3, ActionSpace(discrete=False, size=2), seed=0)
    assert learner.diagnostics == tuple(n for n in PPO_DIAGNOSTICS if n != "entropy_fraction")


def test_discrete_sac_reports_q_alpha_and_entropy_fraction() -> None:
    learner, updates = _cartpole_updates(presets.cartpole_discrete_sac(1_500), 1, 1_500)
    assert learner.diagnostics == (
        "q_mean",
        "alpha",
        "entropy",
        "entropy_fraction",
        "critic_loss",
        "actor_loss",
    )
    assert updates
    for stats in updates:
        assert set(learner.diagnostics) <= set(stats)
        assert all(isinstance(value, float) for value in stats.values())
        assert 0.0 < stats["entropy_fraction"] <= 1.0
        assert stats["entropy_fraction"] == pytest.approx(stats["entropy"] / math.log(2))
        assert stats["alpha"] > 0.0
        assert stats["critic_loss"] >= 0.0
    # CartPole pays +1 a step: the critics' estimates climb from their initial ~0
    assert updates[-1]["q_mean"] > updates[0]["q_mean"] + 1.0


def test_continuous_sac_reports_q_alpha_and_entropy() -> None:
    envs = make_vector_env("Pendulum-v1", 1)
    settings = presets.pendulum_sac(1_000)
    learner = make_learner(settings, 3, action_space_of(envs.single_action_space))
    updates = train(learner, envs, 1_000, seed=0).updates
    assert learner.diagnostics == ("q_mean", "alpha", "entropy", "critic_loss", "actor_loss")
    assert updates
    for stats in updates:
        assert set(learner.diagnostics) <= set(stats)
        assert all(math.isfinite(stats[name]) for name in learner.diagnostics)
    # Pendulum's rewards are negative: so become the critics' estimates
    assert updates[-1]["q_mean"] < updates[0]["q_mean"]


def test_explained_variance_is_one_for_a_perfect_critic_and_zero_for_the_mean() -> None:
    returns = torch.tensor([1.0, 2.0, 3.0, 6.0])
    assert explained_variance(returns, returns).item() == 1.0
    assert explained_variance(torch.full((4,), 3.0), returns).item() == pytest.approx(0.0)
    assert explained_variance(-returns, returns).item() == pytest.approx(-3.0)
    assert math.isnan(explained_variance(returns, torch.full((4,), 2.0)).item())
    assert math.isnan(explained_variance(returns[:1], returns[:1]).item())
