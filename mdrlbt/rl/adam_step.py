"""One step of a fused ``torch.optim.Adam`` without the optimizer's per-call Python wrapper.

``Optimizer.step`` costs ~350 us per call for PPO's two small MLPs on these CPUs, of which the
fused kernel is ~50 us; the rest is profiling hooks, dynamo guards and regrouping of tensors by
device, all redone at every minibatch. ``fused_adam_step`` calls the same kernel with the
optimizer's own state (so results and ``state_dict`` are those of ``optimizer.step()``) and
falls back to ``optimizer.step()`` whenever the fast path does not apply: the first step (state
not yet created) or options the kernel call below does not pass (amsgrad, weight decay,
maximize, AdamW, non-fused, gradient scaling).
"""

from __future__ import annotations

import torch


def _fast_path_applies(optimizer: torch.optim.Optimizer) -> bool:
    # ``_fused_adam_`` is private: a torch without it takes the public path.
    if type(optimizer) is not torch.optim.Adam or not hasattr(torch, "_fused_adam_"):
        return False
    for group in optimizer.param_groups:
        if not group["fused"] or group["amsgrad"] or group["maximize"]:
            return False
        if group["weight_decay"] != 0.0 or group.get("decoupled_weight_decay", False):
            return False
        if isinstance(group["lr"], torch.Tensor):
            return False
    return True


def fused_adam_step(optimizer: torch.optim.Optimizer) -> None:
    """What ``optimizer.step()`` does for a fused Adam, in one kernel call per group."""
    if not _fast_path_applies(optimizer):
        optimizer.step()
        return
    for group in optimizer.param_groups:
        params = [p for p in group["params"] if p.grad is not None]
        states = [optimizer.state.get(p) for p in params]
        if not params or any(not state for state in states):
            optimizer.step()
            return
    for group in optimizer.param_groups:
        params = [p for p in group["params"] if p.grad is not None]
        states = [optimizer.state[p] for p in params]
        steps = [state["step"] for state in states]
        beta1, beta2 = group["betas"]
        torch._foreach_add_(steps, 1)
        torch._fused_adam_(
            params,
            [p.grad for p in params],
            [state["exp_avg"] for state in states],
            [state["exp_avg_sq"] for state in states],
            [],
            steps,
            amsgrad=False,
            lr=group["lr"],
            beta1=beta1,
            beta2=beta2,
            weight_decay=0.0,
            eps=group["eps"],
            maximize=False,
        )
