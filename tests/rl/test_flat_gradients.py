"""Flat gradient buffer: same clipping as torch's clip_grad_norm_, views survive backward."""

import pytest
import torch
from torch import nn

from mdrlbt.rl.flat_gradients import FlatGradients


def _net() -> nn.Sequential:
    torch.manual_seed(0)
    return nn.Sequential(nn.Linear(3, 5), nn.ReLU(), nn.Linear(5, 2))


def _loss(net: nn.Module, scale: float) -> torch.Tensor:
    x = torch.linspace(-1.0, 1.0, 12).reshape(4, 3)
    return scale * net(x).pow(2).sum()


@pytest.mark.parametrize("scale", [1e-3, 1.0, 100.0])
def test_clip_norm_matches_clip_grad_norm(scale: float) -> None:
    reference, flat = _net(), _net()
    _loss(reference, scale).backward()
    expected_norm = nn.utils.clip_grad_norm_(list(reference.parameters()), 0.5)
    gradients = FlatGradients(list(flat.parameters()))
    _loss(flat, scale).backward()
    norm = gradients.clip_norm(0.5)
    torch.testing.assert_close(norm, expected_norm)
    for ours, theirs in zip(flat.parameters(), reference.parameters(), strict=True):
        torch.testing.assert_close(ours.grad, theirs.grad)


def test_backward_accumulates_into_the_buffer_and_zero_clears_it() -> None:
    net = _net()
    gradients = FlatGradients(list(net.parameters()))
    for _ in range(2):
        gradients.zero()
        _loss(net, 1.0).backward()
        assert gradients.intact()
    assert float(gradients.buffer.abs().sum()) > 0.0
    gradients.zero()
    assert float(gradients.buffer.abs().sum()) == 0.0


def test_frozen_parameters_get_no_gradient_view() -> None:
    net = _net()
    net[0].bias.requires_grad_(False)
    gradients = FlatGradients(list(net.parameters()))
    assert net[0].bias.grad is None
    assert gradients.buffer.numel() == 3 * 5 + 5 * 2 + 2
