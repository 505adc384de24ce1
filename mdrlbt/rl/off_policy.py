"""What continuous and discrete SAC share: replay, readiness, temperature, reward signals,
the actor/twin-critic wiring (target copy, optimizer, Polyak update) and the joint step.

ML-Agents' cadence: ``buffer_init_steps`` transitions are gathered before the first update,
then one gradient step per ``steps_per_update`` recorded transitions (``update`` runs all that
are due at once). The temperature α = exp(log α) starts at ``init_entcoef`` and is learned
(Haarnoja et al. 2018b, eq. 18).

``update`` returns the mean over its gradient steps of the losses, α, the mean Q of the
batch's actions and the policy entropy (for discrete actions also its fraction of the uniform
policy's); each step keeps them as tensors, reduced once per ``update``.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import torch
from torch import nn

from mdrlbt.rl.adam_step import fused_adam_step
from mdrlbt.rl.buffers import ReplayBuffer
from mdrlbt.rl.config import BrainSettings, SACHyperparameters
from mdrlbt.rl.errors import TrainingDiverged
from mdrlbt.rl.flat_gradients import FlatGradients
from mdrlbt.rl.networks import PolyakAverager, TwinCritic
from mdrlbt.rl.normalizers import IdentityNormalizer, RunningNormalizer
from mdrlbt.rl.reward_signals import make_reward_signals
from mdrlbt.rl.transitions import ActionSpace, Transitions


class SampledBatch:
    """Tensors of one replay minibatch (observations already normalized).

    With ``n_step_return`` n > 1 each sampled transition is extended along its slot by up to
    n - 1 following ones (fewer where its episode ended or nothing followed yet):
    the reward becomes Σ_j γ^(k_0+…+k_(j-1)) r_j, the discount γ^(Σ k_j), and the next
    observation and termination those of the last transition used. Like Rainbow's n-step
    targets it ignores that later actions came from older policies and adds no entropy terms
    for the intermediate steps; ``step_next_obs`` keeps the one-step next observation for the
    reward signals (curiosity, RND), which model single transitions.
    """

    def __init__(self, learner: OffPolicyLearner, index: np.ndarray) -> None:
        buf = learner.buffer
        normalize = learner.normalizer.normalize
        gamma = learner.gamma
        rewards = buf.rewards[index].astype(np.float64)
        discounts = np.power(gamma, buf.steps[index].astype(np.float64))
        last = index
        going = ~(buf.terminated[index] | buf.truncated[index])
        for _ in range(learner.hp.n_step_return - 1):
            following = buf.next_rows(last)
            going &= following >= 0
            if not going.any():
                break
            rows = following[going]
            rewards[going] += discounts[going] * buf.rewards[rows]
            discounts[going] *= np.power(gamma, buf.steps[rows].astype(np.float64))
            last = np.where(going, following, last)
            going[going] = ~(buf.terminated[rows] | buf.truncated[rows])
        self.obs = torch.from_numpy(normalize(buf.obs[index]))
        self.step_next_obs = torch.from_numpy(normalize(buf.next_obs[index]))
        self.next_obs = (
            self.step_next_obs if last is index else torch.from_numpy(normalize(buf.next_obs[last]))
        )
        self.actions = torch.from_numpy(buf.actions[index])
        self.rewards = torch.from_numpy(rewards.astype(np.float32))
        self.discounts = torch.from_numpy(discounts.astype(np.float32))
        self.not_terminated = torch.from_numpy((~buf.terminated[last]).astype(np.float32))
        self.masks = None if buf.masks is None else torch.from_numpy(buf.masks[index])
        self.next_masks = None if buf.next_masks is None else torch.from_numpy(buf.next_masks[last])


class OffPolicyLearner:
    """Base of ``SAC`` and ``DiscreteSAC``; subclasses define ``act`` and ``gradient_step``."""

    def __init__(
        self,
        settings: BrainSettings,
        obs_size: int,
        space: ActionSpace,
        seed: int,
        acting_only: bool = False,
    ) -> None:
        self.settings = settings
        self.acting_only = acting_only
        self.hp: SACHyperparameters = settings.sac()
        self.obs_size = obs_size
        self.space = space
        self.gamma = settings.reward_signals.extrinsic.gamma
        self.extrinsic_strength = settings.reward_signals.extrinsic.strength
        torch.manual_seed(seed)
        self.generator = torch.Generator().manual_seed(seed)
        net = settings.network_settings
        self.normalizer = RunningNormalizer(obs_size) if net.normalize else IdentityNormalizer(0)
        self.buffer = ReplayBuffer(self.hp.buffer_size, obs_size, space)
        self.log_alpha = nn.Parameter(torch.tensor(math.log(self.hp.init_entcoef)))
        signals = settings.reward_signals
        self.signals = make_reward_signals(signals, obs_size, space, seed, acting_only)
        self.frozen = settings.frozen
        self.steps = 0
        self.updates = 0
        self.steps_since_update = 0.0
        fraction = ("entropy_fraction",) if space.discrete else ()
        self.diagnostics: tuple[str, ...] = (
            "q_mean",
            "alpha",
            "entropy",
            *fraction,
            "critic_loss",
            "actor_loss",
        )
        """The statistics of ``update`` that say how learning goes (metrics columns)."""
        torch.manual_seed(seed)

    def record(self, batch: Transitions) -> None:
        if self.frozen:
            return
        batch.check(self.obs_size, self.space)
        self.buffer.add(batch)
        self.normalizer.update(batch.obs)
        self.steps += len(batch)
        if self.buffer.size >= self.hp.buffer_init_steps:
            self.steps_since_update += len(batch)

    def ready(self) -> bool:
        return (
            not self.frozen
            and self.buffer.size >= max(self.hp.batch_size, self.hp.buffer_init_steps)
            and self.steps_since_update >= self.hp.steps_per_update
        )

    def update(self) -> dict[str, float]:
        """All gradient steps due since the last call; raises ``TrainingDiverged`` on NaN/inf."""
        due = int(self.steps_since_update // self.hp.steps_per_update)
        self.steps_since_update -= due * self.hp.steps_per_update
        totals: dict[str, float] = {}
        for _ in range(due):
            self.updates += 1
            index = torch.randint(
                0, self.buffer.size, (self.hp.batch_size,), generator=self.generator
            ).numpy()
            batch = SampledBatch(self, index)
            batch.rewards = self._combined_rewards(batch)
            for name, value in self.gradient_step(batch).items():
                totals[name] = totals.get(name, 0.0) + value
        # Statistics may be tensors (summed without a sync per step): one float() per update.
        return {name: float(value) / max(due, 1) for name, value in totals.items()}

    def gradient_step(self, batch: SampledBatch) -> dict[str, float | torch.Tensor]:
        raise NotImplementedError

    @property
    def alpha(self) -> torch.Tensor:
        return self.log_alpha.detach().exp()

    def _combined_rewards(self, batch: SampledBatch) -> torch.Tensor:
        own_cadence = self.hp.reward_signal_steps_per_update is not None
        rewards = self.extrinsic_strength * batch.rewards
        for name, signal in self.signals.items():
            strength = getattr(self.settings.reward_signals, name).strength
            step_next = batch.step_next_obs
            rewards = rewards + strength * signal.rewards(batch.obs, batch.actions, step_next)
            if not own_cadence:
                loss = signal.loss(batch.obs, batch.actions, step_next)
                self.step({name: loss}, signal.optimizer)
        if own_cadence and self.signals:
            self._update_signals_on_their_cadence()
        return rewards

    def _update_signals_on_their_cadence(self) -> None:
        """ML-Agents' ``reward_signal_steps_per_update``: one signal update per that many
        recorded steps, each on a minibatch of its own. Gradient step u (``self.updates``)
        stands for u · ``steps_per_update`` steps, so the updates due by then are counted
        from it: no extra state to save, and a resumed run continues the same count."""
        per_step = self.hp.steps_per_update / self.hp.reward_signal_steps_per_update
        due = math.floor(self.updates * per_step + 1e-9)
        due -= math.floor((self.updates - 1) * per_step + 1e-9)
        for _ in range(due):
            index = torch.randint(
                0, self.buffer.size, (self.hp.batch_size,), generator=self.generator
            ).numpy()
            own = SampledBatch(self, index)
            for name, signal in self.signals.items():
                loss = signal.loss(own.obs, own.actions, own.step_next_obs)
                self.step({name: loss}, signal.optimizer)

    def bind_actor_critic(self, actor: nn.Module, critic: TwinCritic) -> None:
        """Own the actor and the twin critic, with the critic's frozen target copy, the one
        optimizer of actor, critic and log α (none for an ``acting_only`` learner), and the
        Polyak update of the target."""
        self.actor = actor
        self.critic = critic
        self.critic_target = copy.deepcopy(critic).requires_grad_(False)
        self.update_targets = PolyakAverager(self.critic_target, critic)
        if not self.acting_only:  # the first optimizer built imports torch._dynamo (~1 s)
            params = [*actor.parameters(), *critic.parameters(), self.log_alpha]
            self.optimizer = torch.optim.Adam(params, lr=self.hp.learning_rate, fused=True)
            self.gradients = FlatGradients(params)

    def apply_losses(
        self,
        alpha_loss: torch.Tensor,
        critic_loss: torch.Tensor,
        actor_loss: torch.Tensor,
        alpha: torch.Tensor,
        statistics: dict[str, torch.Tensor],
    ) -> dict[str, float | torch.Tensor]:
        """One optimizer step on the three losses, then the target update (τ). Returns the
        losses, α and ``statistics`` (detached tensors, reduced once per ``update``)."""
        losses = {"temperature": alpha_loss, "critic": critic_loss, "actor": actor_loss}
        values = self.step(losses, self.optimizer, self.gradients)
        self.update_targets(self.hp.tau)
        return {
            "alpha_loss": values["temperature"],
            "critic_loss": values["critic"],
            "actor_loss": values["actor"],
            "alpha": float(alpha),
            **statistics,
        }

    def step(
        self,
        losses: dict[str, torch.Tensor],
        optimizer: torch.optim.Optimizer,
        gradients: FlatGradients | None = None,
    ) -> dict[str, float]:
        """Check every loss is finite, then one backward pass and one step on their sum.

        The losses touch disjoint parameters (the actor's path through the critic has the
        critic's parameters frozen), so the summed backward gives each its own gradient.
        With ``gradients`` (the optimizer's parameters in one flat buffer) zeroing is one op
        and Adam runs its fused kernel directly (``fused_adam_step``); same values as
        ``zero_grad`` + ``optimizer.step()``.
        """
        values = {}
        for name, loss in losses.items():
            value = loss.item()
            if not math.isfinite(value):
                raise TrainingDiverged(name, value, self.updates)
            values[name] = value
        if gradients is None:
            optimizer.zero_grad(set_to_none=True)
        else:
            gradients.zero()
        sum(losses.values()).backward()
        fused_adam_step(optimizer)
        return values

    def modules(self) -> dict[str, nn.Module | torch.optim.Optimizer]:
        """Networks and optimizers (an ``acting_only`` learner has no optimizer)."""
        parts: dict[str, nn.Module | torch.optim.Optimizer] = {
            "actor": self.actor,
            "critic": self.critic,
            "critic_target": self.critic_target,
        }
        if not self.acting_only:
            parts["optimizer"] = self.optimizer
        for name, signal in self.signals.items():
            parts[name] = signal
            if not self.acting_only:
                parts[f"{name}_optimizer"] = signal.optimizer
        return parts
