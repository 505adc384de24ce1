"""Randomness per episode: everything random in an episode comes from (seed, episode index).

A world numbers the episodes it starts 0, 1, 2... (copies reset together take the next
numbers in copy order). Episode ``i`` of seed ``s`` draws its placement, which objects are
present, the agent's heading and the movers' headings from ``episode_rng(s, i, PLACEMENT)``,
and the movers' random turns from ``episode_rng(s, i, MOTION)``; a stochastic evaluation
samples the policies' actions from ``episode_rng(s, i, ACTIONS, brain)``. So an episode is
the same whichever copy runs it and however many copies run at once: ``mdrlbt eval`` with
``--envs 1`` or ``--envs 64`` plays the same episodes, and two trees evaluated with one seed
meet the same placements (their differences are paired).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np
import numpy.typing as npt

PLACEMENT = 0
MOTION = 1
ACTIONS = 2


def episode_rng(seed: int, episode: int, purpose: int, *more: int) -> np.random.Generator:
    """The generator of one purpose in one episode (``seed`` and ``episode`` are >= 0)."""
    return np.random.default_rng(np.random.SeedSequence([seed, episode, purpose, *more]))


class CopyStreams:
    """One generator per copy, each restarted for the episode its copy begins.

    ``normal(copies, width)`` / ``uniform(copies, width)`` give one row of draws per listed
    copy from that copy's own stream, buffered in blocks so that drawing every control step
    costs one generator call per copy every ``block`` steps, not every step. A copy's draws
    depend only on its own episode, never on the other copies.
    """

    def __init__(self, n_copies: int, block: int = 64) -> None:
        self.generators: list[np.random.Generator | None] = [None] * n_copies
        self.block = block
        self._buffers: dict[tuple[str, int], tuple[np.ndarray, np.ndarray]] = {}

    def restart(self, copies: Sequence[int], generators: Sequence[np.random.Generator]) -> None:
        for copy, generator in zip(copies, generators, strict=True):
            self.generators[copy] = generator
        rows = np.asarray(copies, dtype=np.intp)
        for _, used in self._buffers.values():
            used[rows] = self.block  # a new episode starts a new block

    def _draw(self, kind: str, copies: npt.NDArray[np.intp], width: int) -> np.ndarray:
        if len(np.unique(copies)) < len(copies):  # a copy asking twice: its rows in turn
            return np.concatenate(
                [self._draw(kind, copies[i : i + 1], width) for i in range(len(copies))]
            ).reshape(len(copies), width)
        key = (kind, width)
        if key not in self._buffers:
            n = len(self.generators)
            self._buffers[key] = (np.zeros((n, self.block, width)), np.full(n, self.block))
        values, used = self._buffers[key]
        for copy in copies[used[copies] >= self.block].tolist():
            generator = self.generators[copy]
            if generator is None:
                raise RuntimeError(f"copy {copy} draws before its first episode began")
            shape = (self.block, width)
            values[copy] = (
                generator.standard_normal(shape) if kind == "normal" else generator.random(shape)
            )
            used[copy] = 0
        out = values[copies, used[copies]]
        used[copies] += 1
        return out

    def normal(self, copies: npt.NDArray[np.intp], width: int) -> np.ndarray:
        """Standard normal draws, (len(copies), width)."""
        return self._draw("normal", np.asarray(copies, dtype=np.intp), width)

    def uniform(self, copies: npt.NDArray[np.intp], width: int) -> np.ndarray:
        """Uniform draws in [0, 1), (len(copies), width)."""
        return self._draw("uniform", np.asarray(copies, dtype=np.intp), width)


class EpisodeWorld(Protocol):
    seed: int
    episode: npt.NDArray[np.int64]


class EpisodeActionNoise:
    """The action noise of one brain in a stochastic evaluation: a copy's rows come from its
    current episode's stream ``episode_rng(seed, episode, ACTIONS, brain)``, begun afresh
    when the copy starts another episode. ``rows(copies)`` is the noise of one batch of
    requests (``mdrlbt.rl.sampling.ActionNoise``)."""

    def __init__(self, world: EpisodeWorld, brain: int) -> None:
        self.world = world
        self.brain = brain
        self.streams = CopyStreams(len(world.episode))
        self._episode = np.full(len(world.episode), -1, dtype=np.int64)

    def rows(self, copies: npt.NDArray[np.intp]) -> RowNoise:
        copies = np.asarray(copies, dtype=np.intp)
        episodes = self.world.episode[copies]
        fresh = np.unique(copies[episodes != self._episode[copies]])
        if len(fresh):
            seed = self.world.seed
            started = self.world.episode[fresh]
            self.streams.restart(
                fresh.tolist(),
                [episode_rng(seed, int(e), ACTIONS, self.brain) for e in started],
            )
            self._episode[fresh] = started
        return RowNoise(self.streams, copies)


class RowNoise:
    """Noise rows of the copies of one batch of requests, in request order."""

    def __init__(self, streams: CopyStreams, copies: npt.NDArray[np.intp]) -> None:
        self.streams, self.copies = streams, copies

    def _width(self, shape: tuple[int, ...]) -> int:
        if len(shape) != 2 or shape[0] != len(self.copies):
            raise ValueError(f"noise of shape {shape} for {len(self.copies)} requests")
        return int(shape[1])

    def uniform(self, shape: tuple[int, ...]) -> np.ndarray:
        return self.streams.uniform(self.copies, self._width(shape))

    def normal(self, shape: tuple[int, ...]) -> np.ndarray:
        return self.streams.normal(self.copies, self._width(shape))
