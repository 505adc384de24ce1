"""How learning nodes attach to their brains and to the world: brains, goals, the ledger.

The run path builds one ``LearningRuntime`` for all copies (the brains by name, the reward
ledger, and the world-side hooks: goals, observers, the scenario's reward defaults) and
gives each copy's tree a context carrying a ``CopyLearning`` (as ``context.learning``).
Learning nodes look their brain and goal up once, when ``attach_tree`` binds the tree, never
while ticking; ``attach_brains`` then builds each brain's learner for the slots it got.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from mdrlbt.bt.ports import Constant
from mdrlbt.learning.brain_specs import BrainKind, BrainSpec, LearnerFactory
from mdrlbt.learning.brains import ActionBrain, Brain, GoalsSettled
from mdrlbt.learning.observers import Observer
from mdrlbt.learning.option_brain import OptionBrain
from mdrlbt.learning.transitions import RewardLedger

if TYPE_CHECKING:
    from mdrlbt.bt.node import TreeNode
    from mdrlbt.bt.tree import Tree


class Goal(Protocol):
    """A learning action node's goal in one copy: ``start`` when its option begins (e.g. aim
    the copy's ``target`` observation at the goal object), then checked on every tick.
    ``row`` is its row in the runtime's ``goals_settled``, which checks many goals at once."""

    row: int

    def start(self) -> None: ...

    def reached(self) -> bool: ...

    def impossible(self) -> bool: ...


GoalFactory = Callable[[str, str, int], Goal]
"""Resolves a goal predicate and its object (``reach``, ``victim``) for a copy; raises
``ValueError`` naming the valid choices when they name none."""
ObserverFactory = Callable[["Brain", "TreeNode"], Observer]
RewardDefaults = Callable[[str], dict[str, float]]
"""The scenario's defaults of a ``Learn`` node's reward constants, for the node's goal."""


def NO_REWARD_DEFAULTS(goal: str) -> dict[str, float]:  # noqa: N802 - a constant function
    return {}


@dataclass
class LearningRuntime:
    """Brains by name and the world-side hooks learning nodes need, for every copy."""

    brains: dict[str, Brain]
    time: np.ndarray
    """Simulated seconds of each copy's episode (the world keeps it up to date)."""
    ledger: RewardLedger
    """Reward earned by the learning action nodes of each copy since its episode began."""
    goal: GoalFactory
    observer: ObserverFactory
    reward_defaults: RewardDefaults = NO_REWARD_DEFAULTS
    goals_settled: GoalsSettled | None = None
    """Which of the goals ``goal`` made (by ``Goal.row``) are reached or impossible, all at
    once; None: waiting learning nodes do not park their trees (``brains.ParkedSlots``)."""

    @classmethod
    def of(
        cls,
        specs: Sequence[BrainSpec],
        n_envs: int,
        times: np.ndarray,
        goal: GoalFactory,
        observer: ObserverFactory,
        reward_defaults: RewardDefaults = NO_REWARD_DEFAULTS,
        goals_settled: GoalsSettled | None = None,
    ) -> LearningRuntime:
        """One brain per spec, sharing one ledger over ``n_envs`` copies."""
        ledger = RewardLedger(n_envs)
        brains = {spec.name: make_brain(spec, ledger, goals_settled) for spec in specs}
        return cls(brains, times, ledger, goal, observer, reward_defaults, goals_settled)

    def copy(self, index: int) -> CopyLearning:
        return CopyLearning(self, index)

    def brain(self, name: str, node: TreeNode) -> Brain:
        found = self.brains.get(name)
        if found is None:
            valid = ", ".join(sorted(self.brains)) or "none declared"
            raise ValueError(f"{node.label}: unknown brain {name!r} (brains: {valid})")
        return found


@dataclass(frozen=True, slots=True)
class CopyLearning:
    runtime: LearningRuntime
    index: int


class LearningNode:
    """Mixin of the learning node classes: ``attach`` binds a node to its brain once."""

    __slots__ = ()
    learns_actions = False
    """True for learning action nodes (their rewards fill the copy's ledger)."""

    def attach(self, learning: CopyLearning) -> None:
        raise NotImplementedError


def constant_ports(node: TreeNode, names: Iterable[str]) -> dict[str, Any]:
    """The values of ``node``'s ports among ``names``, read once at build time: a learning
    node's brain, goal and reward constants cannot come from the blackboard."""
    values: dict[str, Any] = {}
    for name in names:
        handle = node.ports.get(name)
        if handle is None:
            continue
        if not isinstance(handle, Constant):
            raise ValueError(f"{node.label}: port '{name}' must be a value, not a blackboard entry")
        values[name] = handle.get()
    return values


def learning_of(tree: Tree) -> CopyLearning:
    learning: Any = getattr(tree.context, "learning", None)
    if not isinstance(learning, CopyLearning):
        raise TypeError(
            "the tree's context carries no learning runtime (context.learning); build "
            "trees for training through mdrlbt.training"
        )
    return learning


def learning_nodes(tree: Tree) -> Iterator[LearningNode]:
    for node in tree.nodes:
        if isinstance(node, LearningNode):
            yield node


def attach_tree(tree: Tree) -> int:
    """Bind every learning node of ``tree`` to its brain (registering its slot); returns how
    many learning nodes the tree has."""
    learning = learning_of(tree)
    count = 0
    for node in learning_nodes(tree):
        node.attach(learning)
        count += 1
    return count


def make_brain(
    spec: BrainSpec, ledger: RewardLedger, goals_settled: GoalsSettled | None = None
) -> Brain:
    """The brain a spec describes: an ``ActionBrain`` or an ``OptionBrain``."""
    if spec.kind is BrainKind.ACTION:
        return ActionBrain(spec, ledger, goals_settled)
    return OptionBrain(spec, ledger)


def attach_brains(
    runtime: LearningRuntime,
    trees: Sequence[Tree],
    learners: Callable[[Brain], LearnerFactory],
    action_out: np.ndarray,
) -> None:
    """Attach every tree (each learning node registers its slot; the trees' contexts carry
    ``runtime.copy(copy)``), then build each brain's learner for the slots it got; action
    brains write their actions into ``action_out``. ``ValueError`` for a node whose brain
    does not fit it."""
    for tree in trees:
        attach_tree(tree)
    for brain in runtime.brains.values():
        brain.finalize(learners(brain), action_out)


def subtree_learns(node: TreeNode) -> bool:
    """Whether ``node`` or a node below it is a learning action node (equation 11 rewards
    such a child with its learned reward instead of a goal term)."""
    stack = [node]
    while stack:
        current = stack.pop()
        if isinstance(current, LearningNode) and current.learns_actions:
            return True
        stack.extend(current.children)
    return False
