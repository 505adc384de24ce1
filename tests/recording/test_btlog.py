"""The ``.btlog`` writer against BehaviorTree.CPP's FileLogger2 format: read back with a
reader written from BehaviorTree.CPP's source (``btlog_reader``), and compared with the
file BehaviorTree.CPP itself writes (the ``behaviortreepy`` wheel) for the same trees."""

from __future__ import annotations

import time
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest

from mdrlbt.recording.btlog import write_btlog
from mdrlbt.recording.format import Recording

from .btlog_reader import Trace, read_btlog
from .conftest import tick_and_record

TREES = {
    "sequence, fallback and retry": (
        """<root BTCPP_format="4" main_tree_to_execute="main"><BehaviorTree ID="main">
        <Sequence name="s"><AlwaysSuccess/><Fallback><AlwaysFailure/><AlwaysSuccess name="x"/>
        </Fallback><RetryUntilSuccessful num_attempts="2"><AlwaysFailure/>
        </RetryUntilSuccessful></Sequence></BehaviorTree></root>""",
        2,
    ),
    "a counter running over ticks, skipped and reactive": (
        """<root BTCPP_format="4" main_tree_to_execute="main"><BehaviorTree ID="main">
        <Sequence><RunOnce><Script code="n := 0"/></RunOnce>
        <ReactiveSequence><Script code="n := n + 1"/>
        <KeepRunningUntilFailure><ScriptCondition code="n &lt; 4"/></KeepRunningUntilFailure>
        </ReactiveSequence></Sequence></BehaviorTree></root>""",
        6,
    ),
    "subtrees, parallel and if-then-else": (
        """<root BTCPP_format="4" main_tree_to_execute="main"><BehaviorTree ID="main">
        <Sequence><Script code="flag := true"/><SubTree ID="Check" value="{flag}"/>
        <SubTree ID="Check" name="again" value="{flag}"/>
        <Parallel success_count="2" failure_count="2"><Inverter><AlwaysFailure/></Inverter>
        <ForceSuccess><AlwaysFailure/></ForceSuccess><AlwaysFailure/></Parallel>
        </Sequence></BehaviorTree>
        <BehaviorTree ID="Check"><IfThenElse><ScriptCondition code="value"/>
        <AlwaysSuccess name="yes"/><AlwaysFailure name="no"/></IfThenElse></BehaviorTree>
        </root>""",
        3,
    ),
    "memory, switch and fallbacks": (
        """<root BTCPP_format="4" main_tree_to_execute="main"><BehaviorTree ID="main">
        <SequenceWithMemory><Script code="v := 'b'"/>
        <Switch2 variable="{v}" case_1="a" case_2="b"><AlwaysFailure/><AlwaysSuccess/>
        <AlwaysFailure/></Switch2>
        <ReactiveFallback><AlwaysFailure/><Inverter><AlwaysSuccess/></Inverter>
        <AlwaysSuccess/></ReactiveFallback>
        <Repeat num_cycles="3"><AlwaysSuccess/></Repeat>
        <WhileDoElse><ScriptCondition code="v == 'a'"/><AlwaysFailure/><AlwaysSuccess/>
        </WhileDoElse><AlwaysFailure/></SequenceWithMemory></BehaviorTree></root>""",
        3,
    ),
}


def _trace_of(recording: Recording, out: Path) -> Trace:
    write_btlog(recording, recording.episodes[0], out)
    return read_btlog(out.read_bytes())


def _uids(xml: str) -> list[tuple[int, str, str]]:
    """(uid, element, name or SubTree ID) of every node, in document order."""
    root = ElementTree.fromstring(xml)
    return [
        (int(e.get("_uid", "0")), e.tag, e.get("name") or e.get("ID") or "")
        for tree in root.iter("BehaviorTree")
        for e in tree.iter()
        if "_uid" in e.attrib
    ]


@pytest.mark.parametrize("title", list(TREES))
def test_a_trace_reads_back_as_behaviortree_cpp_defines_it(title: str, tmp_path: Path) -> None:
    xml, ticks = TREES[title]
    recording = tick_and_record(xml, ticks, tmp_path)
    episode = recording.episodes[0]
    trace = _trace_of(recording, tmp_path / "ticks.btlog")
    assert trace.header == b"BTCPP4-FileLogger2"
    assert trace.protocol == 1
    assert trace.first_timestamp_us == recording.created_us
    uids = _uids(trace.xml)
    assert sorted(uid for uid, _, _ in uids) == list(range(1, len(recording.nodes) + 1))
    for uid, tag, name in uids:
        node = recording.node(uid)
        assert (tag, name) == (node.kind, node.name if tag != "SubTree" else name)
    assert [(u, s) for _, u, s in trace.transitions] == list(
        zip(episode.tr_uid.tolist(), episode.tr_status.tolist(), strict=True)
    )
    stamps = [t for t, _, _ in trace.transitions]
    assert stamps == sorted(stamps)
    decision_start = {int(d): round(float(episode.times[d]) * 1e6) for d in episode.tr_decision}
    for (stamp, _, _), decision in zip(trace.transitions, episode.tr_decision, strict=True):
        assert 0 <= stamp - decision_start[int(decision)] < 10_000


def _btcpp_trace(xml: str, ticks: int, out: Path) -> Trace:
    """The FileLogger2 file BehaviorTree.CPP writes while ticking ``xml`` ``ticks`` times
    (its writer thread empties its queue every 10 ms: wait until the file stops growing)."""
    behaviortreepy = pytest.importorskip("behaviortreepy", reason="a dev extra")
    factory = behaviortreepy.BehaviorTreeFactory()
    tree = factory.create_tree_from_text(xml)
    logger = behaviortreepy.FileLogger(tree, str(out))
    for _ in range(ticks):
        tree.tick_once()
    size, deadline = -1, time.monotonic() + 10
    while time.monotonic() < deadline:
        time.sleep(0.05)
        logger.flush()
        if out.stat().st_size == size:
            break
        size = out.stat().st_size
    del logger
    return read_btlog(out.read_bytes())


@pytest.mark.parametrize("title", list(TREES))
def test_transitions_are_the_ones_behaviortree_cpp_logs(title: str, tmp_path: Path) -> None:
    xml, ticks = TREES[title]
    theirs = _btcpp_trace(xml, ticks, tmp_path / "btcpp.btlog")
    ours = _trace_of(tick_and_record(xml, ticks, tmp_path), tmp_path / "ours.btlog")
    assert (ours.header, ours.protocol) == (theirs.header, theirs.protocol)
    assert _uids(ours.xml) == _uids(theirs.xml)
    assert [(u, s) for _, u, s in ours.transitions] == [(u, s) for _, u, s in theirs.transitions]
