"""``mdrlbt train --ray``: rollout workers as Ray actors, every brain's learner in the driver.

The driver prepares and runs the training as a local one does (``training.train`` with a
``RolloutCollector`` in place of the local loop): the same learners, run directory,
checkpoints, resuming, metrics.csv and TensorBoard. The ``--envs`` copies are split over
``--workers`` actors of one CPU each; a worker prepares the same tree with its share of the
copies (``run.prepare``: its own ``World`` batch, tree instances and ``EpisodeLoop``),
seeded from (seed, worker index), and its brains act through a ``StagingLearner``: the
policy of the weights the driver sent, every transition the brain closes kept for the
driver, never an update.

One round (``RolloutCollector.collect``):

1. the driver puts every brain's acting weights (``rl.learner_state.acting_state``) into
   Ray's store, once for all workers;
2. every worker loads them and plays control steps of all its copies until one of its PPO
   brains has staged its part of what that brain's rollout buffer lacks (the missing
   transitions over the workers), or, in a tree without PPO brains, for
   ``OFF_POLICY_ROUND_STEPS`` steps of its copies; never past the step the trainer asked
   for (the next log row, checkpoint or the budget);
3. it sends back its transitions (one packed batch per brain), the episodes that ended,
   its steps, the returns of the options that ended and its world's episode count;
4. the driver hands every batch to its brain's learner, in worker order and once
   (``Brain.learn_from``: PPO updates when its buffer is full, so one round makes one
   update; SAC and the option planners take the gradient steps due), each worker's slots
   moved past those of the workers before it, so that trajectories stay apart.

A checkpoint ends every worker's episodes first (``sync``; their last transitions are
learned), as a local run does. A worker that dies in a round is replaced by a new actor
that goes on from the episode count the lost one last reported (its copies start new
episodes) and plays the round again from the same weights; nothing of the lost one's
round is counted, so no step, episode or transition is lost or counted twice (the open
transitions of the episodes it was playing were never sent, and go with it).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mdrlbt.cluster.connection import ClusterError
from mdrlbt.cluster.worker_threads import use_threads
from mdrlbt.rl.transitions import Decision, PackedTransitions, Transitions
from mdrlbt.run.episodes import EpisodeResults
from mdrlbt.run.prepare import PreparedRun

OFF_POLICY_ROUND_STEPS = 1024
"""Control steps (over a worker's copies) of a round when no brain learns on-policy: the
replay buffers' learners then receive new weights' transitions that often."""
ON_POLICY = ("ppo",)
"""Algorithms that learn only from transitions of the weights they were sent."""
REPLACEMENTS_PER_WORKER = 3
"""Workers started in place of lost ones, per worker asked for, before the run gives up."""


def worker_seed(seed: int, index: int) -> int:
    """Worker ``index``'s seed: its episodes and its policies' sampling noise differ from
    every other worker's, and are the same in every run of ``seed``."""
    return int(np.random.SeedSequence([seed, index]).generate_state(1)[0])


def split_copies(n_envs: int, workers: int) -> list[int]:
    """The copies of each worker: ``n_envs`` in nearly equal parts, the first ones larger."""
    base, extra = divmod(n_envs, workers)
    return [base + (1 if index < extra else 0) for index in range(workers)]


def check_workers(workers: int, n_envs: int) -> None:
    """Every worker needs a copy of its own: ``ClusterError`` when there are too few."""
    if workers > n_envs:
        raise ClusterError(
            f"--workers {workers} is more than the {n_envs} copies to share (--envs); "
            f"give at most {n_envs} workers or more copies"
        )


class StagingLearner:
    """A worker brain's learner: acts with ``acting`` (a learner of the brain, loaded with
    the driver's weights every round) and keeps every batch the brain hands it."""

    def __init__(self, acting: Any) -> None:
        self.acting = acting
        self.space = acting.space
        self.steps = 0
        self.batches: list[Transitions] = []
        self.staged = 0

    def act(
        self, obs: np.ndarray, mask: Any = None, deterministic: bool = False, noise: Any = None
    ) -> Decision:
        return self.acting.act(obs, mask, deterministic, noise=noise)

    def record(self, batch: Transitions) -> None:
        # the brain's staged batch is a view of arrays it reuses: keep a copy
        columns = {name: None if v is None else v.copy() for name, v in vars(batch).items()}
        self.batches.append(Transitions(**columns))
        self.staged += len(batch)
        self.steps += len(batch)

    def ready(self) -> bool:
        return False  # the driver's learner updates

    def update(self) -> dict[str, float]:
        raise RuntimeError("a rollout worker's brains do not update")

    def take(self) -> PackedTransitions | None:
        if not self.batches:
            return None
        packed = PackedTransitions.of(self.batches, self.space.size)
        self.batches, self.staged = [], 0
        return packed


@dataclass(frozen=True)
class TrainTarget:
    """What every worker prepares: the tree and task files (absolute) and the run's budget."""

    tree: str
    task_file: str
    budget: int


@dataclass
class RoundResult:
    """What a worker played in one round."""

    steps: int
    """Control steps summed over its copies."""
    world: dict[str, int]
    """Its world's random state (the episode count) at the end of the round."""
    transitions: dict[str, PackedTransitions] = field(default_factory=dict)
    returns: dict[str, tuple[float, int]] = field(default_factory=dict)
    """Per brain, the sum and count of the returns of the options that ended."""
    episodes: EpisodeResults | None = None

    @property
    def nbytes(self) -> int:
        return sum(packed.nbytes for packed in self.transitions.values())


class RolloutWorker:
    """A rollout worker (made as a Ray actor): its copies, trees and brains, acting from
    the driver's weights."""

    def __init__(self, target: TrainTarget, copies: int, seed: int) -> None:
        use_threads(1)
        from mdrlbt.run.prepare import Learning, prepare

        learning = Learning(target.budget, elsewhere=True)
        self.run = prepare(target.tree, copies, seed, task_file=target.task_file, brains=learning)
        self.staging: dict[str, StagingLearner] = {}
        for name, brain in self.run.brains.items():
            self.staging[name] = StagingLearner(brain.learner)
            brain.learner = self.staging[name]

    def pid(self) -> int:
        import os

        return os.getpid()

    def start(self, world: dict[str, int] | None) -> dict[str, int]:
        """Go on from ``world`` (a random state this worker's index reported) when given:
        every copy starts a new episode. Returns the world's random state."""
        if world is not None:
            self.run.world.set_random_state(world)
            self.run.loop.begin_episodes(np.arange(self.run.world.n_envs))
        return self.run.world.random_state()

    def collect(
        self, weights: dict[str, dict[str, Any]], max_steps: int, shares: dict[str, int]
    ) -> RoundResult:
        """Up to ``max_steps`` control steps of every copy from ``weights``, fewer once a
        brain named in ``shares`` has staged its share of transitions."""
        from mdrlbt.rl.learner_state import load_acting_state

        for name, state in weights.items():
            load_acting_state(self.staging[name].acting, state)
        loop = self.run.loop
        before = loop.total_steps
        ended = []
        for _ in range(max_steps):
            results = loop.step()
            if results is not None:
                ended.append(results)
            if shares:
                if any(self.staging[name].staged >= share for name, share in shares.items()):
                    break
            elif loop.total_steps - before >= OFF_POLICY_ROUND_STEPS:
                break
        return self._result(loop.total_steps - before, ended)

    def sync(self) -> RoundResult:
        """End every running episode (its transitions staged) and start new ones."""
        everyone = np.arange(self.run.world.n_envs)
        self.run.loop.end_episodes(everyone)
        result = self._result(0, [])
        self.run.loop.begin_episodes(everyone)
        return result

    def _result(self, steps: int, ended: list[EpisodeResults]) -> RoundResult:
        result = RoundResult(steps, self.run.world.random_state())
        for name, brain in self.run.brains.items():
            brain.flush()  # what a brain without requests in the last step still stages
            packed = self.staging[name].take()
            if packed is not None:
                result.transitions[name] = packed
            result.returns[name] = brain.transitions.take_returns()
        if ended:
            result.episodes = EpisodeResults(
                *(np.concatenate([getattr(e, name) for e in ended]) for name in _EPISODE_FIELDS)
            )
        return result


_EPISODE_FIELDS = ("copies", "scores", "times", "succeeded", "timed_out")

RoundWatch = Callable[["RolloutCollector", list[RoundResult]], None]
"""Told of every round the driver learned from (the workers' results, in worker order)."""
SubmitWatch = Callable[["RolloutCollector"], None]
"""Told when a round's work has been handed to the workers."""


class RolloutCollector:
    """The training's ``Collector`` on a cluster: ``workers`` rollout actors feeding the
    learners of ``prepared`` (the driver's run)."""

    def __init__(
        self,
        ray: Any,
        prepared: PreparedRun,
        workers: int,
        on_round: RoundWatch | None = None,
        on_submitted: SubmitWatch | None = None,
    ) -> None:
        n_envs = prepared.sim.n_envs
        check_workers(workers, n_envs)
        self.ray = ray
        self.prepared = prepared
        self.brains = prepared.brains
        # absolute: the workers' current folder is not the driver's
        tree = str(Path(prepared.doc.path).resolve())
        task_file = str(prepared.sim.world.task.path.resolve())
        self.target = TrainTarget(tree, task_file, int(prepared.budget or 0))
        self.copies = split_copies(n_envs, workers)
        firsts = np.cumsum([0, *self.copies[:-1]]).tolist()
        # a worker's slot s is the driver's slot s + offset: the same tree in every copy
        # gives every copy the same number of slots of a brain
        self.slot_offsets = {
            name: [first * (brain.slot_count // n_envs) for first in firsts]
            for name, brain in self.brains.items()
        }
        self.first_copies = firsts
        seed = prepared.world.seed  # the run's (a resumed run's from its config)
        self.seeds = [worker_seed(seed, index) for index in range(workers)]
        self.config: dict[str, Any] = {"workers": workers}
        self.total_steps = 0
        self.replacements = 0
        self.on_round = on_round
        self.on_submitted = on_submitted
        self._actor = ray.remote(num_cpus=1, max_restarts=0)(RolloutWorker)
        self.workers = [self._start(index) for index in range(workers)]
        self.world_states: list[dict[str, int]] = ray.get(
            [worker.start.remote(None) for worker in self.workers]
        )
        self.pids: list[int] = ray.get([worker.pid.remote() for worker in self.workers])
        """Each worker's process id, by worker index (replacements take the lost one's)."""

    def _start(self, index: int) -> Any:
        return self._actor.remote(self.target, self.copies[index], self.seeds[index])

    # -- the trainer's Collector -----------------------------------------------------------
    def collect(self, until: int) -> list[EpisodeResults]:
        total_copies = sum(self.copies)
        max_steps = max(1, math.ceil((until - self.total_steps) / total_copies))
        shares = self._shares()
        weights = self.ray.put(self._weights())
        return self._learn(
            self._round(lambda worker: worker.collect.remote(weights, max_steps, shares))
        )

    def sync(self) -> dict[str, Any]:
        self._learn(self._round(lambda worker: worker.sync.remote()))
        return {"world": self.prepared.world.random_state(), "workers": list(self.world_states)}

    def restore(self, state: dict[str, Any]) -> None:
        self.total_steps = int(state["steps"])
        saved = state.get("workers")
        if isinstance(saved, list) and len(saved) == len(self.workers):
            self.world_states = list(saved)
            self.ray.get(
                [worker.start.remote(s) for worker, s in zip(self.workers, saved, strict=True)]
            )

    def close(self) -> None:
        for worker in self.workers:
            self.ray.kill(worker)

    # -- one round -------------------------------------------------------------------------
    def _shares(self) -> dict[str, int]:
        """Per PPO brain that learns, the transitions each worker should bring this round:
        what its buffer lacks, over the workers."""
        shares = {}
        for name, brain in self.brains.items():
            if brain.settings.algorithm in ON_POLICY and brain.learning:
                buffer = brain.learner.buffer  # type: ignore[union-attr]
                missing = max(buffer.buffer_size - buffer.size, 1)
                shares[name] = math.ceil(missing / len(self.workers))
        return shares

    def _weights(self) -> dict[str, dict[str, Any]]:
        from mdrlbt.rl.learner_state import acting_state

        # acting_state reads the parameters an update in flight (overlap_updates) writes
        for brain in self.brains.values():
            brain.finish_update()
        return {name: acting_state(brain.learner) for name, brain in self.brains.items()}

    def _round(self, call: Callable[[Any], Any]) -> list[RoundResult]:
        """``call`` on every worker; a worker lost on the way is replaced and called again."""
        from ray.exceptions import RayActorError, RayTaskError

        running = {call(worker): index for index, worker in enumerate(self.workers)}
        if self.on_submitted is not None:
            self.on_submitted(self)
        results: list[RoundResult | None] = [None] * len(self.workers)
        while running:
            ready, _ = self.ray.wait(list(running), num_returns=1)
            index = running.pop(ready[0])
            try:
                results[index] = self.ray.get(ready[0])
            except RayActorError:
                self._replace(index)
                running[call(self.workers[index])] = index
            except RayTaskError as error:
                raise error.as_instanceof_cause() from None
        return [result for result in results if result is not None]

    def _replace(self, index: int) -> None:
        if self.replacements >= REPLACEMENTS_PER_WORKER * len(self.workers):
            raise ClusterError(
                f"{self.replacements} rollout workers were lost; giving up (is a node of the "
                "cluster failing?); resume the run from its last checkpoint with --resume"
            )
        self.replacements += 1
        worker = self.workers[index] = self._start(index)
        self.ray.get(worker.start.remote(self.world_states[index]))
        self.pids[index] = self.ray.get(worker.pid.remote())

    def _learn(self, results: list[RoundResult]) -> list[EpisodeResults]:
        """Every worker's transitions to the learners (in worker order, once each); the
        episodes that ended."""
        ended = []
        for index, result in enumerate(results):
            self.world_states[index] = result.world
            self.total_steps += result.steps
            for name, packed in result.transitions.items():
                brain = self.brains[name]
                for batch in packed.batches(self.slot_offsets[name][index]):
                    brain.learn_from(batch)
            for name, (total, count) in result.returns.items():
                self.brains[name].transitions.add_returns(total, count)
            if result.episodes is not None:
                episodes = result.episodes
                copies = episodes.copies + self.first_copies[index]
                ended.append(
                    EpisodeResults(copies, *(getattr(episodes, n) for n in _EPISODE_FIELDS[1:]))
                )
        if self.on_round is not None:
            self.on_round(self, results)
        return ended


def collector_on(
    ray: Any,
    workers: int,
    on_round: RoundWatch | None = None,
    on_submitted: SubmitWatch | None = None,
) -> Callable[[PreparedRun], RolloutCollector]:
    """What ``training.train`` takes as its ``collector``: ``workers`` rollout actors."""

    def make(prepared: PreparedRun) -> RolloutCollector:
        return RolloutCollector(ray, prepared, workers, on_round, on_submitted)

    return make
