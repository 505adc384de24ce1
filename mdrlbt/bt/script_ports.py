"""Script ports: a port whose text is a script (``code``, ``if``, ``_skipIf`` ...).

The compiler parses a literal script once and stores the :class:`Script` as a constant. A
script port given as ``{key}`` reads the script text from the blackboard and is parsed when
the text changes (BT.CPP does the same with ``getInput<std::string>``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from mdrlbt.bt.errors import TickError
from mdrlbt.bt.ports import Constant, PortHandle
from mdrlbt.bt.script import Script, ScriptSyntaxError, parse_script, truthy

if TYPE_CHECKING:
    from mdrlbt.bt.blackboard import Blackboard
    from mdrlbt.bt.node import TreeNode


class ScriptCode(str):
    """Port type marker: the port's text is a script."""

    __slots__ = ()


class BoundScript:
    """A script ready to run against one blackboard: ``run()`` and ``holds()``."""

    __slots__ = ("run", "owner")

    def __init__(self, run: Callable[[], Any], owner: str) -> None:
        self.run = run
        self.owner = owner

    def holds(self) -> bool:
        try:
            return truthy(self.run())
        except TickError as error:
            raise TickError(f"{self.owner}: {error}") from None

    def __call__(self) -> Any:
        try:
            return self.run()
        except TickError as error:
            raise TickError(f"{self.owner}: {error}") from None


class _ScriptFromBlackboard:
    __slots__ = ("handle", "blackboard", "text", "bound")

    def __init__(self, handle: PortHandle, blackboard: Blackboard) -> None:
        self.handle = handle
        self.blackboard = blackboard
        self.text: str | None = None
        self.bound: Callable[[], Any] | None = None

    def __call__(self) -> Any:
        text = str(self.handle.get())
        if text != self.text or self.bound is None:
            try:
                self.bound = parse_script(text).bind(self.blackboard)
            except ScriptSyntaxError as error:
                raise TickError(f"script {text!r}: {error}") from None
            self.text = text
        return self.bound()


def bind_handle(handle: PortHandle, blackboard: Blackboard, owner: str) -> BoundScript:
    if isinstance(handle, Constant) and isinstance(handle.value, Script):
        return BoundScript(handle.value.bind(blackboard), owner)
    return BoundScript(_ScriptFromBlackboard(handle, blackboard), owner)


def bind_script(node: TreeNode, port: str) -> BoundScript:
    """The script of ``node``'s ``port``, bound to the node's blackboard."""
    return bind_handle(node.ports[port], node.blackboard, f"{node.label} {port}")
