"""What one tree instance did during one episode: every status change and every blackboard
write, by decision, and the tree's node table and XML for the recording's header.

A ``TreeRecorder`` watches its tree (``mdrlbt.bt.status_log``) from ``start`` to ``stop``;
the driver calls ``begin(decision)`` before the ticks of each decision and ``end_decision``
after them. Blackboard entries are compared by their write counter (``Entry.version``)
after each decision, so a value written twice counts once, with the last value.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from mdrlbt.bt.blackboard import UNSET, Entry
from mdrlbt.bt.ports import Constant
from mdrlbt.bt.status_log import StatusLog, uids_in_order, unwatch, watch_statuses
from mdrlbt.recording.format import REWARD_TERMS, Arena, EpisodeRecord, NodeInfo, Recording

if TYPE_CHECKING:
    from mdrlbt.bt.registry import Registry
    from mdrlbt.bt.tree import Tree
    from mdrlbt.dsl.model import TreeDocument


def tree_nodes(tree: Tree, registry: Registry) -> list[NodeInfo]:
    """The node table of ``tree``, by uid (``uids_in_order``)."""
    ordered = uids_in_order(tree)
    uid_of = {id(node): uid for uid, node in enumerate(ordered, start=1)}
    parent_of: dict[int, int] = {}
    for node in ordered:
        for child in node.children:
            parent_of[id(child)] = uid_of[id(node)]
    table = []
    for uid, node in enumerate(ordered, start=1):
        node_type = registry.get(node.kind)
        brain = node.ports.get("brain")
        table.append(
            NodeInfo(
                uid=uid,
                parent=parent_of.get(id(node), 0),
                kind=node.kind,
                name=node.name,
                category=str(node.category),
                learning=bool(node_type is not None and node_type.learning),
                brain=str(brain.get()) if isinstance(brain, Constant) else "",
            )
        )
    return table


def tree_xml(doc: TreeDocument, registry: Registry) -> str:
    from mdrlbt.compiler.tree_nodes_model import declared_models
    from mdrlbt.dsl.xml_writer import write_instance_xml

    # the kinds BehaviorTree.CPP lacks, as every XML file of this tool declares them
    return write_instance_xml(doc, declared_models(doc, registry))


def now_us() -> int:
    return time.time_ns() // 1000


def value_text(value: Any) -> str:
    return "" if value is UNSET else str(value)


class TreeRecorder:
    """One tree instance's status changes and blackboard writes over one episode."""

    def __init__(self, tree: Tree) -> None:
        self.tree = tree
        self.log: StatusLog = watch_statuses(tree)
        nodes = uids_in_order(tree)
        self.boards = list(dict.fromkeys([tree.blackboard, *(n.blackboard for n in nodes)]))
        self.board_labels = self._board_labels(nodes)
        self.seen: dict[int, int] = {}
        self.bb_decision: list[int] = []
        self.bb_key: list[str] = []
        self.bb_value: list[str] = []
        self.decision = 0
        for _, entry in self._entries():
            self.seen[id(entry)] = entry.version

    def _board_labels(self, nodes: list[Any]) -> dict[int, str]:
        """A prefix per blackboard: none for the root, the SubTree's name for its own."""
        labels = {id(self.tree.blackboard): ""}
        for node in nodes:
            if node.kind == "SubTree" and node.children:
                labels.setdefault(id(node.children[0].blackboard), f"{node.name}/")
        return labels

    def _entries(self) -> list[tuple[str, Entry]]:
        found: dict[int, tuple[str, Entry]] = {}
        for board in self.boards:
            prefix = self.board_labels.get(id(board), "")
            for key, entry in board.entries():
                found.setdefault(id(entry), (prefix + key, entry))
        return list(found.values())

    def begin(self, decision: int) -> None:
        self.decision = decision
        self.log.mark = decision

    def end_decision(self) -> None:
        seen = self.seen
        for key, entry in self._entries():
            if seen.get(id(entry), 0) != entry.version:
                seen[id(entry)] = entry.version
                self.bb_decision.append(self.decision)
                self.bb_key.append(key)
                self.bb_value.append(value_text(entry.value))

    def stop(self) -> None:
        unwatch(self.tree)

    def transitions(self) -> dict[str, np.ndarray]:
        log = self.log
        return {
            "tr_decision": np.asarray(log.marks, dtype=np.uint32),
            "tr_uid": np.asarray(log.uids, dtype=np.uint16),
            "tr_status": np.asarray(log.statuses, dtype=np.uint8),
        }

    def blackboard(self, keys: dict[str, int]) -> dict[str, np.ndarray]:
        """The writes, their keys numbered in ``keys`` (new keys are added to it)."""
        numbers = [keys.setdefault(key, len(keys)) for key in self.bb_key]
        return {
            "bb_decision": np.asarray(self.bb_decision, dtype=np.uint32),
            "bb_key": np.asarray(numbers, dtype=np.uint16),
            "bb_value": np.asarray(self.bb_value, dtype=np.str_)
            if self.bb_value
            else np.zeros(0, dtype="<U1"),
        }


def no_world_rows(rows: int) -> dict[str, np.ndarray]:
    """The per-decision arrays of an episode played without a world (``mdrlbt tick``)."""
    return {
        "agent": np.zeros((rows, 3), dtype=np.float32),
        "objects": np.zeros((rows, 0, 2), dtype=np.float32),
        "visible": np.zeros((rows, 0), dtype=bool),
        "scores": np.zeros(rows, dtype=np.float32),
        "events": np.zeros((rows, 0), dtype=np.int16),
        "ray_fraction": np.zeros((rows, 0), dtype=np.float16),
        "ray_tag": np.zeros((rows, 0), dtype=np.int8),
    }


def no_rewards() -> dict[str, np.ndarray]:
    return {
        "rw_decision": np.zeros(0, dtype=np.uint32),
        "rw_uid": np.zeros(0, dtype=np.uint16),
        "rw_terms": np.zeros((0, len(REWARD_TERMS)), dtype=np.float32),
    }


def tick_recording(
    doc: TreeDocument, source: str, recorder: TreeRecorder, times: list[float], outcome: str
) -> Recording:
    """A recording of a logic-only tree ticked ``len(times)`` times (one decision per tick,
    at ``times``; the last row is the end), as one episode without an arena."""
    from mdrlbt.node_kinds import default_registry

    registry = default_registry()
    keys: dict[str, int] = {}
    rows = len(times) + 1
    end = times[-1] if times else 0.0
    episode = EpisodeRecord(
        index=0,
        score=0.0,
        time=end,
        outcome=outcome,
        times=np.asarray([*times, end], dtype=np.float64),
        **no_world_rows(rows),
        **recorder.transitions(),
        **recorder.blackboard(keys),
        **no_rewards(),
    )
    return Recording(
        tree=doc.name or Path(source).stem,
        scenario="",
        source=source,
        seed=0,
        stochastic=False,
        created_us=now_us(),
        nodes=tree_nodes(recorder.tree, registry),
        xml=tree_xml(doc, registry),
        brains=[],
        arena=Arena(walls=[], objects=[], agent_radius=0.0),
        blackboard_keys=list(keys),
        events=[],
        episodes=[episode],
    )
