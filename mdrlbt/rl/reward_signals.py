"""Intrinsic reward signals as in ML-Agents: ICM curiosity and RND.

Each signal has its own ``gamma`` and ``strength``; PPO gives every signal its own value head
and its own GAE, and sums the advantages (ML-Agents' ``reward_signals`` design). SAC adds the
strength-weighted intrinsic reward to the extrinsic one (one critic, extrinsic gamma).
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional

from mdrlbt.rl.config import CuriositySettings, NetworkSettings, RewardSignals, RNDSettings
from mdrlbt.rl.networks import mlp
from mdrlbt.rl.normalizers import RunningScalarStd
from mdrlbt.rl.transitions import ActionSpace


class Curiosity(nn.Module):
    """Intrinsic Curiosity Module (Pathak et al. 2017).

    An encoder φ is trained by an inverse model (predict a from φ(s), φ(s')) so it keeps only
    what the agent controls; a forward model predicts φ(s') from φ(s) and a. The intrinsic reward
    is the forward error ½‖f(φ(s), a) − φ(s')‖², capped at 1/strength as ML-Agents does. The
    loss weights (0.2 forward, 0.8 inverse, ×10) are ML-Agents'.
    """

    def __init__(
        self,
        obs_size: int,
        space: ActionSpace,
        settings: CuriositySettings,
        seed: int,
        acting_only: bool = False,
    ) -> None:
        super().__init__()
        torch.manual_seed(seed)
        size = settings.encoding_size
        body = NetworkSettings(hidden_units=size, num_layers=1)
        self.space = space
        self.settings = settings
        self.encoder = nn.Sequential(mlp(obs_size, size, body), nn.ReLU())
        self.inverse = mlp(2 * size, space.size, body)
        self.forward_model = mlp(size + space.size, size, body)
        if not acting_only:
            self.optimizer = torch.optim.Adam(self.parameters(), lr=settings.learning_rate)

    def _action_input(self, actions: torch.Tensor) -> torch.Tensor:
        if self.space.discrete:
            return functional.one_hot(actions, self.space.size).float()
        return actions.clamp(-1.0, 1.0)

    def _errors(
        self, obs: torch.Tensor, actions: torch.Tensor, next_obs: torch.Tensor
    ) -> tuple[torch.Tensor, torch.Tensor]:
        encoding, next_encoding = self.encoder(obs), self.encoder(next_obs)
        predicted = self.forward_model(torch.cat([encoding, self._action_input(actions)], -1))
        forward_error = 0.5 * (predicted - next_encoding).pow(2).sum(-1)
        inverse_out = self.inverse(torch.cat([encoding, next_encoding], -1))
        if self.space.discrete:
            inverse_error = functional.cross_entropy(inverse_out, actions, reduction="none")
        else:
            inverse_error = 0.5 * (inverse_out - self._action_input(actions)).pow(2).sum(-1)
        return forward_error, inverse_error

    def rewards(
        self, obs: torch.Tensor, actions: torch.Tensor, next_obs: torch.Tensor
    ) -> torch.Tensor:
        with torch.no_grad():
            forward_error, _ = self._errors(obs, actions, next_obs)
        return forward_error.clamp(max=1.0 / max(self.settings.strength, 1e-8))

    def loss(
        self, obs: torch.Tensor, actions: torch.Tensor, next_obs: torch.Tensor
    ) -> torch.Tensor:
        forward_error, inverse_error = self._errors(obs, actions, next_obs)
        return 10.0 * (0.2 * forward_error.mean() + 0.8 * inverse_error.mean())


class RandomNetworkDistillation(nn.Module):
    """RND (Burda et al. 2018): a fixed random target net and a predictor trained to match it.

    The intrinsic reward ‖p(s') − t(s')‖² is high where the predictor has seen little, and is
    divided by a running std of these rewards so its scale stays stable over training.
    """

    def __init__(
        self,
        obs_size: int,
        space: ActionSpace,
        settings: RNDSettings,
        seed: int,
        acting_only: bool = False,
    ) -> None:
        super().__init__()
        torch.manual_seed(seed)
        body = NetworkSettings(hidden_units=settings.encoding_size, num_layers=2)
        self.settings = settings
        self.target = mlp(obs_size, settings.encoding_size, body)
        self.predictor = mlp(obs_size, settings.encoding_size, body)
        self.target.requires_grad_(False)
        if not acting_only:
            self.optimizer = torch.optim.Adam(
                self.predictor.parameters(), lr=settings.learning_rate
            )
        self.reward_std = RunningScalarStd()

    def _errors(self, next_obs: torch.Tensor) -> torch.Tensor:
        return (self.predictor(next_obs) - self.target(next_obs)).pow(2).sum(-1)

    def rewards(
        self, obs: torch.Tensor, actions: torch.Tensor, next_obs: torch.Tensor
    ) -> torch.Tensor:
        with torch.no_grad():
            raw = self._errors(next_obs)
        self.reward_std.update(raw.numpy())
        return raw / self.reward_std.std

    def loss(
        self, obs: torch.Tensor, actions: torch.Tensor, next_obs: torch.Tensor
    ) -> torch.Tensor:
        return self._errors(next_obs).mean()

    def get_extra_state(self) -> dict[str, torch.Tensor]:
        return self.reward_std.stats.state_dict()

    def set_extra_state(self, state: dict[str, torch.Tensor]) -> None:
        self.reward_std.stats.load_state_dict(state)


RewardSignal = Curiosity | RandomNetworkDistillation


def make_reward_signals(
    settings: RewardSignals, obs_size: int, space: ActionSpace, seed: int, acting_only: bool = False
) -> dict[str, RewardSignal]:
    """The intrinsic signals a brain asks for, by their settings name, in a fixed order
    (``acting_only``: without optimizers, for a learner that only acts)."""
    signals: dict[str, RewardSignal] = {}
    if settings.curiosity is not None:
        curiosity = settings.curiosity
        signals["curiosity"] = Curiosity(obs_size, space, curiosity, seed + 1, acting_only)
    if settings.rnd is not None:
        rnd = settings.rnd
        signals["rnd"] = RandomNetworkDistillation(obs_size, space, rnd, seed + 2, acting_only)
    return signals
