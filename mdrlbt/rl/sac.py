"""Soft Actor-Critic for continuous actions (Haarnoja et al. 2018a, 2018b).

Each gradient step computes three losses from the same parameters and applies them together
(as the original softlearning implementation does; SB3 applies them one after another):
1. temperature: J(α) = E[−α (log π(a|s) + H̄)], target entropy H̄ = −|A|;
2. critics: y = r + γ^k (1 − term) (min_i Q̄_i(s', a') − α log π(a'|s')), a' ~ π(·|s');
   L = ½ Σ_i (Q_i(s, a) − y)²;
3. actor: L = E[α log π(ã|s) − min_i Q_i(s, ã)], ã = tanh(μ + σ ε) reparameterized;
4. targets: Q̄ ← (1 − τ) Q̄ + τ Q.
Actions live in [-1, 1]; the driver maps them onto the environment's bounds.
"""

from __future__ import annotations

import numpy as np
import torch

from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.inference import Head, InferencePolicy, policy_of
from mdrlbt.rl.networks import SquashedGaussianActor, TwinCritic
from mdrlbt.rl.off_policy import OffPolicyLearner, SampledBatch
from mdrlbt.rl.sampling import ActionNoise, numpy_squashed_gaussian, squashed_gaussian_sample
from mdrlbt.rl.transitions import ActionSpace, Decision, Explanation


class SAC(OffPolicyLearner):
    def __init__(
        self,
        settings: BrainSettings,
        obs_size: int,
        space: ActionSpace,
        seed: int = 0,
        acting_only: bool = False,
    ) -> None:
        if space.discrete:
            raise ValueError("SAC is for continuous actions; use DiscreteSAC for discrete ones")
        super().__init__(settings, obs_size, space, seed, acting_only)
        net = settings.network_settings
        self.bind_actor_critic(
            SquashedGaussianActor(obs_size, space.size, net),
            TwinCritic(obs_size + space.size, 1, net),
        )
        self.target_entropy = -float(space.size)
        self.critic_parameters = list(self.critic.parameters())
        self.numpy_actor = self.actor.numpy_body()

    def _critic_grad(self, enabled: bool) -> None:
        """Freeze the critic while the actor's loss goes through it (gradients reach ã only)."""
        for parameter in self.critic_parameters:
            parameter.requires_grad = enabled

    def act(
        self,
        obs: np.ndarray,
        mask: np.ndarray | None = None,
        deterministic: bool = False,
        noise: ActionNoise | None = None,
    ) -> Decision:
        """The actor runs in numpy (``NumpyMLP``); the noise still comes from the learner's
        torch generator, drawn exactly as ``squashed_gaussian_sample`` draws it."""
        out = self.numpy_actor(self.normalizer.normalize(obs))
        size = self.space.size
        mean, log_std = out[:, :size], out[:, size:]
        if deterministic:
            return Decision(np.tanh(mean), np.zeros(mean.shape[0], dtype=np.float32))
        if noise is None:
            normal = torch.randn(mean.shape, generator=self.generator).numpy()
        else:
            normal = noise.normal(mean.shape).astype(np.float32)
        return Decision(*numpy_squashed_gaussian(mean, log_std, normal))

    def inference_policy(self) -> InferencePolicy:
        """What ``act`` computes, as arrays (``mdrlbt.rl.inference``)."""
        return policy_of(self, Head.SQUASHED_GAUSSIAN, self.numpy_actor)

    def explain(self, obs: np.ndarray, mask: np.ndarray | None = None) -> Explanation:
        """No probabilities (continuous actions: NaN) and the critics' lower estimate of the
        greedy action, ``min Q(s, tanh(mean))``, for ``B`` requests."""
        normalized = self.normalizer.normalize(obs)
        mean = self.numpy_actor(normalized)[:, : self.space.size]
        with torch.inference_mode():
            pair = torch.from_numpy(np.concatenate([normalized, np.tanh(mean)], -1))
            values = self.critic(pair).min(0).values.squeeze(-1)
        return Explanation(np.full(mean.shape, np.nan, dtype=np.float32), values.numpy())

    def gradient_step(self, batch: SampledBatch) -> dict[str, float | torch.Tensor]:
        mean, log_std = self.actor(batch.obs)
        actions_pi, log_pi = squashed_gaussian_sample(mean, log_std, self.generator)
        alpha_loss = -(self.log_alpha * (log_pi.detach() + self.target_entropy)).mean()
        alpha = self.alpha

        with torch.no_grad():
            next_mean, next_log_std = self.actor(batch.next_obs)
            next_actions, next_log_pi = squashed_gaussian_sample(
                next_mean, next_log_std, self.generator
            )
            next_q = self.critic_target(torch.cat([batch.next_obs, next_actions], -1))
            soft_value = next_q.min(0).values.squeeze(-1) - alpha * next_log_pi
            target = batch.rewards + batch.discounts * batch.not_terminated * soft_value
        q = self.critic(torch.cat([batch.obs, batch.actions], -1)).squeeze(-1)
        critic_loss = 0.5 * (q - target).pow(2).mean(-1).sum()

        self._critic_grad(False)
        q_pi = self.critic(torch.cat([batch.obs, actions_pi], -1)).min(0).values.squeeze(-1)
        self._critic_grad(True)
        actor_loss = (alpha * log_pi - q_pi).mean()
        statistics = {"q_mean": q.detach().mean(), "entropy": -log_pi.detach().mean()}
        return self.apply_losses(alpha_loss, critic_loss, actor_loss, alpha, statistics)
