"""``mdrlbt eval --backend onnx``: every brain acts through onnxruntime in place of its
learner, in the run path's own episode loop (``run.prepare``'s ``Acting``): the same
episodes, the same per-episode noise for ``--stochastic``; only the acting differs.

- a training run (``onnx_acting``): each brain's model is the very one ``mdrlbt export``
  writes for it (``exporter.brain_model``), built from its learner as the checkpoint
  restores it (without optimizers), so this needs torch, but not the onnx package;
- an exported folder (``prepare_exported``): each brain's ``.onnx`` file as the manifest
  names it, and the folder's own tree; no learner is built and torch is never imported
  (numpy, onnx to read the files, onnxruntime to run them).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mdrlbt.export.manifest import ExportedFolderError, read_manifest
from mdrlbt.export.onnx_policy import OnnxPolicy
from mdrlbt.run.prepare import Acting, ActingFactory, PreparedRun, prepare


def onnx_acting(run_dir: str | Path) -> ActingFactory:
    """Each brain of a training run acts from its exported model, built in memory."""
    from mdrlbt.export.exporter import brain_model

    run_name = Path(run_dir).name

    def acting(name: str, brain: Any) -> OnnxPolicy:
        return OnnxPolicy(brain_model(name, brain, run_name))

    return acting


def exported_acting(folder: Path, brains: dict[str, Any]) -> ActingFactory:
    """Each brain acts from its file in ``folder`` (``brains``: the manifest's entries),
    refused when the file does not fit the brain the tree declares."""

    def acting(name: str, brain: Any) -> OnnxPolicy:
        entry = brains.get(name)
        if entry is None:
            raise ExportedFolderError(
                f"{folder}: the tree declares brain {name!r}, and the manifest lists "
                f"{', '.join(sorted(brains)) or 'no brain'}"
            )
        path = folder / entry["file"]
        try:
            policy = OnnxPolicy(path)
        except Exception as error:  # onnx and onnxruntime raise many kinds for a bad file
            raise ExportedFolderError(
                f"{path}: not a brain mdrlbt export wrote ({type(error).__name__}: {error})"
            ) from None
        expected = (brain.obs_size, brain.space.size, brain.space.discrete)
        found = (policy.obs_size, policy.action_size, policy.discrete)
        if found != expected:
            raise ExportedFolderError(
                f"{path}: takes {found[0]} observations and gives {found[1]} "
                f"{'discrete' if found[2] else 'continuous'} actions; brain {name!r} of the "
                f"tree needs {expected[0]} and {expected[1]} "
                f"{'discrete' if expected[2] else 'continuous'}"
            )
        return policy

    return acting


def prepare_exported(
    folder: str | Path, envs: int, seed: int, deterministic: bool = True
) -> PreparedRun:
    """The exported folder's tree in a world of ``envs`` copies, every brain acting from its
    ``.onnx`` file, ready for ``loop.run``; ``ExportedFolderError`` for a folder that
    cannot be run, ``DiagnosticError`` for its tree."""
    folder = Path(folder)
    written = read_manifest(folder)
    acting = Acting(None, deterministic, exported_acting(folder, written["brains"]))
    return prepare(folder / written["tree"], envs, seed, brains=acting)
