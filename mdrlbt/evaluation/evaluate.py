"""Evaluation: run a tree in many copies of its scenario for an exact number of episodes.

``prepare`` makes the run (``run.prepare``): a tree file of normal nodes as written, or a
training run directory whose brains act from a checkpoint. ``evaluate`` plays exactly the
episodes asked for with ``EpisodeLoop.run`` (every episode to its end, each drawn from
(seed, episode index), results by episode index: see ``run.episodes``) and sums them up as
an ``EvalSummary``: mean, std, min, max and 95 % intervals of score and time.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from mdrlbt.dsl.diagnostics import Diagnostic
from mdrlbt.dsl.model import TreeDocument
from mdrlbt.run.episodes import EpisodeLog
from mdrlbt.run.prepare import ActingFactory, PreparedRun
from mdrlbt.run.prepare import prepare as run_prepare

DEFAULT_ENVS = 256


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


def untrained_learning_nodes(doc: TreeDocument) -> list[Diagnostic]:
    """A tree file is evaluated as written: its learning nodes would have nothing to act
    from (their run directory has the trained brains)."""
    from mdrlbt.node_kinds import default_registry

    registry = default_registry()
    found = [
        node
        for node in doc.walk()
        if (node_type := registry.get(node.kind)) is not None and node_type.learning
    ]
    return [
        Diagnostic(
            node.pos,
            f"{node.kind} is a learning node: an untrained tree cannot be evaluated",
            "train it with 'mdrlbt train' and evaluate its run directory (runs/NAME)",
            code="eval-learning",
        )
        for node in sorted(found, key=lambda n: (n.pos.line, n.pos.column))
    ]


def prepare(
    path: str,
    envs: int,
    seed: int,
    deterministic: bool = True,
    checkpoint: Path | None = None,
    acting: ActingFactory | None = None,
) -> PreparedRun:
    """``path`` in a world of ``envs`` copies, ready for ``loop.run``: a tree file of normal
    nodes as written, or a training run directory with its brains acting from its latest
    checkpoint (or ``checkpoint``), greedy unless ``deterministic`` is false, each through
    ``acting`` when given."""
    if Path(path).is_dir():
        from mdrlbt.evaluation.trained import load_run

        return load_run(path, checkpoint).prepare(envs, seed, deterministic, acting)
    return run_prepare(path, envs, seed, brains=None, checks=(untrained_learning_nodes,))


def record(
    run: PreparedRun,
    count: int,
    source: str,
    seed: int,
    stochastic: bool = False,
    checkpoint: str = "",
    first_episode: int = 0,
) -> Any:
    """Record episodes ``first_episode`` to ``first_episode + count - 1`` of the next
    ``run.loop.run``; the returned ``EpisodeRecorder`` gives them as ``recording()``."""
    from mdrlbt.learning.transitions import EVENTS
    from mdrlbt.recording.episode_recorder import EpisodeRecorder

    recorder = EpisodeRecorder(
        count, first_episode, run.world, run.loop.trees, list(run.brains.values()),
        run.sim.signal_totals, EVENTS, run.doc, source, seed, stochastic, checkpoint,
    )  # fmt: skip
    run.loop.recorder = recorder
    return recorder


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
