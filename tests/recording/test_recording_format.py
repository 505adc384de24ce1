"""The recording format: what is written reads back, a file that is not a recording (or is
of a later version) is refused with a message naming it, and the uids of a recording are
the runtime's and BehaviorTree.CPP's."""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from mdrlbt.bt.status_log import uids_in_order
from mdrlbt.compiler import compile_tree
from mdrlbt.dsl.xml_writer import write_instance_xml
from mdrlbt.recording.format import (
    VERSION,
    RecordingError,
    read_recording,
    write_recording,
)
from mdrlbt.testing import xml_document

from .conftest import tick_and_record

COUNTER = """<root BTCPP_format="4" main_tree_to_execute="main"><BehaviorTree ID="main">
<Sequence><RunOnce><Script code="n := 0"/></RunOnce><SubTree ID="Step" n="{n}"/>
</Sequence></BehaviorTree>
<BehaviorTree ID="Step"><ReactiveSequence><Script code="n := n + 1"/>
<KeepRunningUntilFailure><ScriptCondition code="n &lt; 3"/></KeepRunningUntilFailure>
</ReactiveSequence></BehaviorTree></root>"""


def test_a_recording_reads_back_whole(tmp_path: Path) -> None:
    recording = tick_and_record(COUNTER, 4, tmp_path)
    again = tmp_path / "again.mdrlrec"
    write_recording(recording, again)
    copy = read_recording(again)
    assert copy.header() == recording.header()
    for ours, theirs in zip(recording.episodes, copy.episodes, strict=True):
        for name in ("times", "tr_decision", "tr_uid", "tr_status", "bb_key", "bb_value"):
            np.testing.assert_array_equal(getattr(ours, name), getattr(theirs, name))


def test_the_blackboard_writes_are_kept_by_decision(tmp_path: Path) -> None:
    episode = tick_and_record(COUNTER, 4, tmp_path).episodes[0]
    recording = read_recording(tmp_path / "ticks.mdrlrec")
    written = [
        (int(d), recording.blackboard_keys[k], v)
        for d, k, v in zip(episode.bb_decision, episode.bb_key, episode.bb_value, strict=True)
    ]
    assert written == [(0, "n", "1"), (1, "n", "2"), (2, "n", "3"), (3, "n", "4")]


def test_a_node_shows_how_it_finished_in_the_decision_it_was_reset(tmp_path: Path) -> None:
    recording = tick_and_record(COUNTER, 4, tmp_path)
    episode = recording.episodes[0]
    kinds = {n.kind: n.uid for n in recording.nodes}
    running = episode.statuses_at(0, len(recording.nodes))
    assert running[kinds["KeepRunningUntilFailure"]] == 1  # RUNNING, kept over the tick
    ended = episode.statuses_at(2, len(recording.nodes))  # n reaches 3: the condition fails
    assert ended[kinds["Sequence"]] == 3  # FAILURE, though reset to IDLE at the tick's end
    assert ended[kinds["ScriptCondition"]] == 3


def test_the_xml_numbers_nodes_as_the_runtime_does() -> None:
    doc = xml_document(COUNTER)
    tree = compile_tree(doc).instantiate()
    import xml.etree.ElementTree as ElementTree

    root = ElementTree.fromstring(write_instance_xml(doc, {}))
    written = {
        int(e.get("_uid")): e.tag for tree_element in root.iter("BehaviorTree")
        for e in tree_element.iter() if "_uid" in e.attrib
    }  # fmt: skip
    assert [written[uid] for uid in sorted(written)] == [n.kind for n in uids_in_order(tree)]


def _text(path: Path) -> Path:
    path.write_text("hello")
    return path


def _zip(path: Path, header: object) -> Path:
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("header.json", json.dumps(header))
    return path


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (_text, "not a recording (File is not a zip file)"),
        (lambda p: _zip(p, {"format": "other"}), "not a recording (its header names no"),
        (
            lambda p: _zip(p, {"format": "mdrlbt-recording", "version": VERSION + 1}),
            f"recording format version {VERSION + 1} is newer than this mdrlbt reads",
        ),
        (lambda p: _zip(p, {"format": "mdrlbt-recording", "version": 1}), "a damaged recording"),
    ],
    ids=["text", "other zip", "newer", "damaged"],
)
def test_a_file_that_is_no_recording_is_refused(make, message: str, tmp_path: Path) -> None:  # noqa: ANN001
    path = make(tmp_path / "x.mdrlrec")
    with pytest.raises(RecordingError, match="^" + str(path).replace(".", r"\.")) as caught:
        read_recording(path)
    assert message in str(caught.value)


def test_a_missing_file_is_refused(tmp_path: Path) -> None:
    with pytest.raises(RecordingError, match="No such file or directory"):
        read_recording(tmp_path / "none.mdrlrec")
