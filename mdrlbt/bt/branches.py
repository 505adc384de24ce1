"""Controls that choose a branch: IfThenElse, WhileDoElse, Switch2..Switch6 and TryCatch, as
BehaviorTree.CPP v4 ticks them (``src/controls/if_then_else_node.cpp``,
``while_do_else_node.cpp``, ``try_catch_node.cpp``, ``controls/switch_node.h``).

Deviations, both where BT.CPP misbehaves: a condition child of IfThenElse or WhileDoElse that
returns SKIPPED raises a :class:`TickError` naming the node (BT.CPP's IfThenElse throws a
``logic_error``; its WhileDoElse returns IDLE, which its parent rejects, or which makes a
root tick forever).
"""

from __future__ import annotations

import math
import re

from mdrlbt.bt.blackboard import UNSET
from mdrlbt.bt.errors import TickError
from mdrlbt.bt.in_order import InOrderControl, child_returned_idle
from mdrlbt.bt.node import ControlNode
from mdrlbt.bt.ports import EntryInput, PortHandle
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status


def _skipped_condition(node: ControlNode) -> TickError:
    return TickError(
        f"{node.label}: its first child (the condition) returned SKIPPED; "
        "the condition must return SUCCESS, FAILURE or RUNNING"
    )


class IfThenElse(ControlNode):
    """Ticks the first child until it completes; then the second (SUCCESS) or the third
    (FAILURE; with two children it returns FAILURE). The condition is not ticked again while
    the chosen branch is RUNNING."""

    __slots__ = ("_branch",)

    def setup(self) -> None:
        self._branch = 0

    def execute_tick(self) -> Status:
        children = self.children
        self.status = RUNNING
        if self._branch == 0:
            condition = children[0].execute_tick()
            if condition is RUNNING:
                return RUNNING
            if condition is SUCCESS:
                self._branch = 1
            elif condition is FAILURE:
                if len(children) != 3:
                    self.status = FAILURE
                    return FAILURE
                self._branch = 2
            elif condition is SKIPPED:
                raise _skipped_condition(self)
            else:
                raise child_returned_idle(self)
        status = children[self._branch].execute_tick()
        if status is RUNNING:
            return RUNNING
        if status is IDLE:
            raise child_returned_idle(self)
        self.halt_children(0)
        self._branch = 0
        if status is not SKIPPED:
            self.status = status
        return status

    def halt(self) -> None:
        self._branch = 0
        ControlNode.halt(self)


class WhileDoElse(ControlNode):
    """Ticks the condition (first child) on every tick; SUCCESS ticks the second child,
    FAILURE the third (halting the other branch first; with two children FAILURE is
    returned)."""

    __slots__ = ()

    def execute_tick(self) -> Status:
        children = self.children
        self.status = RUNNING
        condition = children[0].execute_tick()
        if condition is RUNNING:
            return RUNNING
        if condition is SUCCESS:
            if len(children) == 3:
                self.halt_child(2)
            status = children[1].execute_tick()
        elif condition is FAILURE:
            if len(children) == 3:
                self.halt_child(1)
                status = children[2].execute_tick()
            else:
                status = FAILURE
        elif condition is SKIPPED:
            raise _skipped_condition(self)
        else:
            raise child_returned_idle(self)
        if status is RUNNING:
            return RUNNING
        if status is IDLE:
            raise child_returned_idle(self)
        self.halt_children(0)
        if status is not SKIPPED:
            self.status = status
        return status


_INT_PREFIX = re.compile(r"-?[0-9]+")
_REAL_PREFIX = re.compile(
    r"[+-]?(inf|infinity|nan|([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)", re.I
)
_FLOAT_EPSILON = 1.1920928955078125e-07


def _as_int(text: str) -> int | None:
    found = _INT_PREFIX.match(text)
    return int(found.group()) if found else None


def _as_real(text: str) -> float | None:
    found = _REAL_PREFIX.match(text)
    return float(found.group()) if found else None


def switch_case_matches(variable: str, case: str) -> bool:
    """BT.CPP's ``CheckStringEquality``: equal as text, as integers or as numbers (within a
    float epsilon), each parsed from the start of the text as ``std::from_chars`` does."""
    if variable == case:
        return True
    left, right = _as_int(variable), _as_int(case)
    if left is not None and right is not None and left == right:
        return True
    left_real, right_real = _as_real(variable), _as_real(case)
    return (
        left_real is not None
        and right_real is not None
        and not math.isnan(left_real - right_real)
        and abs(left_real - right_real) <= _FLOAT_EPSILON
    )


def _text_of(handle: PortHandle) -> str | None:
    """The port's value as text, or None when it reads an entry with no value (BT.CPP's
    ``getInput`` failing)."""
    if isinstance(handle, EntryInput) and handle.entry.value is UNSET:
        return None
    value = handle.get()
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


class Switch(ControlNode):
    """``SwitchN``: ticks the child of the first ``case_i`` equal to ``variable`` (see
    :func:`switch_case_matches`), or the last child (the default) when none matches or
    ``variable`` has no value. A RUNNING child of another case is halted first."""

    __slots__ = ("_variable", "_cases", "_running")

    def setup(self) -> None:
        self._variable = self.ports["variable"]
        self._cases = [self.ports[f"case_{i}"] for i in range(1, len(self.children))]
        self._running = -1

    def execute_tick(self) -> Status:
        match = len(self._cases)
        variable = _text_of(self._variable)
        if variable is not None:
            for index, case in enumerate(self._cases):
                value = _text_of(case)
                if value is not None and switch_case_matches(variable, value):
                    match = index
                    break
        if self._running != -1 and self._running != match:
            self.halt_child(self._running)
        status = self.children[match].execute_tick()
        if status is SKIPPED:
            self._running = -1
            return SKIPPED
        if status is RUNNING:
            self._running = match
        elif status is IDLE:
            raise child_returned_idle(self)
        else:
            self.halt_children(0)
            self._running = -1
        self.status = status
        return status

    def halt(self) -> None:
        self._running = -1
        ControlNode.halt(self)


class TryCatch(InOrderControl):
    """Ticks all children but the last as a Sequence (the try block). If one fails, the try
    block is reset and the last child (the catch block) runs to completion; TryCatch then
    returns FAILURE. With ``catch_on_halt``, halting it during the try block ticks the catch
    block once (halting it if it is still RUNNING)."""

    __slots__ = ("_catch_on_halt", "_in_catch")
    stops_on = FAILURE  # of the try block, which ends in ``finish_pass`` as a Sequence does
    passes_on = SUCCESS

    def setup(self) -> None:
        InOrderControl.setup(self)
        self._catch_on_halt = self.ports["catch_on_halt"]
        self._in_catch = False

    def execute_tick(self) -> Status:
        children = self.children
        if self.status is IDLE:
            self._skipped = 0
            self._in_catch = False
        self.status = RUNNING
        tries = len(children) - 1
        if not self._in_catch:
            while self._index < tries:
                status = children[self._index].execute_tick()
                if status is RUNNING:
                    return RUNNING
                if status is FAILURE:
                    self.halt_children(0)
                    self._index = 0
                    self._in_catch = True
                    break
                if status is SUCCESS:
                    self._index += 1
                elif status is SKIPPED:
                    self._index += 1
                    self._skipped += 1
                else:
                    raise child_returned_idle(self)
            else:
                return self.finish_pass(tries, SUCCESS)
        caught = children[-1].execute_tick()
        if caught is RUNNING:
            return RUNNING
        self.halt_children(0)
        self._index = 0
        self._in_catch = False
        self.status = FAILURE
        return FAILURE

    def halt(self) -> None:
        children = self.children
        if self._catch_on_halt.get() and not self._in_catch and self.status.active:
            for index in range(len(children) - 1):
                self.halt_child(index)
            if children[-1].execute_tick() is RUNNING:
                self.halt_child(len(children) - 1)
        self._in_catch = False
        InOrderControl.halt(self)
