"""LoopInt, LoopBool, LoopDouble and LoopString: tick the child once per element of a queue
(BehaviorTree.CPP v4 ``decorators/loop_node.h``).

``queue`` is either literal text, ``1;2;3`` (parsed once when the tree is built; every new
run starts from a fresh copy), or a ``{key}`` entry holding a ``collections.deque`` or a
list, popped in place as in BT.CPP (an entry holding ``;``-separated text is parsed into a
deque and stored back, so the pops persist). Each element is written to ``value`` before
the child is ticked. The node returns RUNNING while elements remain (and after the last
one), FAILURE as soon as the child fails, and ``if_empty`` (SUCCESS) when it finds the
queue empty.
"""

from __future__ import annotations

from collections import deque
from typing import Any

from mdrlbt.bt.errors import TickError
from mdrlbt.bt.node import DecoratorNode
from mdrlbt.bt.ports import Constant, ConversionError, EntryInput, EntryOutput, convert_text
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SKIPPED, SUCCESS, Status


def parse_queue(text: str, element_type: type) -> deque[Any]:
    """``"1;2;3"`` as a deque of ``element_type`` (BT.CPP's ``convertFromString<SharedQueue>``)."""
    if text == "":
        return deque()
    return deque(convert_text(part, element_type) for part in text.split(";"))


class LoopNode(DecoratorNode):
    """See the module docstring; subclasses fix ``element_type``."""

    __slots__ = ("_static", "_current", "_queue", "_if_empty", "_value", "_child_running")
    element_type: type = str

    def setup(self) -> None:
        self._queue = self.ports["queue"]
        self._if_empty = self.ports["if_empty"]
        self._value = self.ports["value"]
        self._static: deque[Any] | None = None
        queue = self._queue
        if isinstance(queue, Constant):
            value = queue.value
            self._static = parse_queue(str(value), self.element_type)
        self._current: deque[Any] | None = None
        self._child_running = False

    def _shared_queue(self) -> deque[Any] | None:
        handle = self._queue
        entry = handle.entry if isinstance(handle, (EntryInput, EntryOutput)) else None
        if entry is None:
            return self._current
        value = entry.value
        if isinstance(value, str):
            try:
                value = parse_queue(value, self.element_type)
            except ConversionError as error:
                raise TickError(f"{self.label}: port 'queue' {error}") from None
            entry.value = value
        elif isinstance(value, list):
            value = deque(value)
            entry.value = value
        return value if isinstance(value, deque) else None

    def execute_tick(self) -> Status:
        popped = False
        if self.status is IDLE:
            self._child_running = False
            if self._static is not None:
                self._current = deque(self._static)
        if not self._child_running:
            queue = self._current if self._static is not None else self._shared_queue()
            if queue:
                self._value.set(queue.popleft())  # type: ignore[union-attr]
                popped = True
        if not popped and not self._child_running:
            result: Status = self._if_empty.get()
            if result is not SKIPPED:
                self.status = result
            return result
        if self.status is IDLE:
            self.status = RUNNING
        status = self.child.execute_tick()
        self._child_running = status is RUNNING
        if status is SUCCESS or status is FAILURE:
            self.reset_child()
        if status is FAILURE:
            self.status = FAILURE
            return FAILURE
        self.status = RUNNING
        return RUNNING

    def halt(self) -> None:
        self._child_running = False
        DecoratorNode.halt(self)


def _loop(name: str, element_type: type) -> type[LoopNode]:
    return type(name, (LoopNode,), {"__slots__": (), "element_type": element_type})


LoopInt = _loop("LoopInt", int)
LoopBool = _loop("LoopBool", bool)
LoopDouble = _loop("LoopDouble", float)
LoopString = _loop("LoopString", str)
