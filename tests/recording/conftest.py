"""Recordings of logic-only trees, made the way ``mdrlbt tick --record`` makes them."""

from __future__ import annotations

from pathlib import Path

import pytest

from mdrlbt.bt.blackboard import Blackboard
from mdrlbt.cli.tick import run_ticks
from mdrlbt.compiler import compile_tree
from mdrlbt.recording.format import Recording, read_recording
from mdrlbt.testing import xml_document


def tick_and_record(xml: str, ticks: int, folder: Path, period_ms: float = 100.0) -> Recording:
    doc = xml_document(xml)
    out = folder / "ticks.mdrlrec"
    run_ticks(doc, compile_tree(doc), Blackboard(), ticks, period_ms, out)
    return read_recording(out)


@pytest.fixture
def record_ticks(tmp_path: Path):  # noqa: ANN201
    def record(xml: str, ticks: int) -> Recording:
        return tick_and_record(xml, ticks, tmp_path)

    return record
