"""Pre- and post-conditions: the ``_skipIf``-style scripts any node may carry (BT.CPP v4
``TreeNode::executeTick``, ``checkPreConditions``, ``checkPostConditions``, ``haltNode``).

Preconditions are checked in BT.CPP's order while the node is IDLE: ``_failureIf`` (true:
FAILURE), ``_successIf`` (true: SUCCESS), ``_skipIf`` (true: SKIPPED), ``_while`` (false:
SKIPPED); while the node is RUNNING only ``_while`` is checked, and false halts the node and
returns SKIPPED. When the node completes, ``_onSuccess`` or ``_onFailure`` runs, then
``_post``; ``_onHalted`` runs after the node is halted.

Only nodes that carry such scripts pay for them: the compiler instantiates them from a
subclass made by :func:`with_conditions`, which overrides ``execute_tick`` and ``halt``.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

from mdrlbt.bt.script_ports import BoundScript
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status

if TYPE_CHECKING:
    from mdrlbt.bt.node import TreeNode

PRECONDITIONS = ("_failureIf", "_successIf", "_skipIf", "_while")
POSTCONDITIONS = ("_onHalted", "_onFailure", "_onSuccess", "_post")
CONDITION_ATTRIBUTES = PRECONDITIONS + POSTCONDITIONS


class ConditionScripts:
    """The bound scripts of one node, each None when absent."""

    __slots__ = (
        "failure_if",
        "success_if",
        "skip_if",
        "while_true",
        "on_halted",
        "on_failure",
        "on_success",
        "post",
    )

    def __init__(self, scripts: dict[str, BoundScript]) -> None:
        for attribute, slot in zip(CONDITION_ATTRIBUTES, self.__slots__, strict=True):
            setattr(self, slot, scripts.get(attribute))


class _ConditionsMixin:
    __slots__ = ()
    conditions: ConditionScripts

    def execute_tick(self: TreeNode) -> Status:  # type: ignore[misc]
        scripts = self.conditions  # type: ignore[attr-defined]
        result: Status | None = None
        if self.status is IDLE:
            if scripts.failure_if is not None and scripts.failure_if.holds():
                result = FAILURE
            elif scripts.success_if is not None and scripts.success_if.holds():
                result = SUCCESS
            elif (scripts.skip_if is not None and scripts.skip_if.holds()) or (
                scripts.while_true is not None and not scripts.while_true.holds()
            ):
                result = SKIPPED
        elif (
            self.status is RUNNING
            and scripts.while_true is not None
            and not scripts.while_true.holds()
        ):
            self.halt()
            self.status = IDLE
            return SKIPPED
        if result is None:
            result = super().execute_tick()  # type: ignore[misc]
        if result is SUCCESS:
            if scripts.on_success is not None:
                scripts.on_success()
        elif result is FAILURE and scripts.on_failure is not None:
            scripts.on_failure()
        if scripts.post is not None and (result is SUCCESS or result is FAILURE):
            scripts.post()
        if result is not SKIPPED:
            self.status = result
        return result

    def halt(self: TreeNode) -> None:  # type: ignore[misc]
        super().halt()  # type: ignore[misc]
        on_halted = self.conditions.on_halted  # type: ignore[attr-defined]
        if on_halted is not None:
            on_halted()


@cache
def with_conditions(node_class: type) -> type:
    """``node_class`` extended with pre/post-condition handling (one subclass per class)."""
    return type(
        node_class.__name__,
        (_ConditionsMixin, node_class),
        {"__slots__": ("conditions",), "__module__": node_class.__module__},
    )
