"""``prepare``: from a tree file to a world of copies with their trees, brains and loop.

Every caller goes through it: ``train`` (brains start fresh and learn), ``eval`` and
``render`` of a trained run (brains act from a checkpoint and never learn), ``eval`` of an
exported folder (brains act from their ONNX files; no learner is built, torch is not
loaded), ``eval`` and ``render`` of a tree of normal nodes (no brains), and ``experiment``
through both. Steps:

1. load and compile the tree (the learning node types bound to the classes that run them);
2. check it against its scenario with the checks ``mdrlbt validate`` runs
   (``compiler.scenario_checks``: every problem at once, with validate's codes),
   and with the caller's own ``checks``;
3. build the ``World`` of ``n_envs`` copies and one ``BrainSpec`` per declared brain (sizes
   from the world, defaults by role from ``learning.defaults``), refuse brains whose buffers
   cannot fit in memory;
4. build the brains, one tree instance per copy (attached to the brains) and the navigator
   when some node finds paths, then the ``EpisodeLoop`` over them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from mdrlbt.bt.registry import Registry
from mdrlbt.bt.tree import Tree
from mdrlbt.compiler import Blueprint, compile_tree
from mdrlbt.compiler.memory_checks import BrainShape, memory_problems
from mdrlbt.compiler.scenario_checks import NAVIGATING_KINDS
from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError
from mdrlbt.dsl.loader import load_document
from mdrlbt.dsl.model import NodeDoc, TreeDocument
from mdrlbt.learning.action_node import Learn
from mdrlbt.learning.attachment import LearningRuntime, attach_brains
from mdrlbt.learning.brain_specs import BrainKind, BrainSpec, LearnerFactory, learner_factory
from mdrlbt.learning.brains import Brain
from mdrlbt.learning.defaults import with_defaults
from mdrlbt.learning.option_node import LearningFallback, LearningSequence
from mdrlbt.node_kinds import default_registry
from mdrlbt.rl.transitions import ActionSpace
from mdrlbt.run.budget import follow_budget, run_budget
from mdrlbt.run.episodes import EpisodeLoop
from mdrlbt.run.scenario import GoalFactory, ObserverCache, ScenarioRewards, SimWorld, action_space

LEARNING_CLASSES: dict[str, type] = {
    "Learn": Learn,
    "LearningSequence": LearningSequence,
    "LearningFallback": LearningFallback,
}
DocumentCheck = Callable[[TreeDocument], list[Diagnostic]]
"""A caller's own check of the compiled document (evaluation refuses untrained trees)."""
ActingFactory = Callable[[str, Brain], Any]
"""Given a trained brain's name and the brain (its learner restored from the checkpoint, or
None when acting from no checkpoint), what acts for it instead of the learner: anything with
the learners' ``act`` (an exported brain run by onnxruntime, ``mdrlbt.export.onnx_backend``)."""


@dataclass(frozen=True)
class Learning:
    """Brains start fresh and learn. Those whose tree leaves ``max_steps`` unset follow the
    run's ``budget`` (None: the largest ``max_steps`` a brain sets, ``run.budget``)."""

    budget: int | None = None
    elsewhere: bool = False
    """The brains' transitions are learned from in another process (a rollout worker's, which
    sends them to the driver's learners): their learners only act, and build no optimizer."""


@dataclass(frozen=True)
class Acting:
    """Brains act from the weights of ``checkpoint`` and never learn: greedily when
    ``deterministic``, else sampling, each copy from its episode's own noise stream
    (``EpisodeActionNoise``), so that every episode plays alike at any copy count."""

    checkpoint: Path | None
    """None: no learner is built (nor torch loaded); ``backend`` acts for every brain from
    the start (an exported folder's brains)."""
    deterministic: bool = True
    backend: ActingFactory | None = None
    """What acts for each brain instead of its learner (None: the learner)."""

    def __post_init__(self) -> None:
        if self.checkpoint is None and self.backend is None:
            raise ValueError("acting from no checkpoint needs a backend to act for the brains")

    def without_learners(self, brain: Brain) -> LearnerFactory:
        """What ``Brain.finalize`` builds in place of a learner when there is no checkpoint:
        the backend's acting object."""
        backend = self.backend
        assert backend is not None

        def build(obs_size: int, space: ActionSpace, max_batch: int) -> Any:
            return backend(brain.name, brain)

        return build


LEARNING = Learning()


@dataclass
class PreparedRun:
    doc: TreeDocument
    blueprint: Blueprint
    specs: list[BrainSpec]
    sim: SimWorld
    brains: dict[str, Brain]
    trees: list[Tree]
    loop: EpisodeLoop
    budget: int | None = None
    """The run's budget in control steps (``Learning``; None when acting)."""

    @property
    def world(self) -> Any:
        """The simulated ``World`` itself (render draws its agent and scene)."""
        return self.sim.world

    @property
    def scenario(self) -> str:
        return str(self.sim.world.config.scenario)


def learning_registry() -> Registry:
    """The default registry with the learning node types bound to the classes that run them."""
    registry = default_registry().copy()
    for name, cls in LEARNING_CLASSES.items():
        declared = registry.get(name)
        if declared is not None:
            registry.add(replace(declared, factory=cls), replace=True)
    return registry


def needs_navigator(blueprint: Blueprint) -> bool:
    """Whether any node of the compiled tree (subtrees expanded) finds paths."""
    return any(plan.kind in NAVIGATING_KINDS for plan in blueprint.nodes)


def _first_uses(doc: TreeDocument) -> dict[str, NodeDoc]:
    """The first learning node using each brain."""
    found: dict[str, NodeDoc] = {}
    for node in doc.walk():
        brain = node.attr("brain")
        if node.kind in LEARNING_CLASSES and brain is not None:
            found.setdefault(brain, node)
    return found


def brain_specs(doc: TreeDocument, blueprint: Blueprint, sim: SimWorld) -> list[BrainSpec]:
    """Every declared brain with its sizes and its defaults by role (its observation groups
    and action space are known: ``scenario_checks`` has checked them)."""
    specs: list[BrainSpec] = []
    uses = _first_uses(doc)
    for name, settings in blueprint.brains.items():
        world_size = sim.observation_size(settings.observations)
        if settings.actions is not None:
            space = action_space(settings.actions)
            assert space is not None
            settings = with_defaults(settings, BrainKind.ACTION, sim.n_envs)
            specs.append(BrainSpec(name, settings, BrainKind.ACTION, space, world_size))
            continue
        node = uses.get(name)
        children = len(node.children) if node is not None else 1
        settings = with_defaults(settings, BrainKind.OPTION, sim.n_envs)
        space = ActionSpace(True, children)
        specs.append(BrainSpec(name, settings, BrainKind.OPTION, space, world_size))
    return specs


def _check(doc: TreeDocument, checks: Sequence[DocumentCheck], task_file: Path | None) -> Path:
    """Every problem of ``doc`` against its scenario (the caller's ``checks`` first); the
    scenario's task file (``task_file`` when given)."""
    from mdrlbt.compiler.scenario_checks import scenario_checks, scenario_task_file

    for check in checks:
        problems = check(doc)
        if problems:
            raise DiagnosticError(problems)
    if task_file is None:
        task_file = scenario_task_file(doc)  # no scenario, or an unknown one: that alone
    problems = scenario_checks(doc, task_file)
    if problems:
        raise DiagnosticError(problems)
    return task_file


def _too_large(doc: TreeDocument, specs: list[BrainSpec], n_envs: int) -> list[Diagnostic]:
    # an option brain also observes which of its children runs (``Brain.obs_size``)
    shapes = [
        BrainShape(
            spec.name,
            spec.settings,
            spec.world_obs_size + (spec.space.size if spec.kind is BrainKind.OPTION else 0),
            spec.space.discrete,
            spec.space.size,
        )
        for spec in specs
    ]
    return memory_problems(doc, shapes, n_envs)


def prepare(
    tree: str | Path,
    n_envs: int,
    seed: int,
    *,
    task_file: str | Path | None = None,
    brains: Learning | Acting | None = LEARNING,
    checks: Sequence[DocumentCheck] = (),
) -> PreparedRun:
    """The tree at ``tree`` in a world of ``n_envs`` copies, ready to run (see the module
    docstring); ``DiagnosticError`` for anything wrong in the file or its scenario.

    ``task_file`` is the scenario's task file when it is known already (a run directory's
    copy of the tree names its scenario as the original did, relative to the original's
    folder); else it is the one the tree names. ``brains`` is ``Learning`` (training),
    ``Acting`` (a trained run or an exported one) or None: a tree of normal nodes, run as
    written, whose trees are built anew for every episode.
    """
    from mdrlbt.sim.world import World

    mode = brains
    doc = load_document(str(tree))
    blueprint = compile_tree(doc, learning_registry())
    scenario = _check(doc, checks, Path(task_file) if task_file is not None else None)
    sim = SimWorld(World(scenario, n_envs, seed=seed))
    specs = brain_specs(doc, blueprint, sim)
    too_large = _too_large(doc, specs, n_envs)
    if too_large:
        raise DiagnosticError(too_large)
    budget = None
    if isinstance(mode, Learning):
        budget = run_budget(specs, mode.budget)
        specs = follow_budget(specs, budget)
    try:
        run = _start(doc, blueprint, specs, sim, seed, mode)
    except ValueError as error:
        raise DiagnosticError([Diagnostic(doc.pos, str(error), "", "learning.attach")]) from None
    run.budget = budget
    # progress is read only by the brains that learn from it: measure it for them alone
    sim.measures_progress = isinstance(mode, Learning) and any(
        brain.transitions.earns_progress for brain in run.brains.values()
    )
    if isinstance(mode, Acting):
        _act_from(run, mode)
    return run


def _start(
    doc: TreeDocument,
    blueprint: Blueprint,
    specs: list[BrainSpec],
    sim: SimWorld,
    seed: int,
    mode: Learning | Acting | None,
) -> PreparedRun:
    """Brains, one attached tree instance per copy, the navigator if one is needed, and
    the loop."""
    from mdrlbt.sim.navigator import Navigator
    from mdrlbt.sim.nodes import TreeContext

    world, n_envs = sim.world, sim.n_envs
    goals = GoalFactory(sim)
    runtime = LearningRuntime.of(
        specs, n_envs, sim.times(), goals, ObserverCache(sim), ScenarioRewards(world),
        goals.settled,
    )  # fmt: skip
    order = {name: index for index, name in enumerate(runtime.brains)}
    continuous = any(s.kind is BrainKind.ACTION and not s.space.discrete for s in specs)
    if continuous:
        action_out = np.zeros((n_envs, 2), dtype=np.float32)
    else:
        action_out = np.zeros(n_envs, dtype=np.int64)
    # The navigation grid takes over a second to build: only trees that navigate pay for it.
    navigator = (
        Navigator(world, action_out) if not continuous and needs_navigator(blueprint) else None
    )
    contexts = [TreeContext(world, copy, navigator, runtime.copy(copy)) for copy in range(n_envs)]

    def make_tree(copy: int) -> Tree:
        context = contexts[copy]
        return blueprint.instantiate(context=context, clock=context.clock)

    def learners(brain: Brain) -> LearnerFactory:
        if isinstance(mode, Acting) and mode.checkpoint is None:
            return mode.without_learners(brain)
        # a brain that acts from a checkpoint builds no optimizer (nor restores one), nor
        # one whose transitions are learned from elsewhere
        acting_only = isinstance(mode, Acting) or (isinstance(mode, Learning) and mode.elsewhere)
        return learner_factory(brain.settings, seed + 1000 * order[brain.name], acting_only)

    trees = [make_tree(copy) for copy in range(n_envs)]
    attach_brains(runtime, trees, learners, action_out)
    brains = list(runtime.brains.values())
    loop = EpisodeLoop(
        sim,
        trees,
        brains,
        action_out,
        sim.max_episode_steps(),
        answerers=[navigator] if navigator is not None else [],
        ledger=runtime.ledger,
        rebuild=make_tree if mode is None else None,
        learning=isinstance(mode, Learning),
    )
    return PreparedRun(doc, blueprint, specs, sim, runtime.brains, trees, loop)


def _act_from(run: PreparedRun, acting: Acting) -> None:
    """Load every brain from the checkpoint (if any); they act, greedy or sampling, and never
    learn."""
    from mdrlbt.sim.episode_seeds import EpisodeActionNoise

    path = acting.checkpoint
    if path is not None:
        from mdrlbt.learning.checkpoints import read_checkpoint, restore_brains

        restore_brains(read_checkpoint(path), run.brains, path, False)
    for index, (name, brain) in enumerate(run.brains.items()):
        if acting.backend is not None and path is not None:
            brain.learner = acting.backend(name, brain)
        brain.learning = False
        brain.deterministic = acting.deterministic
        brain.action_noise = EpisodeActionNoise(run.world, index).rows
