"""Training builds the navigation grid (over a second) only for trees that find paths."""

from __future__ import annotations

from pathlib import Path

import pytest

from mdrlbt.compiler import compile_tree
from mdrlbt.dsl.loader import load_document
from mdrlbt.run.prepare import learning_registry, needs_navigator, prepare

HEADER = """\
mdrlbt: 1
scenario: fire_rescue_2
brains:
  navigator: {algorithm: ppo, observations: [target, self], actions: move4,
              hyperparameters: {batch_size: 8, buffer_size: 16}}
"""
LEARN = "Learn: {brain: navigator, goal: reach, target: victim, max_steps: 5}"


@pytest.mark.parametrize(
    ("root", "navigates"),
    [
        pytest.param(f"root:\n  {LEARN}\n", False, id="learning-only"),
        pytest.param(
            f"root:\n  Sequence:\n    children:\n      - {LEARN}\n"
            "      - MoveTo: {object: fire}\n",
            True,
            id="move-to",
        ),
        pytest.param(
            "root:\n  SubTree: {ID: Pick}\n"
            "subtrees:\n  Pick:\n    SetNearest: {objects: 'victim, fire', output_key: aim}\n",
            True,
            id="set-nearest-in-a-subtree",
        ),
    ],
)
def test_only_trees_with_path_finding_nodes_need_the_navigator(
    tmp_path: Path, root: str, navigates: bool
) -> None:
    path = tmp_path / "tree.yaml"
    path.write_text(HEADER + root, encoding="utf-8")
    blueprint = compile_tree(load_document(str(path)), learning_registry())
    assert needs_navigator(blueprint) is navigates


def test_a_learning_only_tree_starts_without_a_navigator(tmp_path: Path) -> None:
    path = tmp_path / "tree.yaml"
    path.write_text(f"{HEADER}root:\n  {LEARN}\n", encoding="utf-8")
    run = prepare(path, n_envs=2, seed=0)
    assert run.loop.answerers == []
    assert run.trees[0].context.navigator is None
