"""``mdrlbt eval --ray``: an evaluation's episodes in shards over worker actors.

Episodes are seeded by their index (``sim.episode_seeds``) and their results do not depend
on how many copies play them, so the episodes ``0..E-1`` cut into consecutive shards, each
played by ``EpisodeLoop.run(count, first_episode=first)`` in some worker's own world, and
put back in index order give every episode exactly as the local run does.

Each worker is an actor of one CPU (one MuJoCo thread, one torch thread) that prepares the
run once per copy count and plays the shards it is handed, one at a time. A worker that dies
loses only the shard it was playing: a replacement actor is started and the shard is played
again from its first episode, so no episode is lost or counted twice.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from mdrlbt.cluster.connection import ClusterError
from mdrlbt.cluster.worker_threads import use_threads
from mdrlbt.evaluation import copies_for
from mdrlbt.run.episodes import EpisodeLog

SHARDS_PER_WORKER = 2
"""Shards per worker: few, so that each plays many copies at once; more than one, so that a
lost worker costs a part of its share."""
REPLACEMENTS_PER_WORKER = 3
"""Workers started in place of lost ones, per worker asked for, before the run gives up."""


@dataclass(frozen=True)
class EvalTarget:
    """What every worker evaluates: ``evaluation.prepare``'s arguments."""

    path: str
    seed: int
    envs: int
    deterministic: bool = True
    checkpoint: str | None = None
    onnx: bool = False
    exported: bool = False
    """``path`` is a folder ``mdrlbt export`` wrote (its brains run in onnxruntime)."""


def shards(episodes: int, count: int) -> list[tuple[int, int]]:
    """``(first episode, episodes)`` of ``count`` consecutive blocks of nearly equal size
    (none empty)."""
    count = max(1, min(count, episodes))
    edges = [index * episodes // count for index in range(count + 1)]
    return [(edges[i], edges[i + 1] - edges[i]) for i in range(count)]


def merge_logs(logs: list[EpisodeLog]) -> EpisodeLog:
    """Consecutive shards' logs as one, in episode order."""
    columns = [f.name for f in fields(EpisodeLog)]
    return EpisodeLog(*(np.concatenate([getattr(log, name) for log in logs]) for name in columns))


class ShardEvaluator:
    """A worker: plays shards of one evaluation in its own world (made as a Ray actor)."""

    def __init__(self, target: EvalTarget, sim_threads: int) -> None:
        use_threads(sim_threads)
        self.target = target
        self._runs: dict[int, Any] = {}

    def pid(self) -> int:
        return os.getpid()

    def play(self, first: int, count: int) -> tuple[str, EpisodeLog]:
        """Episodes ``first`` to ``first + count - 1``: the scenario's name and their log."""
        copies = copies_for(count, self.target.envs)
        run = self._runs.get(copies)
        if run is None:
            run = self._runs[copies] = self._prepare(copies)
        return run.scenario, run.loop.run(count, first_episode=first)

    def _prepare(self, copies: int) -> Any:
        from pathlib import Path

        from mdrlbt.evaluation import prepare

        target = self.target
        if target.exported:
            from mdrlbt.export.onnx_backend import prepare_exported

            return prepare_exported(target.path, copies, target.seed, target.deterministic)
        acting = None
        if target.onnx:
            from mdrlbt.export.onnx_backend import onnx_acting

            acting = onnx_acting(target.path)
        checkpoint = None if target.checkpoint is None else Path(target.checkpoint)
        return prepare(
            target.path, copies, target.seed, target.deterministic, checkpoint, acting=acting
        )


ShardDone = Callable[[int, int], None]
"""Told of each shard as it comes back: (shard index, episodes finished so far)."""


class WorkerPool:
    """``workers`` shard evaluators on the cluster, replaced when they die."""

    def __init__(self, ray: Any, target: EvalTarget, workers: int) -> None:
        self.ray = ray
        self.target = target
        self._actor = ray.remote(num_cpus=1, max_restarts=0)(ShardEvaluator)
        self.workers = [self._start() for _ in range(workers)]
        self.pids = ray.get([worker.pid.remote() for worker in self.workers])
        """Each worker's process id, by worker index (replacements take the lost one's)."""
        self.replacements = 0

    def _start(self) -> Any:
        return self._actor.remote(self.target, 1)

    def replace(self, index: int, limit: int) -> None:
        if self.replacements >= limit:
            raise ClusterError(
                f"{self.replacements} evaluation workers were lost; giving up (is a node of "
                "the cluster failing?)"
            )
        self.replacements += 1
        self.workers[index] = self._start()
        self.pids[index] = self.ray.get(self.workers[index].pid.remote())

    def close(self) -> None:
        for worker in self.workers:
            self.ray.kill(worker)


def evaluate_on_ray(
    ray: Any,
    target: EvalTarget,
    episodes: int,
    workers: int,
    on_progress: Callable[[int], None] | None = None,
    on_shard: Callable[[WorkerPool, int], None] | None = None,
    pool: WorkerPool | None = None,
) -> tuple[str, EpisodeLog]:
    """Play episodes ``0..episodes-1`` of ``target`` over ``workers`` actors; returns the
    scenario's name and the merged log (every episode once, in index order).
    ``on_shard(pool, index)`` is told of each shard as it comes back. The actors are started
    for the call and stopped after it, unless ``pool`` (of ``target``) is given."""
    from ray.exceptions import RayActorError, RayTaskError

    blocks = shards(episodes, workers * SHARDS_PER_WORKER)
    own_pool = pool is None
    if pool is None:
        pool = WorkerPool(ray, target, min(workers, len(blocks)))
    pending = list(range(len(blocks)))
    running: dict[Any, tuple[int, int]] = {}  # result ref -> (shard, worker index)
    logs: dict[int, EpisodeLog] = {}
    scenario = ""
    done = 0
    try:
        idle = list(range(len(pool.workers)))
        while pending or running:
            while pending and idle:
                shard, worker = pending.pop(0), idle.pop(0)
                ref = pool.workers[worker].play.remote(*blocks[shard])
                running[ref] = (shard, worker)
            ready, _ = ray.wait(list(running), num_returns=1)
            shard, worker = running.pop(ready[0])
            try:
                scenario, logs[shard] = ray.get(ready[0])
            except RayActorError:
                pool.replace(worker, REPLACEMENTS_PER_WORKER * workers)
                pending.insert(0, shard)
                idle.append(worker)
                continue
            except RayTaskError as error:
                raise error.as_instanceof_cause() from None
            idle.append(worker)
            done += blocks[shard][1]
            if on_progress is not None:
                on_progress(done)
            if on_shard is not None:
                on_shard(pool, shard)
    finally:
        if own_pool:
            pool.close()
    return scenario, merge_logs([logs[index] for index in range(len(blocks))])
