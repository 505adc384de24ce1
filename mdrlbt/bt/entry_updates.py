"""Nodes that react to blackboard writes: WasEntryUpdated, SkipUnlessUpdated and
WaitValueUpdate (BehaviorTree.CPP v4 ``actions/updated_action.cpp``,
``decorators/updated_decorator.cpp``).

Every write to an entry increments its ``version`` (BT.CPP's ``sequence_id``); each node
remembers the version it saw last. ``entry`` names the entry as ``{key}`` or as a plain key.
An entry that was never written (or was unset) counts as not updated.

Deviation: halting SkipUnlessUpdated or WaitValueUpdate halts its RUNNING child (BT.CPP's
``EntryUpdatedDecorator::halt`` forgets to, leaving the child RUNNING).
"""

from __future__ import annotations

from mdrlbt.bt.blackboard import UNSET, Entry
from mdrlbt.bt.gated import GatedDecorator
from mdrlbt.bt.node import ActionNode, DecoratorNode
from mdrlbt.bt.ports import EntryInput, EntryOutput
from mdrlbt.bt.status import FAILURE, RUNNING, SKIPPED, SUCCESS, Status


def _watched_entry(node: ActionNode | DecoratorNode) -> Entry:
    handle = node.ports["entry"]
    if isinstance(handle, (EntryInput, EntryOutput)):
        return handle.entry
    return node.blackboard.entry(str(handle.get()))


class _VersionWatch:
    __slots__ = ("entry", "seen")

    def __init__(self, entry: Entry) -> None:
        self.entry = entry
        self.seen = 0

    def updated(self) -> bool:
        entry = self.entry
        if entry.value is UNSET:
            return False
        previous, self.seen = self.seen, entry.version
        return previous != entry.version


class WasEntryUpdated(ActionNode):
    """SUCCESS if ``entry`` was written since this node last checked, else FAILURE."""

    __slots__ = ("_watch",)

    def setup(self) -> None:
        self._watch = _VersionWatch(_watched_entry(self))

    def tick(self) -> Status:
        return SUCCESS if self._watch.updated() else FAILURE


class EntryUpdatedDecorator(GatedDecorator):
    """Ticks the child if ``entry`` was written since the last check (and keeps ticking a
    RUNNING child); otherwise returns ``if_not_updated``. As BT.CPP's, it does not reset a
    child that completed."""

    __slots__ = ("_watch",)
    if_not_updated = SKIPPED

    def setup(self) -> None:
        GatedDecorator.setup(self)
        self._watch = _VersionWatch(_watched_entry(self))

    def execute_tick(self) -> Status:
        if not self._started and not self._watch.updated():
            status = self.if_not_updated
        else:
            status = self.child.execute_tick()
            self._started = status is RUNNING
        if status is not SKIPPED:
            self.status = status
        return status


class SkipUnlessUpdated(EntryUpdatedDecorator):
    """SKIPPED unless ``entry`` was updated."""

    __slots__ = ()
    if_not_updated = SKIPPED


class WaitValueUpdate(EntryUpdatedDecorator):
    """RUNNING until ``entry`` is updated, then ticks the child."""

    __slots__ = ()
    if_not_updated = RUNNING
