"""``export_run``: a trained run's brains, tree and manifest written to a folder.

The run is loaded as evaluation loads it (its copy of the tree, its scenario, every brain
restored from the checkpoint, one copy of the world), and each brain's learner describes
its acting function (``inference_policy``), which becomes its ONNX file
(``onnx_graph.build_model``, checked by ``onnx.checker``). The folder then holds
``BRAIN.onnx`` per brain, ``tree.xml`` (``tree_file``), ``manifest.json`` (``manifest``)
and, for a scenario of the run's own, ``scenario/`` (its task file and scene).
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mdrlbt.dsl.loader import load_document
from mdrlbt.export import manifest, onnx_graph
from mdrlbt.export.tree_file import (
    SCENARIO_FOLDER,
    brain_file_name,
    exported_document,
    tree_xml,
)
from mdrlbt.learning.brain_specs import BrainKind
from mdrlbt.learning.brains import Brain
from mdrlbt.sim.scenario_catalog import is_scenario_path

TREE_FILE = "tree.xml"


@dataclass(frozen=True)
class Exported:
    out: Path
    files: list[Path]
    manifest: dict[str, Any]


def _nodes_by_brain(doc: Any) -> dict[str, list[str]]:
    found: dict[str, list[str]] = {}
    for node in doc.walk():
        brain = node.attr("brain")
        if brain:
            found.setdefault(brain, []).append(node.attr("name") or node.kind)
    return found


def _copy_scenario(task_file: Path, out: Path) -> None:
    """The run's own scenario as ``out/scenario/task.yaml`` and the scene it names."""
    from mdrlbt.sim.task_loader import load_task

    scene = load_task(task_file).config.scene
    target = out / SCENARIO_FOLDER
    target.mkdir()
    shutil.copyfile(task_file, target / "task.yaml")
    shutil.copyfile(task_file.parent / scene, target / scene)


def brain_model(name: str, brain: Brain, run_name: str) -> bytes:
    """The ONNX model of one trained brain, serialized: what ``export`` writes as
    ``NAME.onnx`` (checked with ``onnx.checker``) and what ``eval --backend onnx`` runs."""
    return onnx_graph.build_model(
        brain.learner.inference_policy(),
        name,
        doc=f"brain {name} of mdrlbt run {run_name}",
        metadata={"mdrlbt.brain": name, "mdrlbt.algorithm": brain.settings.algorithm},
    )


def export_run(run_dir: Path, out: Path, checkpoint: Path | None = None) -> Exported:
    """Write the run's export into ``out`` (an empty or new folder: the caller checks)."""
    from mdrlbt.export.trained_brains import load_brains

    loaded = load_brains(run_dir, checkpoint)
    doc = load_document(str(loaded.tree_path))
    own_scenario = doc.scenario is not None and is_scenario_path(doc.scenario)
    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    nodes = _nodes_by_brain(doc)
    brains: dict[str, Any] = {}
    for name, brain in loaded.brains.items():
        policy = brain.learner.inference_policy()
        groups = [(group, loaded.group_size(group)) for group in brain.settings.observations]
        if brain.kind is BrainKind.OPTION:
            groups.append((manifest.ACTION_MASK_GROUP, brain.space.size))
        observations = manifest.observation_layout(groups, policy)
        if observations["size"] != policy.obs_size:
            raise RuntimeError(
                f"brain {name!r}: its groups give {observations['size']} observations, "
                f"its network takes {policy.obs_size}"
            )
        path = out / brain_file_name(name)
        model = brain_model(name, brain, run_dir.name)
        onnx_graph.check(model)
        path.write_bytes(model)
        files.append(path)
        brains[name] = {
            "file": path.name,
            "algorithm": brain.settings.algorithm,
            "role": brain.kind.value,
            "nodes": nodes.get(name, []),
            "observations": observations,
            "actions": manifest.action_layout(brain.settings.actions, policy),
            **manifest.tensors(policy),
        }
    if own_scenario:
        _copy_scenario(loaded.task_file, out)
    tree_path = out / TREE_FILE
    tree_path.write_text(tree_xml(exported_document(doc, own_scenario)), encoding="utf-8")
    files.append(tree_path)
    written = {
        "format": manifest.FORMAT,
        "tool": {"name": "mdrlbt", "version": manifest.tool_version()},
        "formats": manifest.formats(),
        "run": {"dir": str(run_dir), "checkpoint": loaded.checkpoint.name},
        "tree": TREE_FILE,
        "scenario": f"./{SCENARIO_FOLDER}" if own_scenario else doc.scenario,
        "brains": brains,
    }
    manifest_path = out / manifest.MANIFEST_FILE
    manifest_path.write_text(manifest.as_text(written), encoding="utf-8")
    files.append(manifest_path)
    return Exported(out, files, written)
