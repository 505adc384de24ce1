"""Evaluation: run a tree in many copies of its scenario for an exact number of episodes.

One control step of the ``EvalLoop`` (DESIGN.md, "Execution with learning nodes"):

1. the ``ticker`` ticks the tree of every copy whose episode counts (plain trees: one
   ``tick_once`` each; a learning tree plugs in the learning ``ControlLoop.tick``, which
   also lets its brains answer their decision requests);
2. a copy whose root returned SUCCESS or FAILURE is marked finished (its clock stops);
3. every ``DecisionSource`` answers its pending requests in one batch, writing actions into
   the shared move4 action array: the ``Navigator`` for ``MoveTo`` nodes, and any other
   answerer a caller adds (this is the hook between tick and step);
4. the world steps; copies finished by their tree, by completing every task or by the time
   limit end their episode: its score, time and completion are recorded, and the copy is
   reset in place with a fresh tree instance to play the next episode not yet started.

Episodes are counted exactly and without favouring short ones: the run plays episodes
``first_episode`` to ``first_episode + episodes - 1``, every one to its end, and each draws
its placement and every other random number from (seed, episode index) (``episode_seeds``).
Results are stored by episode index, so the same tree and seed give the same number for every
episode whatever the copy count (``--envs``), and two trees evaluated with one seed are
paired episode by episode.

The learning trainer's ``mdrlbt.learning.episodes.EpisodeRunner`` is the same step with
reward routing and no episode quota; this loop is the one for measuring.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from mdrlbt.bt.status import Status
from mdrlbt.bt.tree import Tree
from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos

DEFAULT_ENVS = 256
Ticker = Callable[[npt.NDArray[np.intp]], npt.NDArray[np.int8]]
"""Ticks the trees of the given copies once; returns every copy's last root status."""
Restart = Callable[[npt.NDArray[np.intp]], None]
"""Makes the trees of the given copies start afresh (their world rows are reset after)."""
ActingFactory = Callable[[str, Any], Any]
"""Given a trained brain's name and the brain (its learner restored from the checkpoint),
what acts for it instead of the learner: anything with the learners' ``act`` (an exported
brain run by onnxruntime, ``mdrlbt.export.onnx_backend``)."""


class DecisionSource(Protocol):
    def answer(self) -> None:
        """Write the actions of every copy that asked since the last call."""


class EvalWorld(Protocol):
    n_envs: int
    state: Any
    episode: npt.NDArray[np.int64]
    """The index of every copy's current episode."""
    next_episode: int

    def set_actions(self, actions: npt.ArrayLike) -> None: ...

    def step(self) -> None: ...

    def reset(self, mask: npt.ArrayLike | None = None, first_episode: int | None = None) -> None:
        """Start the next episodes (from ``first_episode`` on when given) in ``mask``."""

    def mark_finished(self, mask: npt.ArrayLike) -> None: ...

    def scores(self) -> npt.NDArray[np.float64]: ...


@dataclass(frozen=True)
class EpisodeLog:
    """Every episode's results, in episode order."""

    scores: npt.NDArray[np.float64]
    times: npt.NDArray[np.float64]
    completed: npt.NDArray[np.bool_]
    """Whether every task the episode required was done."""
    wall_contacts: npt.NDArray[np.int64]
    violations: npt.NDArray[np.int64]
    """(E, 3) broken rules by kind: hazard, wrong item, order (``task_rules.VIOLATIONS``)."""


@dataclass(frozen=True)
class EvalSummary:
    tree: str
    scenario: str
    episodes: int
    envs: int
    seed: int
    score_mean: float
    score_std: float
    score_min: float
    score_max: float
    time_mean: float
    time_std: float
    time_min: float
    time_max: float
    completion_rate: float
    wall_contacts_mean: float
    violations_mean: float
    """Broken rules of every kind per episode."""
    score_ci95: tuple[float, float] | None = None
    """95 % confidence interval of the mean score (``intervals.mean_interval``); ``None``
    for a single episode."""
    time_ci95: tuple[float, float] | None = None
    stochastic: bool = False
    """The policies sampled their actions (``--stochastic``); else they acted greedily."""
    first_episode: int = 0

    @classmethod
    def of(
        cls,
        log: EpisodeLog,
        tree: str,
        scenario: str,
        envs: int,
        seed: int,
        stochastic: bool = False,
        first_episode: int = 0,
    ) -> EvalSummary:
        """Population statistics (ddof 0) of the logged episodes, and the t intervals of the
        means."""
        from mdrlbt.intervals import mean_interval

        s, t = log.scores, log.times
        return cls(
            tree, scenario, len(s), envs, seed,
            float(s.mean()), float(s.std()), float(s.min()), float(s.max()),
            float(t.mean()), float(t.std()), float(t.min()), float(t.max()),
            float(log.completed.mean()), float(log.wall_contacts.mean()),
            float(log.violations.sum(axis=1).mean()),
            mean_interval(s), mean_interval(t), stochastic, first_episode,
        )  # fmt: skip

    def as_json(self) -> dict[str, Any]:
        return asdict(self)


class PlainTicker:
    """Ticks each given copy's tree once (trees of normal nodes)."""

    def __init__(self, trees: list[Tree]) -> None:
        self.trees = trees
        self.statuses = np.zeros(len(trees), dtype=np.int8)

    def __call__(self, copies: npt.NDArray[np.intp]) -> npt.NDArray[np.int8]:
        trees, statuses = self.trees, self.statuses
        for copy in copies.tolist():
            statuses[copy] = trees[copy].tick_once()
        return statuses


def _tree_finished(statuses: npt.NDArray[np.int8]) -> npt.NDArray[np.bool_]:
    return (statuses == Status.SUCCESS) | (statuses == Status.FAILURE)


class EvalLoop:
    def __init__(
        self,
        world: EvalWorld,
        ticker: Ticker,
        restart: Restart,
        actions: npt.NDArray[np.int64],
        answerers: Sequence[DecisionSource] = (),
    ) -> None:
        self.world = world
        self.ticker = ticker
        self.restart = restart
        self.actions = actions
        self.answerers = list(answerers)
        self.steps = 0
        self.counting = np.ones(world.n_envs, dtype=bool)
        """Copies whose episodes are ticked and counted."""

    def step(self) -> npt.NDArray[np.intp]:
        """One control step of the counting copies; returns those whose episode ended (their
        results are in the world's state until they are reset)."""
        world, counting = self.world, self.counting
        statuses = self.ticker(np.flatnonzero(counting))
        done_by_tree = _tree_finished(statuses) & counting
        if done_by_tree.any():
            world.mark_finished(done_by_tree)
        for answerer in self.answerers:
            answerer.answer()
        world.set_actions(self.actions)
        world.step()
        self.steps += 1
        return np.flatnonzero(counting & world.state.finished)

    def run(
        self,
        episodes: int,
        on_progress: Callable[[int], None] | None = None,
        first_episode: int = 0,
    ) -> EpisodeLog:
        """Run episodes ``first_episode`` to ``first_episode + episodes - 1`` over the
        world's copies (see the module docstring); results in episode order."""
        world = self.world
        n = world.n_envs
        if episodes < 1:
            raise ValueError(f"episodes must be at least 1, got {episodes}")
        if first_episode < 0:
            raise ValueError(f"first_episode must be at least 0, got {first_episode}")
        everyone = np.arange(n)
        self.restart(everyone)
        world.reset(everyone, first_episode=first_episode)
        started = min(n, episodes)
        self.counting[:] = everyone < started
        scores = np.empty(episodes)
        times = np.empty(episodes)
        completed = np.empty(episodes, dtype=bool)
        walls = np.empty(episodes, dtype=np.int64)
        violations = np.empty((episodes, world.state.violations.shape[1]), dtype=np.int64)
        recorded = 0
        state = world.state
        while recorded < episodes:
            ended = self.step()
            if len(ended) == 0:
                continue
            slots = world.episode[ended] - first_episode
            scores[slots] = world.scores()[ended]
            times[slots] = state.time[ended]
            completed[slots] = state.succeeded[ended]
            walls[slots] = state.wall_contacts[ended]
            violations[slots] = state.violations[ended]
            recorded += len(ended)
            more = min(len(ended), episodes - started)
            self.counting[ended[more:]] = False
            if more:
                again = ended[:more]
                self.restart(again)
                world.reset(again)  # they take the next episodes, in copy order
                started += more
            if on_progress is not None:
                on_progress(recorded)
        return EpisodeLog(scores, times, completed, walls, violations)


# ---- trees from files


def _learning_nodes(doc: Any, registry: Any) -> list[Any]:
    found, stack = [], list(doc.trees.values())
    while stack:
        node = stack.pop()
        node_type = registry.get(node.kind)
        if node_type is not None and node_type.learning:
            found.append(node)
        stack.extend(node.children)
    return found


def load_plain_tree(path: str) -> tuple[Any, Any]:
    """The document and compiled blueprint of a tree of normal nodes; ``DiagnosticError``
    for any problem with the file, its scenario or its scenario names (checked without
    building the world: ``compiler.scenario_checks``)."""
    from mdrlbt.compiler import compile_tree
    from mdrlbt.compiler.scenario_checks import missing_scenario, scenario_checks
    from mdrlbt.dsl.loader import has_errors, read_document
    from mdrlbt.node_kinds import default_registry
    from mdrlbt.sim.scenario_catalog import scenario_names

    doc, diagnostics = read_document(path)
    if doc is None or has_errors(diagnostics):
        raise DiagnosticError(diagnostics)
    blueprint = compile_tree(doc)
    learning = _learning_nodes(doc, default_registry())
    if learning:
        raise DiagnosticError(
            [
                Diagnostic(
                    node.pos,
                    f"{node.kind} is a learning node: an untrained tree cannot be evaluated",
                    "train it with 'mdrlbt train' and evaluate its run directory (runs/NAME)",
                    code="eval-learning",
                )
                for node in sorted(learning, key=lambda n: (n.pos.line, n.pos.column))
            ]
        )
    if doc.scenario is None:
        raise DiagnosticError([missing_scenario(doc, scenario_names())])
    problems = scenario_checks(doc)
    if problems:
        raise DiagnosticError(problems)
    return doc, blueprint


@dataclass
class PreparedRun:
    """A world with one tree per copy, ready for ``EvalLoop``."""

    world: Any
    trees: list[Tree]
    loop: EvalLoop
    scenario: str


def prepare(
    path: str,
    envs: int,
    seed: int,
    deterministic: bool = True,
    checkpoint: Path | None = None,
    acting: ActingFactory | None = None,
) -> PreparedRun:
    """Load ``path`` (a tree file, or a training run directory through the trainer's
    ``load_trained`` at its latest checkpoint or ``checkpoint``; its policies act greedily
    unless ``deterministic`` is false, each through ``acting`` when given) and build its
    world of ``envs`` copies."""
    if Path(path).is_dir():
        return _prepare_run_directory(path, envs, seed, deterministic, checkpoint, acting)
    from mdrlbt.compiler.scenario_checks import scenario_task_file
    from mdrlbt.sim.navigator import Navigator
    from mdrlbt.sim.nodes import TreeContext
    from mdrlbt.sim.world import World

    doc, blueprint = load_plain_tree(path)
    world = World(scenario_task_file(doc), envs, seed=seed)
    actions = np.zeros(envs, dtype=np.int64)
    navigator = Navigator(world, actions)
    contexts = [TreeContext(world, i, navigator) for i in range(envs)]

    def make(copy: int) -> Tree:
        context = contexts[copy]
        return blueprint.instantiate(context=context, clock=context.clock)

    trees = [make(i) for i in range(envs)]

    def restart(copies: npt.NDArray[np.intp]) -> None:
        for copy in copies.tolist():
            trees[copy] = make(copy)

    loop = EvalLoop(world, PlainTicker(trees), restart, actions, [navigator])
    return PreparedRun(world, trees, loop, world.config.scenario)


def _prepare_run_directory(
    path: str,
    envs: int,
    seed: int,
    deterministic: bool,
    checkpoint: Path | None,
    acting: ActingFactory | None,
) -> PreparedRun:
    """A trained run: ``mdrlbt.train.load_trained(path, envs, seed)`` is expected to return a
    ``PreparedRun`` whose loop ticks with the learning ``ControlLoop`` (brains frozen)."""
    try:
        trainer = importlib.import_module("mdrlbt.train")
        load_trained = trainer.load_trained
    except (ModuleNotFoundError, AttributeError):
        raise DiagnosticError(
            [
                Diagnostic(
                    SourcePos(path, 1, 1),
                    "evaluating a training run directory is not available in this version",
                    "evaluate a tree file of normal nodes (.yaml or .xml)",
                    code="eval-run",
                )
            ]
        ) from None
    prepared: PreparedRun = load_trained(path, envs, seed, deterministic, checkpoint, acting)
    return prepared


def copies_for(episodes: int, envs: int) -> int:
    """How many copies to step: ``envs``, but never more than there are episodes."""
    return max(1, min(envs, episodes))


def evaluate(
    path: str,
    episodes: int,
    seed: int = 0,
    envs: int = DEFAULT_ENVS,
    on_progress: Callable[[int], None] | None = None,
    first_episode: int = 0,
    deterministic: bool = True,
    acting: ActingFactory | None = None,
) -> tuple[EvalSummary, EpisodeLog]:
    """Evaluate the tree at ``path`` on exactly ``episodes`` episodes, those numbered from
    ``first_episode`` on; a trained run's policies act greedily unless ``deterministic`` is
    false, each through ``acting`` when given."""
    copies = copies_for(episodes, envs)
    run = prepare(path, copies, seed, deterministic, acting=acting)
    log = run.loop.run(episodes, on_progress, first_episode)
    summary = EvalSummary.of(
        log, path, run.scenario, copies, seed, not deterministic, first_episode
    )
    return summary, log
