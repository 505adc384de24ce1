"""Stand-ins for node types whose runtime lives elsewhere (learning nodes run only inside
training or evaluation, which attach their brains). A tree with them compiles, so
``validate`` and ``show`` work; ticking one raises a clear :class:`TickError`."""

from __future__ import annotations

from mdrlbt.bt.errors import TickError
from mdrlbt.bt.node import ActionNode, ControlNode
from mdrlbt.bt.status import Status


def _needs_scenario(label: str) -> TickError:
    return TickError(
        f"{label} is a learning node and needs a scenario to run: "
        "tick it through 'mdrlbt train' or 'mdrlbt eval', which attach its brain"
    )


class UnavailableLearningAction(ActionNode):
    __slots__ = ()

    def execute_tick(self) -> Status:
        raise _needs_scenario(self.label)


class UnavailableLearningComposite(ControlNode):
    __slots__ = ()

    def execute_tick(self) -> Status:
        raise _needs_scenario(self.label)
