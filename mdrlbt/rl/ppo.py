"""Proximal Policy Optimization (Schulman et al. 2017) with GAE, reward signals and masks.

Reads top to bottom like CleanRL's ``ppo.py``: ``act`` answers a batch of decision requests,
``record`` stores finished transitions, ``update`` runs when the buffer holds ``buffer_size``:

1. values V(s), V(s') of every stored transition under the current network, one head per
   reward signal (extrinsic, curiosity, rnd), and the intrinsic rewards;
2. GAE(λ) per signal with that signal's discount γ^k per transition (SMDP steps), advantages
   summed over signals, normalized over the buffer; intrinsic signals are non-episodic;
   chains are cut (and bootstrapped) where the buffer ends and, with ``time_horizon``,
   every ``time_horizon`` decisions of a slot (``buffers.horizon_cuts``);
3. ``num_epoch`` passes of minibatches of the clipped surrogate
   L = −min(ρA, clip(ρ, 1±ε)A) + ½ Σ_signals (V − R)² − β H(π), with ρ = π/π_old,
   optional value clipping, gradient-norm clipping and ML-Agents' linear schedules;
4. the observation normalizer absorbs the buffer (after the update, so that the log-probs
   recorded during collection and recomputed during the update use the same normalization).

With ``overlap_updates`` the brain calls ``start_update`` instead of ``update``: the same
update runs in a thread while recording goes on into a second buffer and acting on copies of
the weights (``act`` reads views of the parameters, which the optimizer writes in place);
``finish_update`` waits for it, then acting takes the new weights and the normalizer absorbs
the buffer, as ``update`` ends. Collecting thus goes on during the update (one update of
policy lag) on the core the update, pinned to one torch thread, leaves free.

``update`` returns the mean losses and the diagnostics CleanRL and SB3 log: entropy (and,
for discrete actions, its fraction of the uniform policy's), approx-KL, clip fraction and the
extrinsic head's explained variance; the minibatches only stack tensors, reduced once.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable

import numpy as np
import torch
from torch import nn

from mdrlbt.rl.adam_step import fused_adam_step
from mdrlbt.rl.buffers import RolloutBuffer, generalized_advantages, horizon_cuts
from mdrlbt.rl.config import BrainSettings, PPOHyperparameters
from mdrlbt.rl.errors import TrainingDiverged
from mdrlbt.rl.flat_gradients import FlatGradients
from mdrlbt.rl.inference import Head, InferencePolicy, policy_of
from mdrlbt.rl.networks import ActorCritic
from mdrlbt.rl.normalizers import IdentityNormalizer, RunningNormalizer
from mdrlbt.rl.reward_signals import make_reward_signals
from mdrlbt.rl.sampling import (
    ActionNoise,
    categorical_entropy,
    categorical_log_prob,
    check_mask,
    gaussian_entropy,
    gaussian_log_prob,
    masked_logits,
    numpy_gaussian_log_prob,
    numpy_gumbel_max,
    numpy_masked_log_softmax,
)
from mdrlbt.rl.schedules import BETA_FLOOR, EPSILON_FLOOR, LEARNING_RATE_FLOOR, Decayed
from mdrlbt.rl.transitions import ActionSpace, Decision, Explanation, Transitions


class PPO:
    """One brain trained with PPO; ``slots`` tell apart the trajectories that feed it."""

    def __init__(
        self,
        settings: BrainSettings,
        obs_size: int,
        space: ActionSpace,
        seed: int = 0,
        max_batch: int = 1024,
        acting_only: bool = False,
    ) -> None:
        self.settings = settings
        self.acting_only = acting_only
        self.hp: PPOHyperparameters = settings.ppo()
        self.obs_size = obs_size
        self.space = space
        torch.manual_seed(seed)
        self.generator = torch.Generator().manual_seed(seed)
        net = settings.network_settings
        signals = settings.reward_signals
        self.signals = make_reward_signals(signals, obs_size, space, seed, acting_only)
        self.gammas = [signals.extrinsic.gamma] + [
            getattr(signals, name).gamma for name in self.signals
        ]
        self.strengths = [signals.extrinsic.strength] + [
            getattr(signals, name).strength for name in self.signals
        ]
        torch.manual_seed(seed)
        self.network = ActorCritic(obs_size, space.size, space.discrete, len(self.gammas), net)
        if not acting_only:  # building the first optimizer alone imports torch._dynamo (~1 s)
            self.optimizer = torch.optim.Adam(
                self.network.parameters(),
                lr=self.hp.learning_rate,
                eps=1e-5,
                fused=True,
            )
            self.gradients = FlatGradients(list(self.network.parameters()))
        self.policy = self.network.numpy_policy()
        self.log_std = self.network.log_std.detach().numpy()
        self.normalizer = RunningNormalizer(obs_size) if net.normalize else IdentityNormalizer(0)
        self.buffer = RolloutBuffer(self.hp.buffer_size, max_batch, obs_size, space)
        overlap = settings.overlap_updates and not acting_only
        self._spare_buffer = (
            RolloutBuffer(self.hp.buffer_size, max_batch, obs_size, space) if overlap else None
        )
        """``overlap_updates``: the buffer recording goes on into while an update runs."""
        self._running: _UpdateThread | None = None
        """``overlap_updates``: the update in flight and the buffer it learns from."""
        self.signal_reward_means: dict[str, float] = {}
        self.steps = 0
        self.updates = 0
        self.diagnostics: tuple[str, ...] = (
            ("entropy", "entropy_fraction") if space.discrete else ("entropy",)
        ) + ("approx_kl", "clip_fraction", "explained_variance", "value_loss", "policy_loss")
        """The statistics of ``update`` that say how learning goes (metrics columns)."""
        self.frozen = settings.frozen
        max_steps = settings.max_steps
        self.learning_rate = Decayed(
            self.hp.learning_rate_schedule, self.hp.learning_rate, LEARNING_RATE_FLOOR, max_steps
        )
        self.beta = Decayed(self.hp.beta_schedule, self.hp.beta, BETA_FLOOR, max_steps)
        self.epsilon = Decayed(self.hp.epsilon_schedule, self.hp.epsilon, EPSILON_FLOOR, max_steps)

    # -- acting -------------------------------------------------------------------------------
    def act(
        self,
        obs: np.ndarray,
        mask: np.ndarray | None = None,
        deterministic: bool = False,
        noise: ActionNoise | None = None,
    ) -> Decision:
        """Answer ``B`` requests in one forward pass (numpy); ``mask[B, A]`` True = allowed."""
        out = self.policy(self.normalizer.normalize(obs))
        if self.space.discrete:
            if mask is not None:
                check_mask(mask)
            log_probs_all = numpy_masked_log_softmax(out, mask)
            if deterministic:
                actions = np.argmax(log_probs_all, axis=-1)
            else:
                uniform = self._uniform(out.shape) if noise is None else noise.uniform(out.shape)
                actions = numpy_gumbel_max(log_probs_all, uniform)
            log_probs = np.take_along_axis(log_probs_all, actions[:, None], -1)[:, 0]
        else:
            log_std = self.log_std
            actions = out
            if not deterministic:
                if noise is None:
                    normal = torch.randn(out.shape, generator=self.generator).numpy()
                else:
                    normal = noise.normal(out.shape).astype(np.float32)
                actions = out + normal * np.exp(log_std)
            log_probs = numpy_gaussian_log_prob(out, log_std, actions)
        return Decision(actions, log_probs.astype(np.float32, copy=False))

    def inference_policy(self) -> InferencePolicy:
        """What ``act`` computes, as arrays (``mdrlbt.rl.inference``)."""
        if self.space.discrete:
            return policy_of(self, Head.CATEGORICAL, self.policy)
        return policy_of(self, Head.GAUSSIAN, self.policy, self.log_std)

    def explain(self, obs: np.ndarray, mask: np.ndarray | None = None) -> Explanation:
        """The policy's probabilities and the extrinsic value head's estimate for ``B``
        requests (no noise is drawn, nothing changes)."""
        normalized = self.normalizer.normalize(obs)
        out = self.policy(normalized)
        if self.space.discrete:
            probs = np.exp(numpy_masked_log_softmax(out, mask))
        else:
            probs = np.full(out.shape, np.nan, dtype=np.float32)
        with torch.no_grad():
            values = self.network.split(self.network(torch.from_numpy(normalized)))[1][:, 0]
        return Explanation(probs.astype(np.float32, copy=False), values.numpy())

    def _uniform(self, shape: tuple[int, ...]) -> np.ndarray:
        """Noise from the learner's torch generator, so one saved state covers all sampling."""
        return torch.rand(shape, generator=self.generator).numpy()

    # -- collecting ---------------------------------------------------------------------------
    def record(self, batch: Transitions) -> None:
        if self.frozen:
            return
        batch.check(self.obs_size, self.space)
        self.buffer.add(batch)
        self.steps += len(batch)

    def ready(self) -> bool:
        return self.buffer.full and not self.frozen

    # -- learning -----------------------------------------------------------------------------
    def _targets(
        self, buf: RolloutBuffer, obs: torch.Tensor, next_obs: torch.Tensor, actions: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """Summed advantages [N], per-signal returns [N, S] and old values [N, S]."""
        size = buf.size
        with torch.no_grad():
            values = self.network.split(self.network(obs))[1].double().numpy()
            next_values = self.network.split(self.network(next_obs))[1].double().numpy()
            rewards = [buf.rewards[:size].astype(np.float64)]
            for name, signal in self.signals.items():
                rewards.append(signal.rewards(obs, actions, next_obs).double().numpy())
                self.signal_reward_means[name] = float(rewards[-1].mean())
        bounds = np.asarray(buf.row_bounds)
        terminated, truncated = buf.terminated[:size], buf.truncated[:size]
        horizon = self.settings.time_horizon
        if horizon is not None:
            episode_ended = terminated | truncated
            cuts = horizon_cuts(buf.slots[:size], episode_ended, horizon, bounds)
            truncated = truncated | cuts
        # Intrinsic returns are not episodic (Burda et al. 2018, section 2.3): an episode's end
        # only cuts the chain and bootstraps, so reaching a goal does not cost curiosity reward.
        no_termination, ended = np.zeros_like(terminated), terminated | truncated
        advantages = np.zeros(size)
        returns = np.empty((size, len(self.gammas)))
        for head, (gamma, strength) in enumerate(zip(self.gammas, self.strengths, strict=True)):
            adv, ret = generalized_advantages(
                buf.slots[:size],
                strength * rewards[head],
                values[:, head],
                next_values[:, head],
                np.power(gamma, buf.steps[:size].astype(np.float64)),
                terminated if head == 0 else no_termination,
                truncated if head == 0 else ended,
                self.hp.lambd,
                bounds,
            )
            advantages += adv
            returns[:, head] = ret
        return (
            torch.from_numpy(advantages.astype(np.float32)),
            torch.from_numpy(returns.astype(np.float32)),
            torch.from_numpy(values.astype(np.float32)),
        )

    def update(self) -> dict[str, float]:
        """One PPO update on the whole buffer; raises ``TrainingDiverged`` on a NaN/inf loss."""
        self.updates += 1
        statistics = self._learn(self.buffer, self.steps, self.generator)
        self._absorb(self.buffer)
        return statistics

    def _absorb(self, buf: RolloutBuffer) -> None:
        """After an update: the normalizer absorbs the buffer it learned from, which empties."""
        self.normalizer.update(buf.obs[: buf.size])
        buf.clear()

    def _learn(
        self, buf: RolloutBuffer, steps: int, generator: torch.Generator
    ) -> dict[str, float]:
        """The update's optimizer steps on ``buf``, with the schedules at ``steps`` and the
        minibatch order from ``generator``; the normalizer and ``buf`` stay as they are."""
        size, hp = buf.size, self.hp
        obs = torch.from_numpy(self.normalizer.normalize(buf.obs[:size]))
        next_obs = torch.from_numpy(self.normalizer.normalize(buf.next_obs[:size]))
        actions = torch.from_numpy(buf.actions[:size])
        old_log_probs = torch.from_numpy(buf.log_probs[:size])
        # An all-allowed mask changes no logit; skipping it saves two ops per minibatch.
        all_allowed = buf.masks is None or bool(buf.masks[:size].all())
        masks = None if all_allowed else torch.from_numpy(buf.masks[:size])
        advantages, returns, old_values = self._targets(buf, obs, next_obs, actions)
        # A NaN/inf target would make the value loss non-finite in some minibatch; stop before
        # the first minibatch so that no parameter moves.
        self._check_finite("value", returns.sum() + advantages.sum())

        lr, beta, epsilon = (s.at(steps) for s in (self.learning_rate, self.beta, self.epsilon))
        for group in self.optimizer.param_groups:
            group["lr"] = lr
        if hp.normalize_advantage and size > 1:
            # Over the whole buffer, as ML-Agents does (SB3 normalizes each minibatch).
            advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
        history: list[torch.Tensor] = []
        log_ratios: list[torch.Tensor] = []
        signal_losses: list[float] = []
        columns = [obs, actions, old_log_probs, advantages, returns, old_values, next_obs]
        for _ in range(hp.num_epoch):
            order = torch.randperm(size, generator=generator)
            # One gather per column per epoch; each minibatch is then a slice (a view).
            shuffled = [column[order] for column in columns]
            shuffled_masks = None if masks is None else masks[order]
            for start in range(0, size, hp.batch_size):
                part = slice(start, start + hp.batch_size)
                mb_obs, mb_actions, mb_log_probs, mb_adv, mb_ret, mb_values, mb_next = (
                    column[part] for column in shuffled
                )
                losses = self._losses(
                    mb_obs,
                    mb_actions,
                    None if shuffled_masks is None else shuffled_masks[part],
                    mb_log_probs,
                    mb_adv,
                    mb_ret,
                    mb_values,
                    epsilon,
                )
                policy_loss, value_loss, entropy, log_ratio = losses
                loss = policy_loss + 0.5 * value_loss - beta * entropy
                if not np.isfinite(loss.item()):
                    self._raise_diverged(losses[:3])
                self.gradients.zero()
                loss.backward()
                self.gradients.clip_norm(hp.max_grad_norm)
                fused_adam_step(self.optimizer)
                history.append(torch.stack(losses[:3]).detach())
                log_ratios.append(log_ratio)
                if self.signals:
                    signal_losses.append(self._update_signals(mb_obs, mb_actions, mb_next))
        max_entropy = self._uniform_entropy(masks, size)
        explained = explained_variance(old_values[:, 0], returns[:, 0])
        # One reduction per update: the minibatches only kept their losses and log-ratios.
        ratio_statistics = _ratio_statistics(torch.cat(log_ratios), epsilon)
        means = torch.cat([torch.stack(history).mean(0), ratio_statistics, explained.view(1)])
        means = means.tolist()
        policy_mean, value_mean, entropy_mean, kl_mean, clipped_mean, explained_value = means
        fraction = {} if max_entropy is None else {"entropy_fraction": entropy_mean / max_entropy}
        return {
            "policy_loss": policy_mean,
            "value_loss": value_mean,
            "entropy": entropy_mean,
            **fraction,
            "approx_kl": kl_mean,
            "clip_fraction": clipped_mean,
            "explained_variance": explained_value,
            "reward_signal_loss": float(np.mean(signal_losses)) if signal_losses else 0.0,
            "learning_rate": lr,
            **{f"{name}_reward": value for name, value in self.signal_reward_means.items()},
        }

    # -- overlapped updates (``overlap_updates``) -------------------------------------------
    def start_update(self) -> None:
        """Start the update of the full buffer in a thread and return at once: recording goes
        on into the spare buffer, acting on copies of the weights (the update writes the
        parameters ``self.policy`` views) and on the normalizer as it is. One update at a
        time: ``finish_update`` the one in flight first."""
        if self._running is not None:
            raise RuntimeError("an update is in flight: finish_update() it first")
        assert self._spare_buffer is not None, "overlap_updates is off"
        full, self.buffer, self._spare_buffer = self.buffer, self._spare_buffer, None
        self.policy = self.policy.copy()
        self.log_std = self.log_std.copy()
        self.updates += 1
        steps = self.steps  # the schedules' point: recording goes on counting meanwhile
        # The update shuffles with a generator of its own, seeded here from the learner's:
        # acting draws from the learner's meanwhile, and a seeded run still repeats.
        seed = int(torch.randint(2**62, (1,), generator=self.generator))
        shuffling = torch.Generator().manual_seed(seed)
        self._running = _UpdateThread(full, lambda: self._learn(full, steps, shuffling))

    def finish_update(self) -> dict[str, float] | None:
        """Wait for the update in flight, if any; then act on its weights and let the
        normalizer absorb its buffer. Its statistics (``None`` if none was in flight); its
        exception (``TrainingDiverged``) is raised here."""
        if self._running is None:
            return None
        running, self._running = self._running, None
        statistics = running.result()
        self.policy = self.network.numpy_policy()
        self.log_std = self.network.log_std.detach().numpy()
        self._absorb(running.buffer)
        self._spare_buffer = running.buffer
        return statistics

    def _uniform_entropy(self, masks: torch.Tensor | None, size: int) -> float | None:
        """Mean entropy of the uniform policy over each row's allowed actions (the largest a
        discrete policy can have); ``None`` for continuous actions, which have no maximum."""
        if not self.space.discrete:
            return None
        if masks is None:
            return math.log(self.space.size)
        return float(np.log(masks.sum(-1).numpy()).mean()) if size else None

    def _raise_diverged(self, losses: tuple[torch.Tensor, ...]) -> None:
        for name, value in zip(("policy", "value", "entropy"), losses, strict=True):
            self._check_finite(name, value)
        raise TrainingDiverged("total", float("nan"), self.updates)

    def _losses(
        self,
        obs: torch.Tensor,
        actions: torch.Tensor,
        masks: torch.Tensor | None,
        old_log_probs: torch.Tensor,
        advantages: torch.Tensor,
        returns: torch.Tensor,
        old_values: torch.Tensor,
        eps: float,
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """Clipped surrogate loss, value loss (summed over heads), mean entropy, and the
        log-ratios log π/π_old without gradient (for ``_ratio_statistics``)."""
        out, values = self.network.split(self.network(obs))
        if self.space.discrete:
            log_probs_all = torch.log_softmax(masked_logits(out, masks), -1)
            log_probs = categorical_log_prob(log_probs_all, actions)
            entropy = categorical_entropy(log_probs_all).mean()
        else:
            log_std = self.network.log_std.expand_as(out)
            log_probs = gaussian_log_prob(out, log_std, actions)
            entropy = gaussian_entropy(log_std).mean()
        log_ratio = log_probs - old_log_probs
        ratio = torch.exp(log_ratio)
        surrogate = torch.min(ratio * advantages, ratio.clamp(1.0 - eps, 1.0 + eps) * advantages)
        value_error = (values - returns).pow(2)
        if self.hp.clip_value:
            clipped = old_values + (values - old_values).clamp(-eps, eps)
            value_error = torch.max(value_error, (clipped - returns).pow(2))
        return -surrogate.mean(), value_error.sum(-1).mean(), entropy, log_ratio.detach()

    def _update_signals(
        self, obs: torch.Tensor, actions: torch.Tensor, next_obs: torch.Tensor
    ) -> float:
        total = 0.0
        for name, signal in self.signals.items():
            loss = signal.loss(obs, actions, next_obs)
            self._check_finite(name, loss)
            signal.optimizer.zero_grad(set_to_none=True)
            loss.backward()
            signal.optimizer.step()
            total += loss.item()
        return total

    def _check_finite(self, name: str, loss: torch.Tensor) -> None:
        value = loss.item()
        if not np.isfinite(value):
            raise TrainingDiverged(name, value, self.updates)

    # -- checkpoints --------------------------------------------------------------------------
    def modules(self) -> dict[str, nn.Module | torch.optim.Optimizer]:
        """Networks and optimizers (an ``acting_only`` learner has no optimizer)."""
        parts: dict[str, nn.Module | torch.optim.Optimizer] = {"network": self.network}
        if not self.acting_only:
            parts["optimizer"] = self.optimizer
        for name, signal in self.signals.items():
            parts[name] = signal
            if not self.acting_only:
                parts[f"{name}_optimizer"] = signal.optimizer
        return parts


class _UpdateThread:
    """One update running in a thread of its own, and the buffer it learns from."""

    def __init__(self, buffer: RolloutBuffer, update: Callable[[], dict[str, float]]) -> None:
        self.buffer = buffer
        self._statistics: dict[str, float] | None = None
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, args=(update,), name="ppo-update")
        self._thread.start()

    def _run(self, update: Callable[[], dict[str, float]]) -> None:
        try:
            self._statistics = update()
        except BaseException as error:  # raised again in the thread that waits for it
            self._error = error

    def result(self) -> dict[str, float]:
        """Wait for the update; its statistics, or its exception raised in this thread."""
        self._thread.join()
        if self._error is not None:
            raise self._error
        assert self._statistics is not None
        return self._statistics


def explained_variance(values: torch.Tensor, returns: torch.Tensor) -> torch.Tensor:
    """1 − Var(R − V) / Var(R): 1 when the critic predicts the returns, 0 when it predicts no
    better than their mean, negative when worse; NaN when the returns do not vary."""
    returns_variance = returns.var(unbiased=False)
    if returns.numel() < 2:
        return torch.tensor(float("nan"))
    ratio = (returns - values).var(unbiased=False) / returns_variance
    return torch.where(returns_variance > 0, 1.0 - ratio, float("nan"))


def _ratio_statistics(log_ratio: torch.Tensor, eps: float) -> torch.Tensor:
    """[approx-KL(π_old ‖ π), share of ratios outside 1 ± ε] over every minibatch row of an
    update: Schulman's low-variance estimator (ρ − 1) − log ρ, as CleanRL logs it."""
    ratio = log_ratio.exp()
    approx_kl = ((ratio - 1.0) - log_ratio).mean()
    clip_fraction = ((ratio - 1.0).abs() > eps).float().mean()
    return torch.stack([approx_kl, clip_fraction])
