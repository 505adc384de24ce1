"""From a tree file to a running session: compile with the learning node classes, make the
world, one brain per declared brain with its sizes, and one attached tree per copy.

Problems a designer can fix (an unknown action space or observation group, a goal the
scenario does not have, no scenario) are reported as diagnostics at the place in the file
that causes them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from mdrlbt.bt.registry import Registry
from mdrlbt.compiler import Blueprint, compile_tree
from mdrlbt.compiler.memory_checks import BrainShape, memory_problems
from mdrlbt.compiler.scenario_checks import NAVIGATING_KINDS
from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.dsl.loader import load_document
from mdrlbt.dsl.model import NodeDoc, TreeDocument
from mdrlbt.learning.action_node import Learn
from mdrlbt.learning.brain import Brain, BrainKind
from mdrlbt.learning.defaults import with_defaults
from mdrlbt.learning.learners import learner_factory
from mdrlbt.learning.option_node import LearningFallback, LearningSequence
from mdrlbt.learning.session import BrainSpec, Session, build_session, make_runtime
from mdrlbt.node_kinds import default_registry
from mdrlbt.rl.transitions import ActionSpace
from mdrlbt.training.sim_binding import (
    ACTION_SPACES,
    GoalFactory,
    ObserverCache,
    ScenarioRewards,
    SimWorld,
)

TARGETED_GOALS = ("reach", "task", "hold")
"""Goals whose problems are in their ``target`` (the predicate itself is fine)."""
LEARNING_CLASSES: dict[str, type] = {
    "Learn": Learn,
    "LearningSequence": LearningSequence,
    "LearningFallback": LearningFallback,
}


def learning_registry() -> Registry:
    """The default registry with the learning node types bound to the classes that run them."""
    registry = default_registry().copy()
    for name, cls in LEARNING_CLASSES.items():
        declared = registry.get(name)
        if declared is not None:
            registry.add(replace(declared, factory=cls), replace=True)
    return registry


@dataclass
class Prepared:
    doc: TreeDocument
    blueprint: Blueprint
    specs: list[BrainSpec]
    sim: SimWorld


def _error(pos: SourcePos, message: str, hint: str, code: str) -> DiagnosticError:
    return DiagnosticError([Diagnostic(pos, message, hint, code)])


def _uses(doc: TreeDocument) -> dict[str, NodeDoc]:
    """The first learning node using each brain."""
    found: dict[str, NodeDoc] = {}
    for node in doc.walk():
        brain = node.attr("brain")
        if node.kind in LEARNING_CLASSES and brain is not None:
            found.setdefault(brain, node)
    return found


def brain_specs(doc: TreeDocument, blueprint: Blueprint, sim: SimWorld) -> list[BrainSpec]:
    specs: list[BrainSpec] = []
    uses = _uses(doc)
    groups = list(sim.world.sizes)
    for name, settings in blueprint.brains.items():
        brain_doc = doc.brains[name]
        unknown = [g for g in settings.observations if g not in sim.world.sizes]
        if unknown:
            pos = brain_doc.key_pos.get("observations", brain_doc.pos)
            raise _error(
                pos,
                f"brain '{name}': unknown observation group '{unknown[0]}'",
                f"valid groups: {', '.join(groups)}",
                "brain.observations",
            )
        world_size = sim.observation_size(settings.observations)
        if settings.actions is not None:
            space = ACTION_SPACES.get(settings.actions)
            if space is None:
                raise _error(
                    brain_doc.key_pos.get("actions", brain_doc.pos),
                    f"brain '{name}': unknown action space '{settings.actions}'",
                    f"valid action spaces: {', '.join(ACTION_SPACES)}",
                    "brain.actions",
                )
            settings = with_defaults(settings, BrainKind.ACTION, sim.n_envs)
            specs.append(BrainSpec(name, settings, BrainKind.ACTION, space, world_size))
            continue
        node = uses.get(name)
        children = len(node.children) if node is not None else 1
        settings = with_defaults(settings, BrainKind.OPTION, sim.n_envs)
        specs.append(
            BrainSpec(name, settings, BrainKind.OPTION, ActionSpace(True, children), world_size)
        )
    return specs


def prepare(
    tree_path: Path, n_envs: int, seed: int, task_file: str | Path | None = None
) -> Prepared:
    """Load, compile and make the world; ``DiagnosticError`` for anything wrong in the file.

    ``task_file`` is the scenario's task file when it is known already (a run directory's
    copy of the tree names its scenario as the original did, relative to the original's
    folder: ``run_task_file``); else it is the one the tree names."""
    from mdrlbt.compiler.scenario_checks import (
        check_navigation_actions,
        check_scenario_names,
        scenario_task_file,
    )
    from mdrlbt.sim.world import World

    doc = load_document(str(tree_path))
    blueprint = compile_tree(doc, learning_registry())
    scenario = Path(task_file) if task_file is not None else scenario_task_file(doc)
    sim = SimWorld(World(scenario, n_envs, seed=seed))
    problems = check_scenario_names(doc, sim.world.rules, sim.world.config.scenario)
    problems += check_navigation_actions(doc)
    if problems:
        raise DiagnosticError(problems)
    check_learning_nodes(doc, sim)
    specs = brain_specs(doc, blueprint, sim)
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
    too_large = memory_problems(doc, shapes, n_envs)
    if too_large:
        raise DiagnosticError(too_large)
    return Prepared(doc, blueprint, specs, sim)


def run_task_file(config: dict) -> Path | None:
    """The task file a run was trained in (``scenario_file`` of its config.json; runs
    written before it was recorded name a built-in scenario or a path from the cwd)."""
    recorded = config.get("scenario_file")
    return Path(recorded) if isinstance(recorded, str) else None


def check_learning_nodes(doc: TreeDocument, sim: SimWorld) -> None:
    """Every ``Learn`` node's goal must be one the scenario has (that learning nodes take
    values, not blackboard entries, the compiler checks)."""
    goals = GoalFactory(sim)
    problems: list[Diagnostic] = []
    for node in doc.walk():
        if node.kind != "Learn":
            continue
        predicate, target = node.attr("goal") or "", node.attr("target") or ""
        try:
            goals(predicate, target, 0)
        except ValueError as error:
            where = node.attrs.get("target" if predicate in TARGETED_GOALS else "goal")
            pos = where.pos if where is not None else node.pos
            problems.append(Diagnostic(pos, f"Learn: {error}", "", "learning.goal"))
    if problems:
        raise DiagnosticError(sorted(problems, key=lambda d: (d.pos.line, d.pos.column)))


def needs_navigator(blueprint: Blueprint) -> bool:
    """Whether any node of the compiled tree (subtrees expanded) finds paths."""
    return any(plan.kind in NAVIGATING_KINDS for plan in blueprint.nodes)


def start_session(prepared: Prepared, seed: int) -> Session:
    """Brains, one attached tree instance per copy, and the episode runner."""
    from mdrlbt.sim.navigator import Navigator
    from mdrlbt.sim.nodes import TreeContext

    sim, blueprint = prepared.sim, prepared.blueprint
    world = sim.world
    runtime = make_runtime(
        prepared.specs,
        sim.n_envs,
        sim.times(),
        GoalFactory(sim),
        ObserverCache(sim),
        ScenarioRewards(world),
    )
    order = {name: index for index, name in enumerate(runtime.brains)}
    continuous = any(s.kind is BrainKind.ACTION and not s.space.discrete for s in prepared.specs)
    if continuous:
        action_out = np.zeros((sim.n_envs, 2), dtype=np.float32)
    else:
        action_out = np.zeros(sim.n_envs, dtype=np.int64)
    # The navigation grid takes over a second to build: only trees that navigate pay for it.
    navigating = not continuous and needs_navigator(blueprint)
    navigator = Navigator(world, action_out) if navigating else None
    answerers = [navigator] if navigator is not None else []

    def make_tree(copy: int):  # noqa: ANN202
        context = TreeContext(world, copy, navigator, runtime.copy(copy))
        return blueprint.instantiate(context=context, clock=context.clock)

    def learners(brain: Brain):  # noqa: ANN202
        return learner_factory(brain.settings, seed + 1000 * order[brain.name])

    try:
        return build_session(
            sim, runtime, make_tree, learners, action_out, sim.max_episode_steps(), answerers
        )
    except ValueError as error:
        raise _error(prepared.doc.pos, str(error), "", "learning.attach") from None
