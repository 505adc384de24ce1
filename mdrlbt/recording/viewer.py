"""``mdrlbt view``: recorded episodes as one self-contained HTML page.

The page is ``viewer_page.html`` with its style (``viewer.css``), its script (``viewer.js``,
plain JavaScript written for this page: no library, nothing loaded from the network) and
the recording's data (JSON) written into it, so it opens from disk in any browser. It shows
the tree laid out top-down (SVG) with every node coloured by its status at the current
decision, the arena from above (canvas), a timeline, a panel for the selected node and an
episode picker. A decision is one control step; statuses are those after its ticks.
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from mdrlbt.recording.format import STATUS_NAMES, EpisodeRecord, Recording

PLACES = 3
"""Decimals kept of positions, times and rewards (millimetres and milliseconds)."""


def _rounded(array: np.ndarray, places: int = PLACES) -> list[Any]:
    values = np.asarray(array, dtype=np.float64)
    return np.where(np.isfinite(values), np.round(values, places), None).tolist()


def _flat(array: np.ndarray) -> list[Any]:
    return np.asarray(array).reshape(-1).tolist()


def episode_data(episode: EpisodeRecord) -> dict[str, Any]:
    answers = {
        brain: {
            "decision": _flat(a.decision),
            "uid": _flat(a.uid),
            "action": _rounded(a.action, 4),
            "probs": _rounded(a.probs, 4),
            "value": _rounded(a.value, 4),
            "mask": np.asarray(a.mask, dtype=np.uint8).tolist(),
        }
        for brain, a in episode.answers.items()
    }
    return {
        "index": episode.index,
        "score": episode.score,
        "time": episode.time,
        "outcome": episode.outcome,
        "times": _rounded(episode.times),
        "agent": _rounded(episode.agent),
        "objects": _rounded(episode.objects),
        "visible": np.asarray(episode.visible, dtype=np.uint8).tolist(),
        "scores": _rounded(episode.scores),
        "events": np.asarray(episode.events).tolist(),
        "rayFraction": _rounded(episode.ray_fraction),
        "rayTag": np.asarray(episode.ray_tag).tolist(),
        "trDecision": _flat(episode.tr_decision),
        "trUid": _flat(episode.tr_uid),
        "trStatus": _flat(episode.tr_status),
        "bbDecision": _flat(episode.bb_decision),
        "bbKey": _flat(episode.bb_key),
        "bbValue": _flat(episode.bb_value),
        "rwDecision": _flat(episode.rw_decision),
        "rwUid": _flat(episode.rw_uid),
        "rwTerms": _rounded(episode.rw_terms),
        "answers": answers,
    }


def viewer_data(recording: Recording) -> dict[str, Any]:
    header = recording.header()
    header.pop("xml")
    header.pop("episodes")
    header["statusNames"] = list(STATUS_NAMES)
    header["rewardTerms"] = list(recording.reward_terms)
    header["episodes"] = [episode_data(e) for e in recording.episodes]
    return header


def _asset(name: str) -> str:
    return resources.files("mdrlbt.recording").joinpath(name).read_text(encoding="utf-8")


def _script_safe(text: str) -> str:
    """Text that cannot end the ``<script>`` element it is written into."""
    return text.replace("</", "<\\/").replace("<!--", "<\\!--")


def view_html(recording: Recording) -> str:
    data = json.dumps(viewer_data(recording), separators=(",", ":"), allow_nan=False)
    title = f"{recording.tree} · mdrlbt view"
    page = _asset("viewer_page.html").replace("<!--TITLE-->", _html_text(title), 1)
    for marker, text in (
        ("/*STYLE*/", _asset("viewer.css")),
        ("/*DATA*/", _script_safe(data)),
        ("/*SCRIPT*/", _script_safe(_asset("viewer.js"))),
    ):
        page = page.replace(marker, text, 1)
    return page


def _html_text(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def write_view(recording: Recording, out: Path) -> None:
    out.write_text(view_html(recording), encoding="utf-8")
