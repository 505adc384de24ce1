"""``manifest.json``: what a program needs to feed and read an exported brain.

Per brain: its file, algorithm and role (an action brain drives ``Learn`` nodes, an option
brain chooses the children of a learning composite), the nodes using it, the observation
layout of ``obs_0`` (each group's offset and size, in order, with the mean and standard
deviation the graph normalizes it by; an option brain's last group is its action mask, 1
for each child it may choose), the action space, and the tensors of the file. Besides: the
tool's version, the formats (this manifest's, ML-Agents' layout, the ONNX opset), the run
and checkpoint exported, the tree file and its scenario. ``read_manifest`` reads it back
(``eval FOLDER --backend onnx``).
"""

from __future__ import annotations

import json
import re
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

import numpy as np

from mdrlbt.export import onnx_graph
from mdrlbt.rl.inference import InferencePolicy

FORMAT = "mdrlbt-export/1"
MANIFEST_FILE = "manifest.json"
ACTION_MASK_GROUP = "action_mask"
"""The last observation group of an option brain: its mask, one value per child."""


def tool_version() -> str:
    try:
        return version("mdrlbt")
    except PackageNotFoundError:  # a checkout that was never installed
        return "unknown"


def observation_layout(groups: list[tuple[str, int]], policy: InferencePolicy) -> dict[str, Any]:
    """``obs_0``'s groups (name, size) in order, with their normalization."""
    norm = policy.normalization
    listed, offset = [], 0
    for name, size in groups:
        entry: dict[str, Any] = {"group": name, "offset": offset, "size": size}
        if norm is not None:
            part = slice(offset, offset + size)
            entry["mean"] = [float(v) for v in norm.shift[part]]
            entry["std"] = [float(v) for v in (1.0 / norm.scale[part].astype(np.float64))]
        listed.append(entry)
        offset += size
    normalization = (
        None
        if norm is None
        else {
            "formula": "clip((x - mean) / std, -clip, clip), std = sqrt(var + epsilon)",
            "clip": norm.clip,
            "epsilon": norm.epsilon,
            "in_graph": True,
        }
    )
    return {"size": offset, "normalization": normalization, "groups": listed}


def action_layout(space_name: str | None, policy: InferencePolicy) -> dict[str, Any]:
    if policy.discrete:
        return {
            "space": space_name or "children",
            "discrete": True,
            "size": policy.action_size,
            "branches": [policy.action_size],
        }
    return {
        "space": space_name,
        "discrete": False,
        "size": policy.action_size,
        "range": [-1.0, 1.0],
        "note": "mapped linearly onto the scenario's actuator range",
    }


def tensors(policy: InferencePolicy) -> dict[str, list[str]]:
    inputs = [onnx_graph.OBSERVATIONS] + ([onnx_graph.ACTION_MASKS] if policy.discrete else [])
    return {"inputs": inputs, "outputs": onnx_graph.output_names(policy.discrete)}


def formats() -> dict[str, Any]:
    return {
        "manifest": FORMAT,
        "onnx_layout": onnx_graph.MLAGENTS_LAYOUT,
        "onnx_opset": onnx_graph.OPSET,
        "model_export_version": onnx_graph.MODEL_EXPORT_VERSION,
        "tree": "BehaviorTree.CPP v4 XML",
    }


_NUMBER_LIST = re.compile(r"\[(\s*-?[0-9][^\[\]{}\"]*?)\]")


def _one_line(match: re.Match[str]) -> str:
    return "[" + ", ".join(part.strip() for part in match.group(1).split(",")) + "]"


def as_text(written: dict[str, Any]) -> str:
    """The manifest as indented JSON, each list of numbers on one line."""
    return _NUMBER_LIST.sub(_one_line, json.dumps(written, indent=2)) + "\n"


class ExportedFolderError(Exception):
    """An exported folder that cannot be run: the message names the file and what is wrong."""


def is_exported_folder(path: Path) -> bool:
    return path.is_dir() and (path / MANIFEST_FILE).is_file()


def read_manifest(folder: Path) -> dict[str, Any]:
    """The manifest of an exported folder, checked as far as running it needs: its format,
    its tree file and every brain's file."""
    path = folder / MANIFEST_FILE
    try:
        written = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ExportedFolderError(f"{path}: cannot be read ({error})") from None
    if not isinstance(written, dict) or written.get("format") != FORMAT:
        found = written.get("format") if isinstance(written, dict) else None
        raise ExportedFolderError(
            f"{path}: format {found!r} is not {FORMAT!r} (write it with mdrlbt export)"
        )
    tree, brains = written.get("tree"), written.get("brains")
    if not isinstance(tree, str) or not (folder / tree).is_file():
        raise ExportedFolderError(f"{path}: its tree file {tree!r} is not in {folder}")
    if not isinstance(brains, dict):
        raise ExportedFolderError(f"{path}: 'brains' must map each brain to its file")
    for name, brain in brains.items():
        file = brain.get("file") if isinstance(brain, dict) else None
        if not isinstance(file, str) or not (folder / file).is_file():
            raise ExportedFolderError(
                f"{path}: brain {name!r} names the file {file!r}, which is not in {folder}"
            )
    return written
