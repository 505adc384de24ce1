"""``train``: compile a tree, run ``n_envs`` copies of its scenario, train its brains.

Loop (one control step of all copies per iteration, ``run.episodes.EpisodeLoop.step``): tick
the trees, answer the decision requests in one batch per brain, step the world, route the
rewards, restart the copies whose episode ended; brains update as soon as their buffers are
ready (PPO: ``buffer_size`` transitions; SAC: every ``steps_per_update``). ``steps`` count
control steps summed over copies, like ML-Agents' step counter.

Checkpoints are synchronization points: every running episode is ended (truncated, so the
learners bootstrap), the updates in flight (``overlap_updates``) are waited for, and every
copy restarts after the checkpoint is written. A resumed run restores the learners (weights,
optimizers, normalizers, counters, random state, rollout buffer) and the world's episode
count (its only random state), then restarts every copy, so it continues exactly as the
uninterrupted run continued after that checkpoint (a replay buffer is restored only with
``save_replay_buffer``). Ctrl-C is caught between steps and writes a checkpoint.

Where the transitions come from is a ``Collector``: this process's episode loop
(``LocalCollector``, one control step per call), or rollout workers on a Ray cluster
(``mdrlbt.cluster.ray_training``), whose transitions reach the same learners. The rest of a
run (its directory, checkpoints, resuming, metrics) is the same for both.
"""

from __future__ import annotations

import signal
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from mdrlbt.learning.brains import Brain
from mdrlbt.learning.checkpoints import (
    checkpoint_path,
    read_checkpoint,
    restore_brains,
    save_checkpoint,
    trainer_state,
)
from mdrlbt.package_data import trees_dir
from mdrlbt.rl.errors import CheckpointError
from mdrlbt.run.budget import budget_warnings
from mdrlbt.run.episodes import EpisodeLoop, EpisodeResults
from mdrlbt.run.prepare import Learning, PreparedRun, prepare
from mdrlbt.training.hints import BrainColumns, HintWatch
from mdrlbt.training.init_from import initialise, parse_init_from
from mdrlbt.training.metrics import EpisodeTally, MetricsLog, diagnostics_of, headline_of
from mdrlbt.training.run_dir import (
    RunDirError,
    check_new_run_dir,
    clear_run_dir,
    make_run_dir,
    read_config,
    resume_checkpoint,
    run_task_file,
    supersede_later_checkpoints,
    training_lock,
    write_config,
)
from mdrlbt.training.truncate import truncate_metrics

DEFAULT_TREE = trees_dir() / "exp1_bt_ppo.yaml"
DEFAULT_N_ENVS = 32
DEFAULT_CHECKPOINT_EVERY = 100_000
DEFAULT_LOG_EVERY = 10_000
SYNC_EPISODES = 10
"""Episode lengths each copy runs at least between two checkpoints (by default)."""


@dataclass(frozen=True)
class BrainProgress:
    """One brain at a log row: transitions it has seen, mean return of the node options that
    ended since the last row (NaN when none did), its updates so far, and the two diagnostics
    that matter most for its algorithm (``metrics.HEADLINE``) as (name, value) pairs."""

    name: str
    steps: int
    reward_mean: float
    updates: int
    headline: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class Progress:
    """The run at a log row: control steps of all copies, episodes finished in total, mean
    score and time of the episodes since the last row (NaN when none finished)."""

    steps: int
    total_steps: int
    episodes: int
    score_mean: float
    time_mean: float
    steps_per_second: float
    brains: tuple[BrainProgress, ...] = ()
    hints: tuple[str, ...] = ()
    """Hints due at this row (``hints.HintWatch``): brains that have not improved yet."""


@dataclass(frozen=True)
class RunResult:
    run_dir: Path
    steps: int
    episodes: int
    checkpoint: Path
    interrupted: bool
    last_metrics: dict[str, float]


class Collector(Protocol):
    """Plays the run's copies and hands every closed transition to the run's learners (the
    brains of the ``PreparedRun`` it was made for); counts the control steps."""

    total_steps: int
    """Control steps summed over every copy, as ``EpisodeLoop.total_steps``."""
    config: dict[str, Any]
    """What the run's config.json records besides (a cluster run's workers)."""

    def collect(self, until: int) -> list[EpisodeResults]:
        """Control steps of every copy, at most until ``total_steps`` reaches ``until``
        (it may pass it by less than one step of every copy); the episodes that ended."""
        ...

    def sync(self) -> dict[str, Any]:
        """A checkpoint: end every running episode (truncated; the transitions go to the
        learners) and restart every copy; returns what the checkpoint keeps of the worlds."""
        ...

    def restore(self, state: dict[str, Any]) -> None:
        """Go on from a checkpoint's trainer state (its steps and worlds); every copy starts
        a new episode."""
        ...

    def close(self) -> None: ...


class LocalCollector:
    """The run's own episode loop, one control step of every copy per ``collect``."""

    def __init__(self, prepared: PreparedRun) -> None:
        self.loop: EpisodeLoop = prepared.loop
        self.world = prepared.world
        self.config: dict[str, Any] = {}

    @property
    def total_steps(self) -> int:
        return self.loop.total_steps

    def collect(self, until: int) -> list[EpisodeResults]:
        results = self.loop.step()
        return [] if results is None else [results]

    def sync(self) -> dict[str, Any]:
        everyone = np.arange(self.world.n_envs)
        self.loop.end_episodes(everyone)
        state = {"world": self.world.random_state()}
        self.loop.begin_episodes(everyone)
        return state

    def restore(self, state: dict[str, Any]) -> None:
        self.world.set_random_state(state["world"])
        self.loop.total_steps = int(state["steps"])
        self.loop.begin_episodes(np.arange(self.world.n_envs))

    def close(self) -> None:
        pass


CollectorFactory = Callable[[PreparedRun], Collector]


class _Stop:
    requested = False


@contextmanager
def _catch_interrupt() -> Iterator[_Stop]:
    """Turn Ctrl-C into a flag the loop checks between steps (only in the main thread)."""
    stop = _Stop()

    def request(signum: int, frame: object) -> None:
        stop.requested = True

    try:
        previous = signal.signal(signal.SIGINT, request)
    except ValueError:
        yield stop
        return
    try:
        yield stop
    finally:
        signal.signal(signal.SIGINT, previous)


def train(
    tree_path: str | Path | None,
    steps: int | None,
    run_dir: str | Path,
    seed: int = 0,
    n_envs: int = DEFAULT_N_ENVS,
    resume: bool = False,
    force: bool = False,
    init_from: str | Path | Sequence[str | Path] | None = None,
    progress: Callable[[Progress], None] | None = None,
    checkpoint_every: int | None = None,
    log_every: int = DEFAULT_LOG_EVERY,
    checkpoint: str | None = None,
    notice: Callable[[str], None] | None = None,
    warn_budget: bool | None = None,
    collector: CollectorFactory = LocalCollector,
) -> RunResult:
    """Train until ``steps`` total control steps (a resumed run counts its earlier steps);
    ``None``: the run's own budget when resuming, else the largest ``max_steps`` a brain
    sets, as ML-Agents trains. Brains whose tree leaves ``max_steps`` unset follow the budget.

    ``checkpoint_every`` defaults to ``DEFAULT_CHECKPOINT_EVERY`` or, with many copies, to
    enough steps for every copy to run ``SYNC_EPISODES`` episodes in between (a checkpoint
    ends every running episode).

    Resuming takes the tree copy, seed and ``n_envs`` from the run directory and continues
    from its latest checkpoint (or ``checkpoint``: a step or a file among the run's). Lines
    for the user (where brains start from, budget warnings, superseded checkpoints) go to
    ``notice``; budget warnings only when ``warn_budget`` (default: ``steps`` was given).
    ``collector`` makes what plays the copies (default: this process's episode loop).
    Raises ``DiagnosticError`` for a bad tree, ``RunDirError`` for a run directory that
    cannot be used, ``CheckpointError`` for a checkpoint that cannot be read.
    """
    run_dir = Path(run_dir)
    say = notice if notice is not None else (lambda line: None)
    sources = [parse_init_from(s) for s in _as_list(init_from)]
    resume_from: Path | None = None
    task_file = None
    if resume:
        config = read_config(run_dir)
        task_file = run_task_file(config)
        own_tree = run_dir / config["tree_file"]
        if tree_path is not None:
            _same_tree(Path(tree_path), own_tree)
        tree_path, seed, n_envs = own_tree, config["seed"], config["n_envs"]
        checkpoint_every, log_every = config["checkpoint_every"], config["log_every"]
        resume_from = resume_checkpoint(run_dir, checkpoint)
        if steps is None:
            steps = config.get("steps")
    tree_path = Path(tree_path) if tree_path is not None else DEFAULT_TREE
    replace_old = False if resume else check_new_run_dir(run_dir, force, tree_path)
    prepared = prepare(tree_path, n_envs, seed, task_file=task_file, brains=Learning(steps))
    if warn_budget is None:
        warn_budget = steps is not None and not resume
    assert prepared.budget is not None
    steps = prepared.budget
    if warn_budget:
        for line in budget_warnings(prepared.specs, steps):
            say(line)
    if checkpoint_every is None:
        # every sync point cuts the copies' episodes short: let each run ~10 full episodes
        episode_steps = prepared.sim.max_episode_steps() * n_envs
        checkpoint_every = max(DEFAULT_CHECKPOINT_EVERY, SYNC_EPISODES * episode_steps)
    playing = collector(prepared)
    try:
        if not resume:  # the brains' sources are read before the run directory is touched
            for line in initialise(prepared.brains, tree_path, sources):
                say(line)
        with training_lock(run_dir):
            # checked again under the lock: another training may have changed the folder
            if resume:
                resume_from = resume_checkpoint(run_dir, checkpoint)
            else:
                replace_old = check_new_run_dir(run_dir, force, tree_path)
            plan = _Plan(run_dir, steps, checkpoint_every, log_every, seed, n_envs, tree_path,
                         resume_from, replace_old)  # fmt: skip
            return _run(prepared, playing, plan, say, progress)
    finally:
        playing.close()


@dataclass(frozen=True)
class _Plan:
    """What ``train`` settled before the run starts: where, how long, how often, from what."""

    run_dir: Path
    steps: int
    checkpoint_every: int
    log_every: int
    seed: int
    n_envs: int
    tree_path: Path
    resume_from: Path | None
    """The checkpoint a resumed run continues from; ``None`` for a new run."""
    replace_old: bool
    """``--force`` on an earlier run: clear it (the brains' sources are read by then)."""


def _start(
    prepared: PreparedRun, collector: Collector, plan: _Plan, say: Callable[[str], None]
) -> int:
    """Resume the run from its checkpoint, or set up its directory; the episodes so far."""
    run_dir = plan.run_dir
    if plan.resume_from is None:
        if plan.replace_old:
            clear_run_dir(run_dir)
        make_run_dir(run_dir)
        config = _config(prepared, plan.seed, plan.n_envs, plan.checkpoint_every, plan.log_every)
        write_config(run_dir, plan.tree_path, {**config, **collector.config, "steps": plan.steps})
        return 0
    episodes = _resume(prepared, collector, plan.resume_from)
    if collector.total_steps >= plan.steps:
        raise RunDirError(
            f"{run_dir} has already trained {collector.total_steps} steps; pass --steps "
            f"above {collector.total_steps} to train it further"
        )
    for moved in supersede_later_checkpoints(run_dir, collector.total_steps):
        say(f"resume: later checkpoint moved to {moved}")
    truncate_metrics(run_dir, collector.total_steps)
    return episodes


def _run(
    prepared: PreparedRun,
    collector: Collector,
    plan: _Plan,
    say: Callable[[str], None],
    progress: Callable[[Progress], None] | None,
) -> RunResult:
    """The run itself: start or resume it, collect and learn until ``plan.steps``, logging
    and writing checkpoints on the way."""
    episodes = _start(prepared, collector, plan, say)
    run_dir, steps = plan.run_dir, plan.steps
    metrics = MetricsLog(
        run_dir, list(prepared.brains.values()), plan.resume_from is not None,
        collector.total_steps,
    )  # fmt: skip
    tally = EpisodeTally(total=episodes)
    columns = [_columns(brain) for brain in metrics.brains]
    watch = HintWatch(columns, steps, collector.total_steps, metrics.history)

    def log() -> dict[str, float]:
        row = metrics.write(collector.total_steps, tally)
        hints = watch.observe(row)
        metrics.write_hints(collector.total_steps, hints)
        if progress is not None:
            progress(_progress(row, steps, metrics.brains, hints))
        return row

    next_log = (collector.total_steps // plan.log_every + 1) * plan.log_every
    every = plan.checkpoint_every
    next_checkpoint = (collector.total_steps // every + 1) * every
    row: dict[str, float] = {}
    last: Path | None = None
    started = collector.total_steps
    with _catch_interrupt() as stop:
        while collector.total_steps < steps and not stop.requested:
            for results in collector.collect(min(next_log, next_checkpoint, steps)):
                tally.add(results)
            if collector.total_steps >= next_log:
                next_log += plan.log_every
                row = log()
            if collector.total_steps >= next_checkpoint:
                next_checkpoint += every
                last = _checkpoint(prepared, collector, run_dir, tally.total)
    _finish_updates(prepared.brains)  # the last row counts the statistics of every update
    logged = row["steps"] if row else started
    if collector.total_steps > logged:
        row = log()
    if last is None or last != checkpoint_path(run_dir, collector.total_steps):
        last = _checkpoint(prepared, collector, run_dir, tally.total)
    metrics.close()
    return RunResult(run_dir, collector.total_steps, tally.total, last, stop.requested, row)


def _progress(row: dict[str, float], total: int, brains: list[Brain], hints: list[str]) -> Progress:
    return Progress(
        int(row["steps"]),
        total,
        int(row["episodes"]),
        row["score_mean"],
        row["time_mean"],
        row["steps_per_second"],
        tuple(
            BrainProgress(
                brain.name,
                int(row[f"steps_{brain.name}"]),
                row[f"reward_{brain.name}"],
                int(row[f"updates_{brain.name}"]),
                tuple((name, row[f"{name}_{brain.name}"]) for name in headline_of(brain)),
            )
            for brain in brains
        ),
        tuple(hints),
    )


def _columns(brain: Brain) -> BrainColumns:
    settings = brain.settings
    normalize = settings.network_settings.normalize
    return BrainColumns(brain.name, settings.algorithm, diagnostics_of(brain), normalize)


def _config(prepared: PreparedRun, seed: int, n_envs: int, every: int, log: int) -> dict:
    return {
        "scenario": prepared.doc.scenario,
        # absolute: the run's copy of the tree lies elsewhere than the tree it names it from
        "scenario_file": str(prepared.sim.world.task.path.resolve()),
        "seed": seed,
        "n_envs": n_envs,
        "checkpoint_every": every,
        "log_every": log,
        "brains": {
            spec.name: {
                "kind": str(spec.kind),
                "observation_size": spec.world_obs_size,
                "action_size": spec.space.size,
                "settings": spec.settings.model_dump(mode="json"),
            }
            for spec in prepared.specs
        },
    }


def _checkpoint(prepared: PreparedRun, collector: Collector, run_dir: Path, episodes: int) -> Path:
    steps = collector.total_steps
    state = {"steps": steps, "episodes": episodes, **collector.sync()}
    _finish_updates(prepared.brains)
    path = checkpoint_path(run_dir, steps)
    save_checkpoint(path, prepared.brains, state)
    return path


def _finish_updates(brains: dict[str, Brain]) -> None:
    """Wait for the updates in flight (``overlap_updates``): a checkpoint then holds every
    brain as its last update left it, with an empty spare buffer, which is what a resumed
    run starts from too."""
    for brain in brains.values():
        brain.finish_update()


def _resume(prepared: PreparedRun, collector: Collector, path: Path) -> int:
    payload = read_checkpoint(path)
    restore_brains(payload, prepared.brains, path, with_buffers=True)
    state = trainer_state(payload)
    if "world" not in state and "world_rng" in state:
        raise CheckpointError(
            path, "was written before episodes were seeded one by one; train the run afresh"
        )
    try:
        collector.restore(state)
    except (KeyError, TypeError, ValueError):
        raise CheckpointError(path, "has no trainer state (it was not written by train)") from None
    return int(state.get("episodes", 0))


def _same_tree(given: Path, own: Path) -> None:
    """A TREE given to ``--resume`` must be the tree the run trains (its copy in the run)."""
    try:
        same = given.read_bytes() == own.read_bytes()
    except OSError as error:
        raise RunDirError(
            f"cannot compare {given} with the run's copy {own}: {error.strerror}"
        ) from None
    if not same:
        raise RunDirError(
            f"{given} differs from the run's copy {own}: a resumed run trains the tree it "
            "started with (leave out TREE to resume, or start a new run for the changed tree)"
        )


def _as_list(init_from: str | Path | Sequence[str | Path] | None) -> list[str | Path]:
    if init_from is None:
        return []
    if isinstance(init_from, (str, Path)):
        return [init_from]
    return list(init_from)
