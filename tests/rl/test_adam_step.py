"""fused_adam_step moves parameters and optimizer state exactly as Adam.step does."""

import pytest
import torch
from torch import nn

from mdrlbt.rl.adam_step import fused_adam_step


def _run(step, **options: object) -> tuple[list[torch.Tensor], torch.Tensor]:
    torch.manual_seed(0)
    net = nn.Linear(3, 2)
    optimizer = torch.optim.Adam(net.parameters(), lr=1e-2, eps=1e-5, **options)
    for index in range(5):
        optimizer.zero_grad()
        net(torch.full((4, 3), float(index))).pow(2).sum().backward()
        step(optimizer)
    state = optimizer.state[net.weight]
    return [p.detach().clone() for p in net.parameters()], state["exp_avg_sq"].clone()


@pytest.mark.parametrize(
    "options", [{"fused": True}, {"fused": True, "weight_decay": 0.1}, {"foreach": True}]
)
def test_same_parameters_and_state_as_optimizer_step(options: dict[str, object]) -> None:
    ours, our_state = _run(fused_adam_step, **options)
    theirs, their_state = _run(torch.optim.Adam.step, **options)
    for a, b in zip(ours, theirs, strict=True):
        assert torch.equal(a, b)
    assert torch.equal(our_state, their_state)
