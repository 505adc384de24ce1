"""``mdrlbt eval RUN --backend onnx``: every brain of a trained run acts through onnxruntime,
from the very model ``mdrlbt export`` writes for it (``exporter.brain_model``), in place of
its learner. The evaluation itself is unchanged (``mdrlbt.evaluation``'s ``acting``): the
same episodes, the same per-episode noise for ``--stochastic``; only the acting differs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mdrlbt.export.exporter import brain_model
from mdrlbt.export.onnx_policy import OnnxPolicy


def onnx_acting(run_dir: str | Path) -> Any:
    """An ``mdrlbt.run.prepare.ActingFactory``: each brain's exported model in onnxruntime."""
    run_name = Path(run_dir).name

    def acting(name: str, brain: Any) -> OnnxPolicy:
        return OnnxPolicy(brain_model(name, brain, run_name).SerializeToString())

    return acting
