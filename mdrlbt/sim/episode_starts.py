"""Where episodes start (placement, which objects are present, the agent's heading), drawn
ahead for a block of episodes at once.

An episode's start comes from its own generator (``episode_seeds``), and the placement's
rejection sampling treats every row on its own, so drawing the next ``block`` episodes'
starts together gives each episode exactly the start it gets alone. It pays because
evaluation and training restart one or two copies a step: the sampling's numpy passes then
run once per block instead of once per reset.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from mdrlbt.sim.episode_seeds import PLACEMENT, episode_rng
from mdrlbt.sim.geometry import FloatArray, Walls
from mdrlbt.sim.placement import Footprints, Region, place


@dataclass(frozen=True, slots=True)
class EpisodeStart:
    draws: np.random.Generator
    """The episode's placement generator, past the draws below (the movers' headings come
    next)."""
    positions: FloatArray
    """(K, 2): the agent, then the objects in task.yaml order."""
    present: npt.NDArray[np.bool_]
    yaw: float


class EpisodeStarts:
    """The starts of the episodes of one seed, drawn ``block`` episodes ahead."""

    def __init__(
        self,
        footprints: Footprints,
        walls: Walls,
        region: Region,
        presence: FloatArray,
        block: int,
    ) -> None:
        self.footprints = footprints
        self.walls = walls
        self.region = region
        self.presence = presence
        """Each object's probability of being present."""
        self.block = max(1, block)
        self._seed = -1
        self._ahead: dict[int, EpisodeStart] = {}

    def take(self, seed: int, episodes: list[int]) -> list[EpisodeStart]:
        """The starts of ``episodes`` (each taken once) under ``seed``."""
        ahead = self._ahead
        if seed != self._seed:
            ahead.clear()
            self._seed = seed
        if any(episode not in ahead for episode in episodes):
            wanted = set(episodes)
            for stale in [episode for episode in ahead if episode not in wanted]:
                del ahead[stale]  # skipped by a jump (``first_episode``): never played
            first = min(episode for episode in episodes if episode not in ahead)
            last = max(max(episodes) + 1, first + self.block)
            self._draw([e for e in range(first, last) if e not in ahead])
        return [ahead.pop(episode) for episode in episodes]

    def _draw(self, episodes: list[int]) -> None:
        draws = [episode_rng(self._seed, episode, PLACEMENT) for episode in episodes]
        positions = place(draws, self.footprints, self.walls, self.region)
        objects = len(self.presence)
        for row, (episode, draw) in enumerate(zip(episodes, draws, strict=True)):
            present = draw.random(objects) < self.presence
            yaw = draw.uniform(-np.pi, np.pi)
            self._ahead[episode] = EpisodeStart(draw, positions[row], present, yaw)
