"""The recording format: recorded episodes of a tree, written as one file and read back.

A recording (``.mdrlrec``) is a zip archive (deflate) of ``header.json`` and numpy ``.npy``
arrays (read with ``allow_pickle=False``: a recording holds no code). The header says what
was recorded: format name and version, the tree (its nodes by uid, and its XML as
BehaviorTree.CPP writes a running tree, ``_uid`` attributes included), the brains, the arena
(walls, objects, the agent and its ray fan), the blackboard keys, and per episode its index,
score, time and outcome. The arrays of episode ``k`` are named ``e{k}/NAME``:

- one row per *decision* (control step) ``d``, and one more for the end of the episode:
  ``time`` (s, when the tree was ticked), ``agent`` (x, y, yaw), ``objects`` (x, y of every
  object), ``visible``, ``score`` (after the step), ``events`` (this step's wall contacts,
  broken rules, completed tasks and picked items, ``EVENTS``), ``ray_fraction`` and
  ``ray_tag`` (each ray's hit distance over its length, 1 for a miss, and the index of the
  tag it hit, -1 for none; empty when the tree observes no rays);
- every status change in the order it happened: ``tr_decision``, ``tr_uid``, ``tr_status``
  (BehaviorTree.CPP's numbers: 0 IDLE, 1 RUNNING, 2 SUCCESS, 3 FAILURE, 4 SKIPPED);
- every blackboard entry written in a decision: ``bb_decision``, ``bb_key`` (index into the
  header's ``blackboard_keys``), ``bb_value`` (its value as text);
- every answer of brain ``B``: ``B/decision``, ``B/uid`` (the asking node), ``B/action``,
  ``B/probs`` (every action's probability; NaN for continuous actions), ``B/value`` (the
  critic's estimate), ``B/mask`` (the children an option node could still choose);
- the reward of every learning action node in every decision it acted in, by term:
  ``rw_decision``, ``rw_uid``, ``rw_terms`` (columns named by the header's
  ``reward_terms``: ``REWARD_TERMS`` when written).

A reader refuses a file of a later version than it knows; a version adds fields only, so
an older file reads with the current code. Version 2 added the ``progress`` reward term.
"""

from __future__ import annotations

import json
import math
import zipfile
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

FORMAT = "mdrlbt-recording"
VERSION = 2
SUFFIX = ".mdrlrec"
STATUS_NAMES = ("IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED")
REWARD_TERMS = (
    "per_step",
    "wall_contact",
    "rule_break",
    "task_completed",
    "item_picked",
    "progress",
    "success",
    "failure",
)
"""The terms of a learning action node's reward (``Learn``'s reward constants)."""


class RecordingError(Exception):
    """A file that is not a recording this version can read; the message says why."""


@dataclass(frozen=True)
class NodeInfo:
    uid: int
    parent: int
    """The parent's uid; 0 for the root."""
    kind: str
    name: str
    category: str
    learning: bool = False
    brain: str = ""


@dataclass(frozen=True)
class BrainInfo:
    name: str
    kind: str
    """``action`` (drives the agent) or ``option`` (chooses children)."""
    algorithm: str
    actions: list[str]
    """The names of the actions (an option brain's are its node's children)."""
    discrete: bool = True


@dataclass(frozen=True)
class ObjectInfo:
    name: str
    radius: float
    colour: list[float]
    """RGB in [0, 1]."""


@dataclass(frozen=True)
class Arena:
    walls: list[list[float]]
    """One ``[centre x, centre y, half x, half y, cos yaw, sin yaw]`` per wall."""
    objects: list[ObjectInfo]
    agent_radius: float
    ray_offsets: list[float] = field(default_factory=list)
    """Each ray's angle from the heading (radians, counterclockwise)."""
    ray_length: float = 0.0
    ray_tags: list[str] = field(default_factory=list)
    decision_seconds: float = 0.0
    time_limit: float = 0.0


@dataclass
class BrainAnswers:
    decision: np.ndarray
    uid: np.ndarray
    action: np.ndarray
    probs: np.ndarray
    value: np.ndarray
    mask: np.ndarray


@dataclass
class EpisodeRecord:
    index: int
    """The episode's number in the evaluation (its placement's seed)."""
    score: float
    time: float
    outcome: str
    """``success`` or ``failure`` (the root returned it), ``completed`` (every task done),
    ``time limit``."""
    times: np.ndarray
    agent: np.ndarray
    objects: np.ndarray
    visible: np.ndarray
    scores: np.ndarray
    events: np.ndarray
    ray_fraction: np.ndarray
    ray_tag: np.ndarray
    tr_decision: np.ndarray
    tr_uid: np.ndarray
    tr_status: np.ndarray
    bb_decision: np.ndarray
    bb_key: np.ndarray
    bb_value: np.ndarray
    rw_decision: np.ndarray
    rw_uid: np.ndarray
    rw_terms: np.ndarray
    answers: dict[str, BrainAnswers] = field(default_factory=dict)

    @property
    def decisions(self) -> int:
        """Control steps played (the rows but the last, which is the episode's end)."""
        return int(self.times.shape[0]) - 1

    def statuses_at(self, decision: int, node_count: int) -> np.ndarray:
        """Every node's status in ``decision`` (index ``uid``; index 0 unused), as the
        viewer colours it: the last status the node took in that decision's ticks other
        than a reset to IDLE (a node that finished and was reset shows how it finished),
        else the status it kept from before."""
        statuses = np.zeros(node_count + 1, dtype=np.uint8)
        start = int(np.searchsorted(self.tr_decision, decision, side="left"))
        upto = int(np.searchsorted(self.tr_decision, decision, side="right"))
        statuses[self.tr_uid[:start]] = self.tr_status[:start]  # later changes overwrite
        uids, changed = self.tr_uid[start:upto], self.tr_status[start:upto]
        ended = np.zeros(node_count + 1, dtype=bool)
        ended[uids] = True
        statuses[ended] = 0
        taken = changed != 0
        statuses[uids[taken]] = changed[taken]
        return statuses


_EPISODE_FIELDS = ("index", "score", "time", "outcome", "answers")
_EPISODE_ARRAYS = tuple(f.name for f in fields(EpisodeRecord) if f.name not in _EPISODE_FIELDS)
_ANSWER_ARRAYS = tuple(f.name for f in fields(BrainAnswers))


@dataclass
class Recording:
    tree: str
    """The tree's name."""
    scenario: str
    source: str
    """The tree file or run directory that was evaluated."""
    seed: int
    stochastic: bool
    created_us: int
    """When it was recorded, microseconds since the epoch (a trace's first timestamp)."""
    nodes: list[NodeInfo]
    xml: str
    brains: list[BrainInfo]
    arena: Arena
    blackboard_keys: list[str]
    events: list[str]
    episodes: list[EpisodeRecord]
    checkpoint: str = ""
    reward_terms: list[str] = field(default_factory=lambda: list(REWARD_TERMS))
    """The columns of every episode's ``rw_terms``."""

    def node(self, uid: int) -> NodeInfo:
        return self.nodes[uid - 1]

    def episode(self, index: int) -> EpisodeRecord:
        """The recorded episode of evaluation episode ``index``."""
        for episode in self.episodes:
            if episode.index == index:
                return episode
        known = ", ".join(str(e.index) for e in self.episodes)
        raise RecordingError(f"episode {index} was not recorded (recorded: {known})")

    def header(self) -> dict[str, Any]:
        episodes = [
            {"index": e.index, "score": e.score, "time": e.time, "outcome": e.outcome}
            for e in self.episodes
        ]
        data = {"format": FORMAT, "version": VERSION}
        for name in (
            "tree", "scenario", "source", "seed", "stochastic", "created_us", "checkpoint",
            "xml", "blackboard_keys", "events",
        ):  # fmt: skip
            data[name] = getattr(self, name)
        data["nodes"] = [asdict(n) for n in self.nodes]
        data["brains"] = [asdict(b) for b in self.brains]
        data["arena"] = asdict(self.arena)
        data["reward_terms"] = list(self.reward_terms)
        data["episodes"] = episodes
        return data


def _write_array(archive: zipfile.ZipFile, name: str, array: np.ndarray) -> None:
    with archive.open(f"{name}.npy", "w", force_zip64=True) as out:
        np.lib.format.write_array(out, np.ascontiguousarray(array), allow_pickle=False)


def write_recording(recording: Recording, path: Path) -> None:
    """Write ``recording`` to ``path`` (replacing it once complete)."""
    partial = path.with_name(path.name + ".partial")
    with zipfile.ZipFile(partial, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("header.json", json.dumps(recording.header()))
        for number, episode in enumerate(recording.episodes):
            for name in _EPISODE_ARRAYS:
                _write_array(archive, f"e{number}/{name}", getattr(episode, name))
            for brain, answers in episode.answers.items():
                for name in _ANSWER_ARRAYS:
                    _write_array(archive, f"e{number}/{brain}/{name}", getattr(answers, name))
    partial.replace(path)


MAX_UNPACKED_BYTES = 2**32
"""The most a recording may unpack to (4 GiB): a small file that inflates to more (a zip
bomb) is refused before anything is read."""


def _read_array(archive: zipfile.ZipFile, name: str) -> np.ndarray:
    info = archive.getinfo(f"{name}.npy")
    with archive.open(info) as source:  # the array's header first: what it would allocate
        major, _ = np.lib.format.read_magic(source)
        read_header = np.lib.format.read_array_header_1_0
        if major > 1:
            read_header = np.lib.format.read_array_header_2_0
        shape, _, dtype = read_header(source)
    if math.prod(shape) * dtype.itemsize > info.file_size:
        raise ValueError(f"{name} claims {shape} of {dtype}, more than its {info.file_size} bytes")
    with archive.open(info) as source:
        return np.lib.format.read_array(source, allow_pickle=False)


def _header(archive: zipfile.ZipFile, path: Path) -> dict[str, Any]:
    try:
        header = json.loads(archive.read("header.json"))
    except KeyError:
        raise RecordingError(f"{path}: not a recording (no header.json)") from None
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        raise RecordingError(f"{path}: not a recording (its header names no {FORMAT!r})")
    version = header.get("version")
    if not isinstance(version, int) or version > VERSION:
        raise RecordingError(
            f"{path}: recording format version {version} is newer than this mdrlbt reads "
            f"({VERSION}); upgrade mdrlbt"
        )
    return header


def read_recording(path: str | Path) -> Recording:
    """The recording at ``path``; ``RecordingError`` for a file that is not one."""
    path = Path(path)
    try:
        archive = zipfile.ZipFile(path)
    except (OSError, zipfile.BadZipFile) as error:
        reason = error.strerror if isinstance(error, OSError) and error.strerror else error
        raise RecordingError(f"{path}: not a recording ({reason})") from None
    with archive:
        unpacked = sum(member.file_size for member in archive.infolist())
        if unpacked > MAX_UNPACKED_BYTES:
            raise RecordingError(
                f"{path}: not read: it unpacks to {unpacked:,} bytes, and a recording is at "
                f"most {MAX_UNPACKED_BYTES:,}"
            )
        header = _header(archive, path)
        try:
            return _recording(archive, header)
        except (KeyError, TypeError, ValueError) as error:
            raise RecordingError(f"{path}: a damaged recording ({error})") from None


def _recording(archive: zipfile.ZipFile, header: dict[str, Any]) -> Recording:
    brains = [BrainInfo(**b) for b in header["brains"]]
    episodes = []
    for number, info in enumerate(header["episodes"]):
        arrays = {name: _read_array(archive, f"e{number}/{name}") for name in _EPISODE_ARRAYS}
        answers = {
            brain.name: BrainAnswers(
                **{n: _read_array(archive, f"e{number}/{brain.name}/{n}") for n in _ANSWER_ARRAYS}
            )
            for brain in brains
            if f"e{number}/{brain.name}/decision.npy" in archive.namelist()
        }
        episodes.append(EpisodeRecord(**info, **arrays, answers=answers))
    arena = dict(header["arena"])
    arena["objects"] = [ObjectInfo(**o) for o in arena["objects"]]
    return Recording(
        tree=header["tree"],
        scenario=header["scenario"],
        source=header["source"],
        seed=header["seed"],
        stochastic=header["stochastic"],
        created_us=header["created_us"],
        nodes=[NodeInfo(**n) for n in header["nodes"]],
        xml=header["xml"],
        brains=brains,
        arena=Arena(**arena),
        blackboard_keys=header["blackboard_keys"],
        events=header["events"],
        episodes=episodes,
        checkpoint=header.get("checkpoint", ""),
        reward_terms=header["reward_terms"],
    )
