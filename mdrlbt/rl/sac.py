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
from mdrlbt.rl.networks import SquashedGaussianActor, TwinCritic
from mdrlbt.rl.off_policy import OffPolicyLearner, SampledBatch
from mdrlbt.rl.sampling import squashed_gaussian_sample
from mdrlbt.rl.transitions import ActionSpace, Decision


class SAC(OffPolicyLearner):
    def __init__(
        self, settings: BrainSettings, obs_size: int, space: ActionSpace, seed: int = 0
    ) -> None:
        if space.discrete:
            raise ValueError("SAC is for continuous actions; use DiscreteSAC for discrete ones")
        super().__init__(settings, obs_size, space, seed)
        net = settings.network_settings
        self.bind_actor_critic(
            SquashedGaussianActor(obs_size, space.size, net),
            TwinCritic(obs_size + space.size, 1, net),
        )
        self.target_entropy = -float(space.size)
        self.critic_parameters = list(self.critic.parameters())

    def _critic_grad(self, enabled: bool) -> None:
        """Freeze the critic while the actor's loss goes through it (gradients reach ã only)."""
        for parameter in self.critic_parameters:
            parameter.requires_grad = enabled

    def act(
        self, obs: np.ndarray, mask: np.ndarray | None = None, deterministic: bool = False
    ) -> Decision:
        with torch.inference_mode():
            mean, log_std = self.actor(torch.from_numpy(self.normalizer.normalize(obs)))
            if deterministic:
                actions = torch.tanh(mean)
                log_probs = torch.zeros(mean.shape[0])
            else:
                actions, log_probs = squashed_gaussian_sample(mean, log_std, self.generator)
        return Decision(actions.numpy(), log_probs.numpy())

    def gradient_step(self, batch: SampledBatch) -> dict[str, float]:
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
        return self.apply_losses(alpha_loss, critic_loss, actor_loss, alpha)
