"""Node status, with BehaviorTree.CPP's five values and their numbering (``basic_types.h``).

``SKIPPED`` is returned to a parent by a node whose ``_skipIf``/``_while`` precondition
asked it to be skipped; the node itself stays ``IDLE`` (``TreeNode::executeTick``).
"""

from __future__ import annotations

from enum import IntEnum


class Status(IntEnum):
    IDLE = 0
    RUNNING = 1
    SUCCESS = 2
    FAILURE = 3
    SKIPPED = 4

    def __str__(self) -> str:
        return self.name

    @property
    def completed(self) -> bool:
        """SUCCESS or FAILURE (BT.CPP's ``isStatusCompleted``)."""
        return self is Status.SUCCESS or self is Status.FAILURE

    @property
    def active(self) -> bool:
        """Neither IDLE nor SKIPPED (BT.CPP's ``isStatusActive``)."""
        return self is not Status.IDLE and self is not Status.SKIPPED


IDLE = Status.IDLE
RUNNING = Status.RUNNING
SUCCESS = Status.SUCCESS
FAILURE = Status.FAILURE
SKIPPED = Status.SKIPPED
