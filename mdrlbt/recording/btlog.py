"""A recorded episode as a BehaviorTree.CPP ``FileLogger2`` trace (``.btlog``), which Groot2
replays.

The layout is the one ``src/loggers/bt_file_logger_v2.cpp`` writes (all numbers little
endian, as ``flatbuffers::WriteScalar`` and ``memcpy`` on x86 write them):

- ``BTCPP4-FileLogger2`` and the protocol byte 1;
- the tree's XML (``WriteTreeToXML`` with ``_uid`` attributes), its length first as int32;
- the first timestamp, int64 microseconds since the epoch;
- one 9-byte transition per status change: the 6 low bytes of its timestamp (microseconds
  after the first), the node's uid (2 bytes), its status (1 byte).

Timestamps are simulated time: a change made in the decision at ``t`` seconds is stamped
``t * 10**6`` plus its place among that decision's changes (a microsecond apart, so they
stay in order; a decision lasts thousands of them). The first timestamp is when the episode
was recorded.
"""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from mdrlbt.recording.format import EpisodeRecord, Recording

MAGIC = b"BTCPP4-FileLogger2"
PROTOCOL = 1
TRANSITION = np.dtype([("time", "<u2", (3,)), ("uid", "<u2"), ("status", "u1")])
"""9 bytes: the 48-bit timestamp as three little-endian 16-bit words, uid, status."""


def transition_times(episode: EpisodeRecord) -> np.ndarray:
    """Each status change's timestamp, microseconds after the episode's start."""
    decisions = episode.tr_decision.astype(np.int64)
    start_us = np.round(episode.times.astype(np.float64) * 1e6).astype(np.int64)
    if decisions.size == 0:
        return decisions
    first_of_run = np.r_[True, decisions[1:] != decisions[:-1]]
    run_start = np.maximum.accumulate(np.where(first_of_run, np.arange(decisions.size), 0))
    return start_us[decisions] + (np.arange(decisions.size) - run_start)


def btlog_bytes(recording: Recording, episode: EpisodeRecord) -> bytes:
    xml = recording.xml.encode("utf-8")
    times = transition_times(episode).astype(np.uint64)
    rows = np.zeros(times.shape[0], dtype=TRANSITION)
    for word in range(3):
        rows["time"][:, word] = (times >> np.uint64(16 * word)) & np.uint64(0xFFFF)
    rows["uid"] = episode.tr_uid
    rows["status"] = episode.tr_status
    head = MAGIC + bytes([PROTOCOL]) + struct.pack("<i", len(xml)) + xml
    return head + struct.pack("<q", recording.created_us) + rows.tobytes()


def write_btlog(recording: Recording, episode: EpisodeRecord, out: Path) -> None:
    """Write ``episode`` as a ``.btlog`` file (Groot2 opens only that suffix)."""
    out.write_bytes(btlog_bytes(recording, episode))
