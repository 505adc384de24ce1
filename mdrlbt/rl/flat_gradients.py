"""Gradients of a parameter list kept in one flat buffer: zeroing and norm clipping in one op.

``torch.nn.utils.clip_grad_norm_`` and ``Optimizer.zero_grad`` walk the parameter list each
minibatch (~250 us together for PPO's two small MLPs here, a tenth of a minibatch step). With
every ``param.grad`` a view into one contiguous tensor, ``backward`` accumulates into the views
in place (autograd adds into an existing ``.grad`` outside grad mode), and both become one
tensor op. Optimizers and their state dicts are unchanged: they still see one gradient per
parameter.
"""

from __future__ import annotations

import torch
from torch import nn


class FlatGradients:
    """``param.grad`` of every trainable parameter as a view of one zero-initialized buffer."""

    def __init__(self, parameters: list[nn.Parameter]) -> None:
        self.parameters = [p for p in parameters if p.requires_grad]
        self.buffer = torch.zeros(sum(p.numel() for p in self.parameters))
        offset = 0
        for parameter in self.parameters:
            size = parameter.numel()
            parameter.grad = self.buffer[offset : offset + size].view_as(parameter)
            offset += size

    def zero(self) -> None:
        self.buffer.zero_()

    def clip_norm(self, max_norm: float) -> torch.Tensor:
        """Scale all gradients so their joint L2 norm is at most ``max_norm`` (as
        ``clip_grad_norm_``: coefficient ``max_norm / (norm + 1e-6)`` capped at 1)."""
        norm = torch.linalg.vector_norm(self.buffer)
        self.buffer.mul_(torch.clamp(max_norm / (norm + 1e-6), max=1.0))
        return norm

    def intact(self) -> bool:
        """Whether every ``param.grad`` still views the buffer (nothing replaced or cleared)."""
        return all(
            p.grad is not None and p.grad.data_ptr() == self.buffer[o:].data_ptr()
            for p, o in zip(self.parameters, self._offsets(), strict=True)
        )

    def _offsets(self) -> list[int]:
        offsets, offset = [], 0
        for parameter in self.parameters:
            offsets.append(offset)
            offset += parameter.numel()
        return offsets
