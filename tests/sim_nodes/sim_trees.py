"""Trees of scenario nodes built from YAML text over a World, for the scenario-node tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mdrlbt.bt.tree import Tree
from mdrlbt.compiler import compile_tree
from mdrlbt.dsl.loader import load_document
from mdrlbt.sim.navigator import Navigator
from mdrlbt.sim.nodes import TreeContext
from mdrlbt.sim.world import World


def tree_file(directory: Path, scenario: str, root: str) -> Path:
    """A tree file of ``root`` (YAML of the root node, indented by 2) for ``scenario``."""
    path = directory / "tree.yaml"
    path.write_text(f"mdrlbt: 1\nscenario: {scenario}\nroot:\n{root}", encoding="utf-8")
    return path


class Copies:
    """One instance of a tree per copy of ``world``, with the navigator MoveTo needs."""

    def __init__(self, world: World, path: Path) -> None:
        self.world = world
        self.actions = np.zeros(world.n_envs, dtype=np.int64)
        self.navigator = Navigator(world, self.actions)
        blueprint = compile_tree(load_document(str(path)))
        self.trees: list[Tree] = []
        for copy in range(world.n_envs):
            context = TreeContext(world, copy, self.navigator)
            self.trees.append(blueprint.instantiate(context=context, clock=context.clock))

    def tick(self) -> list[str]:
        return [tree.tick_once().name for tree in self.trees]

    def control_step(self) -> list[str]:
        """Tick every tree, answer the navigation requests, step the world."""
        statuses = self.tick()
        self.navigator.answer()
        self.world.set_actions(self.actions)
        self.world.step()
        return statuses
