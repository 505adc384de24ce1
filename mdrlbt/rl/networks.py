"""Networks shared by PPO, SAC and the reward signals: MLPs, policy heads and twin critics.

Defaults follow the notes on these CPUs: ReLU hidden layers (about half the cost of tanh at
large batches) and the twin critics of SAC evaluated as one batched matmul (``torch.baddbmm``)
instead of two separate networks.
"""

from __future__ import annotations

import math

import numpy as np
import torch
from torch import nn

from mdrlbt.rl.config import NetworkSettings

_ACTIVATIONS: dict[str, type[nn.Module]] = {"relu": nn.ReLU, "tanh": nn.Tanh}
_ACTIVATION_FUNCTIONS = {"relu": torch.relu, "tanh": torch.tanh}


def mlp(
    in_size: int, out_size: int, settings: NetworkSettings, out_gain: float = 1.0
) -> nn.Sequential:
    """``num_layers`` hidden layers of ``hidden_units``, orthogonal init (as CleanRL/SB3)."""
    layers: list[nn.Module] = []
    size = in_size
    for _ in range(settings.num_layers):
        layers += [_orthogonal(nn.Linear(size, settings.hidden_units), math.sqrt(2.0))]
        layers += [_ACTIVATIONS[settings.activation]()]
        size = settings.hidden_units
    layers.append(_orthogonal(nn.Linear(size, out_size), out_gain))
    return nn.Sequential(*layers)


def _orthogonal(layer: nn.Linear, gain: float) -> nn.Linear:
    nn.init.orthogonal_(layer.weight, gain)
    nn.init.zeros_(layer.bias)
    return layer


class SquashedGaussianActor(nn.Module):
    """SAC's actor: mean and state-dependent log-std of a Gaussian squashed by tanh."""

    def __init__(self, obs_size: int, action_size: int, settings: NetworkSettings) -> None:
        super().__init__()
        self.action_size = action_size
        self.body = mlp(obs_size, 2 * action_size, settings)
        # The forward pass calls the layers' functions on these (live) parameters: SAC runs
        # it four times per update, and nn.Module.__call__ costs more than a 64-unit layer.
        self._linears = [(m.weight, m.bias) for m in self.body if isinstance(m, nn.Linear)]
        self._activation = _ACTIVATION_FUNCTIONS[settings.activation]

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        out = obs
        for index, (weight, bias) in enumerate(self._linears):
            if index:
                out = self._activation(out)
            out = nn.functional.linear(out, weight, bias)
        return out[..., : self.action_size], out[..., self.action_size :]

    def numpy_body(self) -> NumpyMLP:
        """The body as numpy views of the live parameters, outputs ``[mean | log_std]``."""
        relu = self._activation is torch.relu
        layers = [(w.detach().numpy().T, b.detach().numpy()) for w, b in self._linears]
        return NumpyMLP(layers, "relu" if relu else "tanh", 2 * self.action_size)


def numpy_sequential(body: nn.Sequential, activation: str) -> NumpyMLP:
    """An ``mlp`` as numpy views of its live parameters (see ``NumpyMLP``)."""
    linears = [m for m in body if isinstance(m, nn.Linear)]
    layers = [(m.weight.detach().numpy().T, m.bias.detach().numpy()) for m in linears]
    return NumpyMLP(layers, activation, linears[-1].out_features)


class EnsembleLinear(nn.Module):
    """``members`` independent linear layers applied as one batched matmul."""

    def __init__(self, members: int, in_size: int, out_size: int, gains: tuple[float, ...]) -> None:
        super().__init__()
        weight = torch.empty(members, in_size, out_size)
        for member in range(members):
            nn.init.orthogonal_(weight[member].T, gains[member % len(gains)])
        self.weight = nn.Parameter(weight)
        self.bias = nn.Parameter(torch.zeros(members, 1, out_size))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.baddbmm(self.bias, x, self.weight)


class EnsembleMLP(nn.Module):
    """``members`` MLPs of one shape, evaluated together: ``[B, in]`` -> ``[members, B, out]``.

    Twin critics and PPO's separate policy and value networks are two members each; one
    batched matmul per layer costs about 0.6x of two separate small networks here.
    """

    def __init__(
        self,
        members: int,
        in_size: int,
        out_size: int,
        settings: NetworkSettings,
        out_gains: tuple[float, ...] | None = None,
    ) -> None:
        super().__init__()
        self.members = members
        layers: list[nn.Module] = []
        size = in_size
        for _ in range(settings.num_layers):
            layers += [EnsembleLinear(members, size, settings.hidden_units, (math.sqrt(2.0),))]
            layers += [_ACTIVATIONS[settings.activation]()]
            size = settings.hidden_units
        layers.append(EnsembleLinear(members, size, out_size, out_gains or (1.0,)))
        self.layers = nn.Sequential(*layers)
        # Live parameters of the layers, for a forward pass without nn.Module.__call__.
        self._linears = [(m.weight, m.bias) for m in layers if isinstance(m, EnsembleLinear)]
        self._activation = _ACTIVATION_FUNCTIONS[settings.activation]

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        out = x.unsqueeze(0).expand(self.members, -1, -1)
        for index, (weight, bias) in enumerate(self._linears):
            if index:
                out = self._activation(out)
            out = torch.baddbmm(bias, out, weight)
        return out


class TwinCritic(EnsembleMLP):
    """Two Q networks (Fujimoto 2018's clipped double Q): ``[B, in]`` -> ``[2, B, out]``.

    For continuous SAC ``in`` is obs+action and ``out`` is 1; for discrete SAC ``in`` is obs and
    ``out`` is the number of actions.
    """

    def __init__(self, in_size: int, out_size: int, settings: NetworkSettings) -> None:
        super().__init__(2, in_size, out_size, settings)


class ActorCritic(EnsembleMLP):
    """PPO's policy (member 0) and value (member 1) networks, not sharing weights.

    The policy outputs logits (discrete) or a Gaussian mean with a state-independent log-std;
    the value network outputs one value per reward signal. Outputs are padded to one width.
    """

    def __init__(
        self,
        obs_size: int,
        action_size: int,
        discrete: bool,
        value_heads: int,
        settings: NetworkSettings,
    ) -> None:
        super().__init__(
            2, obs_size, max(action_size, value_heads), settings, out_gains=(0.01, 1.0)
        )
        self.action_size = action_size
        self.value_heads = value_heads
        self.log_std = nn.Parameter(torch.zeros(action_size), requires_grad=not discrete)

    def split(self, out: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return out[0, :, : self.action_size], out[1, :, : self.value_heads]

    def numpy_policy(self) -> NumpyMLP:
        """The policy member as numpy views of the live parameters (see ``NumpyMLP``)."""
        linears = [layer for layer in self.layers if isinstance(layer, EnsembleLinear)]
        activation = "relu" if isinstance(self.layers[1], nn.ReLU) else "tanh"
        return NumpyMLP(
            [
                (layer.weight.detach()[0].numpy(), layer.bias.detach()[0].numpy())
                for layer in linears
            ],
            activation,
            self.action_size,
        )


class NumpyMLP:
    """Inference of a small MLP in numpy, on views that share memory with torch parameters.

    Optimizer steps and ``load_state_dict`` write the parameters in place, so the views stay
    current with no copying. At the batch sizes of acting (1-64 rows) this costs a tenth of a
    torch forward pass on these CPUs (NOTES-mujoco-torch.md).
    """

    def __init__(
        self, layers: list[tuple[np.ndarray, np.ndarray]], activation: str, out_size: int
    ) -> None:
        self.layers = layers
        self.relu = activation == "relu"
        self.out_size = out_size

    def copy(self) -> NumpyMLP:
        """The same policy on copies of the weights, which later optimizer steps leave alone."""
        layers = [(weight.copy(), bias.copy()) for weight, bias in self.layers]
        return NumpyMLP(layers, "relu" if self.relu else "tanh", self.out_size)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        last = len(self.layers) - 1
        for index, (weight, bias) in enumerate(self.layers):
            x = x @ weight
            x += bias
            if index < last:
                x = np.maximum(x, 0.0, out=x) if self.relu else np.tanh(x, out=x)
        return x[:, : self.out_size]


class PolyakAverager:
    """``target <- (1 - tau) target + tau source`` over all parameters in one foreach call."""

    def __init__(self, target: nn.Module, source: nn.Module) -> None:
        self.target = list(target.parameters())
        self.source = list(source.parameters())

    def __call__(self, tau: float) -> None:
        with torch.no_grad():
            torch._foreach_lerp_(self.target, self.source, tau)
