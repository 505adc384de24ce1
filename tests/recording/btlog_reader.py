"""A reader of BehaviorTree.CPP's FileLogger2 files, written from its format as
``bt_file_logger_v2.cpp`` and its header define it (not from mdrlbt's writer):

    "BTCPP4-FileLogger2", then the protocol as one byte (``uint8_t protocol = 1``);
    int32 size N of the XML (flatbuffers::WriteScalar: little endian), then N bytes of XML;
    int64 first timestamp in microseconds since the epoch (little endian);
    9 bytes per transition: memcpy of the low 6 bytes of uint64 timestamp_usec, of
    uint16 node_uid and of uint8 status (x86: little endian).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Trace:
    header: bytes
    protocol: int
    xml: str
    first_timestamp_us: int
    transitions: list[tuple[int, int, int]]
    """(timestamp in µs after the first, uid, status)."""


def read_btlog(data: bytes) -> Trace:
    header = data[:18]
    protocol = data[18]
    size = int.from_bytes(data[19:23], "little", signed=True)
    xml = data[23 : 23 + size].decode("utf-8")
    at = 23 + size
    first = int.from_bytes(data[at : at + 8], "little", signed=True)
    body = data[at + 8 :]
    assert len(body) % 9 == 0, f"{len(body)} bytes of transitions is not a multiple of 9"
    transitions = [
        (
            int.from_bytes(body[k : k + 6], "little"),
            int.from_bytes(body[k + 6 : k + 8], "little"),
            body[k + 8],
        )
        for k in range(0, len(body), 9)
    ]
    return Trace(header, protocol, xml, first, transitions)
