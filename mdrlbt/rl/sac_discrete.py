"""Soft Actor-Critic for discrete, maskable actions (Christodoulou 2019).

With a categorical policy every expectation over actions is exact (a sum weighted by π):
- critics: y = r + γ^k (1 − term) Σ_a' π(a'|s') (min_i Q̄_i(s', a') − α log π(a'|s'));
- actor:   L = E_s Σ_a π(a|s) (α log π(a|s) − min_i Q_i(s, a));
- temperature: J(α) = α (H(π(·|s)) − H̄), H̄ = target_entropy_scale · log(#valid actions).
All three losses come from the same parameters and are applied together (see ``sac.py``).
Masked actions have π = 0, so they drop out of every sum, and the target entropy counts only
the valid ones.
"""

from __future__ import annotations

import math

import numpy as np
import torch

from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.inference import Head, InferencePolicy, policy_of
from mdrlbt.rl.networks import TwinCritic, mlp, numpy_sequential
from mdrlbt.rl.off_policy import OffPolicyLearner, SampledBatch
from mdrlbt.rl.sampling import (
    ActionNoise,
    categorical_log_prob,
    gumbel_max_sample,
    mask_tensor,
    masked_logits,
)
from mdrlbt.rl.transitions import ActionSpace, Decision, Explanation


class DiscreteSAC(OffPolicyLearner):
    def __init__(
        self,
        settings: BrainSettings,
        obs_size: int,
        space: ActionSpace,
        seed: int = 0,
        acting_only: bool = False,
    ) -> None:
        if not space.discrete:
            raise ValueError("DiscreteSAC is for discrete actions; use SAC for continuous ones")
        super().__init__(settings, obs_size, space, seed, acting_only)
        net = settings.network_settings
        self.bind_actor_critic(
            mlp(obs_size, space.size, net, out_gain=0.01), TwinCritic(obs_size, space.size, net)
        )
        self.uniform_entropy = math.log(space.size)

    def act(
        self,
        obs: np.ndarray,
        mask: np.ndarray | None = None,
        deterministic: bool = False,
        noise: ActionNoise | None = None,
    ) -> Decision:
        with torch.inference_mode():
            logits = self.actor(torch.from_numpy(self.normalizer.normalize(obs)))
            logits = masked_logits(logits, mask_tensor(mask))
            if deterministic:
                actions = torch.argmax(logits, -1)
            else:
                actions = gumbel_max_sample(logits, self.generator, noise)
            log_probs = categorical_log_prob(torch.log_softmax(logits, -1), actions)
        return Decision(actions.numpy(), log_probs.numpy())

    def inference_policy(self) -> InferencePolicy:
        """What ``act`` computes, as arrays (``mdrlbt.rl.inference``)."""
        body = numpy_sequential(self.actor, self.settings.network_settings.activation)
        return policy_of(self, Head.CATEGORICAL, body)

    def explain(self, obs: np.ndarray, mask: np.ndarray | None = None) -> Explanation:
        """The policy's probabilities and its soft value ``Σ π (min Q - α log π)`` for ``B``
        requests (no noise is drawn, nothing changes)."""
        with torch.inference_mode():
            normalized = torch.from_numpy(self.normalizer.normalize(obs))
            pi, log_pi = self._policy(normalized, mask_tensor(mask))
            q = self.critic(normalized).min(0).values
            soft = (pi * (q - self.alpha * torch.where(pi > 0, log_pi, 0.0))).sum(-1)
        return Explanation(pi.numpy(), soft.numpy())

    def _policy(
        self, obs: torch.Tensor, mask: torch.Tensor | None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Probabilities and log-probabilities of all actions; masked ones get exactly 0."""
        log_pi = torch.log_softmax(masked_logits(self.actor(obs), mask), -1)
        return log_pi.exp(), log_pi

    def gradient_step(self, batch: SampledBatch) -> dict[str, float | torch.Tensor]:
        pi, log_pi = self._policy(batch.obs, batch.masks)
        entropy = -(pi * log_pi).sum(-1)
        valid = self.space.size if batch.masks is None else batch.masks.sum(-1).float()
        target_entropy = self.hp.target_entropy_scale * torch.log(torch.as_tensor(valid))
        alpha_loss = (self.log_alpha * (entropy.detach() - target_entropy)).mean()
        alpha = self.alpha

        with torch.no_grad():
            next_pi, next_log_pi = self._policy(batch.next_obs, batch.next_masks)
            next_q = self.critic_target(batch.next_obs).min(0).values
            soft_value = (next_pi * (next_q - alpha * next_log_pi)).sum(-1)
            target = batch.rewards + batch.discounts * batch.not_terminated * soft_value
        q_all = self.critic(batch.obs)
        q = q_all.gather(-1, batch.actions.view(1, -1, 1).expand(2, -1, 1)).squeeze(-1)
        critic_loss = 0.5 * (q - target).pow(2).mean(-1).sum()

        min_q = q_all.detach().min(0).values
        actor_loss = (pi * (alpha * log_pi - min_q)).sum(-1).mean()
        mean_entropy = entropy.detach().mean()
        # of the uniform policy over each row's allowed actions (ratio of the means)
        uniform = self.uniform_entropy if batch.masks is None else torch.log(valid).mean()
        statistics = {
            "q_mean": q.detach().mean(),
            "entropy": mean_entropy,
            "entropy_fraction": mean_entropy / uniform,
        }
        return self.apply_losses(alpha_loss, critic_loss, actor_loss, alpha, statistics)
