"""Brain settings with ML-Agents' names and defaults, as typed classes; unknown keys are errors.

This module imports no torch: ``mdrlbt validate`` checks brains with it.
ML-Agents' trainer settings (``mlagents/trainers/settings.py``) are the reference for names
and defaults; keys ML-Agents does not have are marked in their docstrings.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

Schedule = Literal["linear", "constant"]


class Strict(BaseModel):
    # .inf and .nan are refused in every setting: an infinite learning rate trains to nan
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class PPOHyperparameters(Strict):
    batch_size: Annotated[int, Field(gt=0)] = 1024
    buffer_size: Annotated[int, Field(gt=0)] = 10240
    learning_rate: Annotated[float, Field(gt=0)] = 3.0e-4
    beta: Annotated[float, Field(ge=0)] = 5.0e-3
    epsilon: Annotated[float, Field(gt=0)] = 0.2
    lambd: Annotated[float, Field(ge=0, le=1)] = 0.95
    num_epoch: Annotated[int, Field(gt=0)] = 3
    learning_rate_schedule: Schedule = "linear"
    beta_schedule: Schedule = "linear"
    epsilon_schedule: Schedule = "linear"
    max_grad_norm: Annotated[float, Field(gt=0)] = 0.5
    """Not an ML-Agents key (it clips at 0.5 internally); exposed here."""
    clip_value: bool = False
    """Not an ML-Agents key: PPO's optional value-function clipping (by ``epsilon``)."""
    normalize_advantage: bool = True
    """Not an ML-Agents key (it always normalizes)."""


class SACHyperparameters(Strict):
    batch_size: Annotated[int, Field(gt=0)] = 128
    buffer_size: Annotated[int, Field(gt=0)] = 50000
    buffer_init_steps: Annotated[int, Field(ge=0)] = 0
    learning_rate: Annotated[float, Field(gt=0)] = 3.0e-4
    learning_rate_schedule: Schedule = "constant"
    tau: Annotated[float, Field(gt=0, le=1)] = 0.005
    steps_per_update: Annotated[float, Field(gt=0)] = 1.0
    init_entcoef: Annotated[float, Field(gt=0)] = 1.0
    reward_signal_steps_per_update: Annotated[float, Field(gt=0)] | None = None
    """ML-Agents' meaning: one update of the curiosity/RND networks every this many recorded
    steps, each on its own minibatch sampled from the replay buffer (ML-Agents' default is
    ``steps_per_update``). Unset (``None``), each gradient step also updates them on its own
    minibatch, which is that default. Refused without a curiosity or rnd signal, where it
    would do nothing (``inactive_settings``)."""
    n_step_return: Annotated[int, Field(ge=1)] = 1
    """Not an ML-Agents key: critic targets sum up to this many transitions of a slot before
    bootstrapping (Rainbow's n-step returns), which carries a sparse reward back n times
    faster; 1 is the one-step target of the SAC papers."""
    save_replay_buffer: bool = False
    target_entropy_scale: Annotated[float, Field(gt=0)] = 0.2
    """Discrete SAC's target entropy is this scale times log|A| (ML-Agents'
    ``discrete_target_entropy_scale``, 0.2, which it does not expose as a key; Christodoulou
    2019 uses 0.98, which kept this tool's navigators near a uniform policy)."""


class NetworkSettings(Strict):
    hidden_units: Annotated[int, Field(gt=0)] = 128
    num_layers: Annotated[int, Field(gt=0)] = 2
    normalize: bool = False
    activation: Literal["relu", "tanh"] = "relu"
    """Not an ML-Agents key (it uses swish); ReLU is the fast choice on these CPUs."""


class ExtrinsicSettings(Strict):
    gamma: Annotated[float, Field(ge=0, le=1)] = 0.99
    strength: Annotated[float, Field(ge=0)] = 1.0


class CuriositySettings(Strict):
    gamma: Annotated[float, Field(ge=0, le=1)] = 0.99
    strength: Annotated[float, Field(ge=0)] = 1.0
    encoding_size: Annotated[int, Field(gt=0)] = 64
    learning_rate: Annotated[float, Field(gt=0)] = 3.0e-4


class RNDSettings(Strict):
    gamma: Annotated[float, Field(ge=0, le=1)] = 0.99
    strength: Annotated[float, Field(ge=0)] = 1.0
    encoding_size: Annotated[int, Field(gt=0)] = 64
    learning_rate: Annotated[float, Field(gt=0)] = 1.0e-4


class RewardSignals(Strict):
    extrinsic: ExtrinsicSettings = ExtrinsicSettings()
    curiosity: CuriositySettings | None = None
    rnd: RNDSettings | None = None


class NodeRewards(Strict):
    """Not an ML-Agents key: defaults for the reward constants of the ``Learn`` nodes that
    use the brain (``success_reward``, ...); a node's own attribute wins over these, and
    these win over the scenario's and the node type's defaults."""

    success_reward: float | None = None
    failure_reward: float | None = None
    step_penalty: float | None = None
    wall_penalty: float | None = None
    violation_penalty: float | None = None
    task_reward: float | None = None
    item_reward: float | None = None
    progress_reward: float | None = None


class BrainSettings(Strict):
    """One brain of a tree file: ``brains: {NAME: BrainSettings}``.

    ``actions`` names an action space of the scenario (``move4``: forward, backward, turn
    left, turn right; ``thrust_turn``: continuous) or is omitted for a brain that drives
    learning composite nodes (its actions are the node's children).
    """

    algorithm: Literal["ppo", "sac"]
    observations: list[str] = Field(default_factory=list)
    actions: str | None = None
    hyperparameters: dict[str, object] = Field(default_factory=dict)
    network_settings: NetworkSettings = NetworkSettings()
    reward_signals: RewardSignals = RewardSignals()
    rewards: NodeRewards = NodeRewards()
    time_horizon: Annotated[int, Field(gt=0)] | None = None
    """ML-Agents' meaning, for PPO: every slot's trajectory is cut after this many decisions
    (counted from its episode's start or its last cut) and bootstrapped from V(s') there, so
    GAE never looks further ahead. Unset (``None``, not ML-Agents' 64), trajectories are cut
    only where the rollout buffer ends, as before the setting acted; every cut also happens
    there. Refused with SAC (``inactive_settings``): its one-step targets follow no
    trajectory (ML-Agents' SAC uses it only to batch experiences into the replay buffer)."""
    overlap_updates: bool = False
    """Not an ML-Agents key, for PPO: each update runs in a thread of its own while the next
    rollout is collected with the weights and normalizer from before it (one update of policy
    lag, as asynchronous PPO accepts), so the simulation does not wait for it. Runs are then
    not bit-identical to those without it (seeded runs still repeat). ``train --ray`` waits
    for the update before it sends the weights to its workers, so there it only moves the
    update. Refused with SAC (``inactive_settings``): its updates interleave with the steps
    it records."""
    action_repeat: Annotated[int, Field(gt=0)] = 1
    """Not an ML-Agents key (its ``DecisionRequester.DecisionPeriod`` plays this part in a
    Unity scene): control steps each decision of an action brain is held for. One
    transition then spans them (an SMDP step, discounted by gamma to the power of its
    steps), which widens the gaps between action values that Q-learning must resolve."""
    max_steps: Annotated[int, Field(gt=0)] = 500000
    init_from: str | None = None
    frozen: bool = False
    seed: int | None = None

    def ppo(self) -> PPOHyperparameters:
        return PPOHyperparameters.model_validate(self.hyperparameters)

    def sac(self) -> SACHyperparameters:
        return SACHyperparameters.model_validate(self.hyperparameters)

    def typed_hyperparameters(self) -> PPOHyperparameters | SACHyperparameters:
        return self.ppo() if self.algorithm == "ppo" else self.sac()


def inactive_settings(settings: BrainSettings) -> list[tuple[str, str, str]]:
    """Settings given that would have no effect: (dotted key, what is wrong, what to do).
    ``mdrlbt validate`` reports them at their key; building a learner refuses them."""
    found: list[tuple[str, str, str]] = []
    if settings.algorithm == "sac" and settings.time_horizon is not None:
        found.append(
            (
                "time_horizon",
                "time_horizon has no effect with algorithm 'sac': its one-step targets follow "
                "no trajectory",
                "remove it: it only cuts PPO's advantage estimates",
            )
        )
    if settings.algorithm == "sac" and settings.overlap_updates:
        found.append(
            (
                "overlap_updates",
                "overlap_updates has no effect with algorithm 'sac': its updates interleave "
                "with the steps it records, with no rollout to overlap",
                "remove it: it only overlaps PPO's updates with collecting",
            )
        )
    rate = settings.hyperparameters.get("reward_signal_steps_per_update")
    signals = settings.reward_signals
    if (
        settings.algorithm == "sac"
        and rate is not None
        and signals.curiosity is None
        and signals.rnd is None
    ):
        found.append(
            (
                "hyperparameters.reward_signal_steps_per_update",
                "reward_signal_steps_per_update has no effect without a curiosity or rnd "
                "reward signal",
                "add reward_signals.curiosity or reward_signals.rnd, or remove it",
            )
        )
    return found
