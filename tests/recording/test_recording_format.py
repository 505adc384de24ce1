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
from mdrlbt.recording import format as format_module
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


def _rewritten(source: Path, path: Path, member: str, data: bytes) -> Path:
    """A copy of the recording ``source`` with ``member`` replaced by ``data``."""
    with zipfile.ZipFile(source) as old, zipfile.ZipFile(path, "w") as new:
        for info in old.infolist():
            new.writestr(info, data if info.filename == member else old.read(info))
    return path


def test_an_array_claiming_more_than_it_holds_is_refused_unread(tmp_path: Path) -> None:
    tick_and_record(COUNTER, 4, tmp_path)
    header = b"{'descr': '<f8', 'fortran_order': False, 'shape': (100000000000,), }"
    lying = b"\x93NUMPY\x01\x00" + len(header + b"\n").to_bytes(2, "little") + header + b"\n"
    path = _rewritten(tmp_path / "ticks.mdrlrec", tmp_path / "x.mdrlrec", "e0/times.npy", lying)
    with pytest.raises(RecordingError) as caught:
        read_recording(path)
    assert str(caught.value) == (
        f"{path}: a damaged recording (e0/times claims (100000000000,) of float64, more than "
        f"its {len(lying)} bytes)"
    )


def test_a_recording_that_unpacks_to_more_than_the_bound_is_refused_unread(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(format_module, "MAX_UNPACKED_BYTES", 1000)
    path = tmp_path / "bomb.mdrlrec"
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("header.json", b" " * 1001)  # deflates to a few bytes
    with pytest.raises(RecordingError) as caught:
        read_recording(path)
    assert str(caught.value) == (
        f"{path}: not read: it unpacks to 1,001 bytes, and a recording is at most 1,000"
    )
