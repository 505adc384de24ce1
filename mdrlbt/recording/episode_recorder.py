"""Recording the first episodes of an evaluation while it runs.

The evaluation loop calls an ``EpisodeRecorder`` at four points of its control step
(``started`` after copies are reset, ``before_tick``, ``after_step`` once the world
stepped, ``ended`` before finished copies restart) and the brains call it when they answer
or end an option (``Brain.watch``). Only the copies playing a recorded episode are read;
once the last recorded episode ended the recorder is ``done`` and the loop stops calling
it, so the rest of the evaluation runs as without it. Recording changes nothing the
evaluation computes: it reads the world, the trees and the brains' answers, and asks the
learners only for ``explain`` (probabilities and values, no noise drawn).

Per decision of a recorded copy: the time the tree was ticked and the agent's pose and the
objects then (the tree's view of the world), every status change and blackboard write of
its ticks, every brain answer, and after the world stepped the score, the step's events,
the ray fan the agent saw, and each learning action node's reward by term.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from mdrlbt.bt.status import Status
from mdrlbt.bt.status_log import uids_in_order
from mdrlbt.recording.format import (
    REWARD_TERMS,
    Arena,
    BrainAnswers,
    BrainInfo,
    EpisodeRecord,
    ObjectInfo,
    Recording,
)
from mdrlbt.recording.tree_recorder import TreeRecorder, now_us, tree_nodes, tree_xml

if TYPE_CHECKING:
    from mdrlbt.bt.tree import Tree
    from mdrlbt.dsl.model import TreeDocument
    from mdrlbt.learning.brains import Brain
    from mdrlbt.rl.transitions import Decision
    from mdrlbt.sim.world import World


def arena_of(world: World) -> Arena:
    scene, config = world.scene, world.config
    walls = scene.walls
    objects = [
        ObjectInfo(name, float(config.objects[name].radius), list(colour))
        for name, colour in zip(world.rules.object_names, world.object_colours(), strict=True)
    ]
    return Arena(
        walls=np.column_stack([walls.centre, walls.half, walls.cos, walls.sin]).tolist(),
        objects=objects,
        agent_radius=float(config.agent.radius),
        ray_offsets=[float(a) for a in world.rays.offsets],
        ray_length=float(config.rays.length),
        ray_tags=list(config.rays.detectable_tags),
        decision_seconds=float(scene.decision_seconds),
        time_limit=float(config.time_limit),
    )


class _Answers:
    """One brain's answers to recorded copies, as lists until the episode ends."""

    def __init__(self) -> None:
        self.rows: list[tuple[int, int, Any, np.ndarray, float, np.ndarray]] = []

    def arrays(self, discrete: bool, size: int) -> BrainAnswers:
        rows = self.rows
        actions = [row[2] for row in rows]
        return BrainAnswers(
            decision=np.asarray([row[0] for row in rows], dtype=np.uint32),
            uid=np.asarray([row[1] for row in rows], dtype=np.uint16),
            action=np.asarray(actions, dtype=np.int16 if discrete else np.float32).reshape(
                (len(rows),) if discrete else (len(rows), size)
            ),
            probs=np.asarray([row[3] for row in rows], dtype=np.float32).reshape(len(rows), size),
            value=np.asarray([row[4] for row in rows], dtype=np.float32),
            mask=np.asarray([row[5] for row in rows], dtype=bool).reshape(len(rows), size),
        )


class _CopyRecord:
    """What one copy's recorded episode has gathered so far."""

    def __init__(self, episode: int, tree: Tree, brains: Sequence[Brain]) -> None:
        self.episode = episode
        self.tree = TreeRecorder(tree)
        self.uid_of_slot: dict[tuple[int, int], int] = {}
        self.learners: list[tuple[int, Any, float, tuple[float, ...]]] = []
        """(uid, node, per-step reward, reward per event) of each learning action node."""
        for uid, node in enumerate(uids_in_order(tree), start=1):
            brain = getattr(node, "brain_ref", None)
            if brain is not None:
                self.uid_of_slot[(id(brain), int(node.slot))] = uid
                if getattr(node, "learns_actions", False):
                    rewards = node.settings.step_rewards()  # constants once attached
                    self.learners.append((uid, node, rewards.per_step, rewards.per_signal()))
        self.answers = {brain.name: _Answers() for brain in brains}
        self.rows: dict[str, list[Any]] = {
            name: []
            for name in (
                "times",
                "agent",
                "objects",
                "visible",
                "scores",
                "events",
                "ray_fraction",
                "ray_tag",
            )
        }
        self.rewards: list[tuple[int, int, list[float]]] = []
        self.bonuses: list[tuple[int, float]] = []
        """(uid, bonus) of the options that ended in the current decision."""
        self.root_status = Status.IDLE

    @property
    def decision(self) -> int:
        return len(self.rows["times"]) - 1


class EpisodeRecorder:
    """Records episodes ``first_episode`` to ``first_episode + count - 1`` of an evaluation
    in ``world``; ``trees`` is the loop's list of every copy's tree (read when a copy starts
    an episode), ``signal_totals`` every copy's totals of ``SIGNALS`` so far (the first
    ``event_names`` columns are the counted events)."""

    def __init__(
        self,
        count: int,
        first_episode: int,
        world: World,
        trees: list[Tree],
        brains: Sequence[Brain],
        signal_totals: Callable[[], np.ndarray],
        event_names: Sequence[str],
        doc: TreeDocument,
        source: str,
        seed: int,
        stochastic: bool,
        checkpoint: str = "",
    ) -> None:
        from mdrlbt.node_kinds import default_registry

        self.count = count
        self.first_episode = first_episode
        self.world = world
        self.trees = trees
        self.brains = list(brains)
        self.signal_totals = signal_totals
        self.event_names = list(event_names)
        self.doc = doc
        self.registry = default_registry()
        self.header = {
            "tree": doc.name or Path(source).stem,
            "scenario": str(world.config.scenario),
            "source": source,
            "seed": seed,
            "stochastic": stochastic,
            "checkpoint": checkpoint,
        }
        self.copies: dict[int, _CopyRecord] = {}
        self.finished: list[EpisodeRecord] = []
        self.nodes: list[Any] = []
        self.keys: dict[str, int] = {}
        self.done = count <= 0
        self.rays_seen = any("rays" in brain.settings.observations for brain in self.brains)
        """Whether the agent casts its ray fan (a brain observes it): else none is kept."""
        self._totals_before = signal_totals().copy()
        for brain in self.brains:
            brain.watch = self

    # -- the loop's calls ---------------------------------------------------------------
    def started(self, copies: np.ndarray) -> None:
        """``copies`` were reset to their next episodes: start those that are recorded."""
        episodes = self.world.episode
        for copy in copies.tolist():
            episode = int(episodes[copy])
            if self.first_episode <= episode < self.first_episode + self.count:
                tree = self.trees[copy]
                self.copies[copy] = _CopyRecord(episode, tree, self.brains)
                if not self.nodes:
                    self.nodes = tree_nodes(tree, self.registry)
        self._cast_recorded()
        if self.copies:
            totals = self.signal_totals()
            for copy in copies.tolist():
                if copy in self.copies:
                    self._totals_before[copy] = totals[copy]

    def before_tick(self) -> None:
        for copy, record in self.copies.items():
            self._snapshot(copy, record)
            record.tree.begin(record.decision)

    def after_step(self, statuses: np.ndarray) -> None:
        """The world stepped; ``statuses`` are the roots' statuses of this step's ticks."""
        if not self.copies:
            return
        world = self.world
        recorded = np.fromiter(self.copies, dtype=np.intp, count=len(self.copies))
        totals = self.signal_totals()[recorded]
        onsets = totals - self._totals_before[recorded]
        self._totals_before[recorded] = totals
        scores = world.scores()[recorded].tolist()
        events = onsets[:, : len(self.event_names)].astype(np.int16)
        if self.rays_seen:  # the fan of every recorded copy at once
            rays, length = world.rays, float(world.config.rays.length)
            dist, geoms = rays.dist[recorded], rays.geom[recorded]
            hit = (dist >= 0.0) & (dist <= length) & (geoms >= 0)
            fractions = np.where(hit, dist / length, 1.0).astype(np.float16)
            tags = np.where(hit, world.scene.geom_ray_tag[geoms], -1).astype(np.int8)
        for row, record in enumerate(self.copies.values()):
            record.tree.end_decision()
            record.root_status = Status(int(statuses[recorded[row]]))
            rows = record.rows
            rows["scores"].append(scores[row])
            rows["events"].append(events[row])
            if self.rays_seen:
                rows["ray_fraction"].append(fractions[row])
                rows["ray_tag"].append(tags[row])
            if record.learners:
                self._step_rewards(record, onsets[row].tolist())
            self._bonuses(record)

    def ended(self, copies: np.ndarray) -> None:
        """``copies`` ended their episodes (their results are still in the world)."""
        for copy in copies.tolist():
            record = self.copies.pop(copy, None)
            if record is not None:
                self._finish(copy, record)
        self._cast_recorded()
        if not self.copies and len(self.finished) >= self.count:
            self.done = True
            for brain in self.brains:
                brain.watch = None

    def _cast_recorded(self) -> None:
        """Have the recorded copies' fans cast whenever any copy's is: their rows then show
        each step's pose, whichever copies decide in it."""
        if self.rays_seen:
            self.world.rays.always = np.fromiter(sorted(self.copies), dtype=np.intp)

    # -- the brains' calls --------------------------------------------------------------
    def answered(
        self,
        brain: Brain,
        slots: np.ndarray,
        obs: np.ndarray,
        masks: np.ndarray | None,
        decision: Decision,
    ) -> None:
        copies = brain.slot_copy[slots]
        rows = [i for i, copy in enumerate(copies.tolist()) if copy in self.copies]
        if not rows:
            return
        picked = np.asarray(rows)
        chosen_masks = None if masks is None else masks[picked]
        explain = getattr(brain.learner, "explain", None)
        size = brain.space.size
        if explain is not None:
            explained = explain(obs[picked], chosen_masks)
            probs, values = explained.probs, explained.values
        else:
            probs = np.full((picked.size, size), np.nan)
            values = np.full(picked.size, np.nan)
        for row, index in enumerate(rows):
            record = self.copies[int(copies[index])]
            uid = record.uid_of_slot.get((id(brain), int(slots[index])), 0)
            mask = np.ones(size, dtype=bool) if chosen_masks is None else chosen_masks[row]
            action = decision.actions[index]
            record.answers[brain.name].rows.append(
                (record.decision, uid, action, probs[row], float(values[row]), mask)
            )

    def option_ended(self, brain: Brain, slot: int, bonus: float) -> None:
        """A learning node's option ended with ``bonus``: its success or failure reward,
        told apart once the decision's ticks show how the node finished."""
        record = self.copies.get(int(brain.slot_copy[slot]))
        if record is not None and bonus != 0.0:
            record.bonuses.append((record.uid_of_slot.get((id(brain), slot), 0), bonus))

    # -- rows ---------------------------------------------------------------------------
    def _snapshot(self, copy: int, record: _CopyRecord) -> None:
        world, state, rows = self.world, self.world.state, record.rows
        rows["times"].append(float(state.time[copy]))
        rows["agent"].append(
            [
                float(world.agent_xy[copy, 0]),
                float(world.agent_xy[copy, 1]),
                float(world.agent_yaw[copy]),
            ]
        )
        rows["objects"].append(state.object_xy[copy].astype(np.float32))
        rows["visible"].append(state.visible[copy].copy())

    def _step_rewards(self, record: _CopyRecord, onsets: list[float]) -> None:
        """Each learning action node that acted in this step: its reward by term."""
        for uid, node, per_step, per_signal in record.learners:
            if node.status is not Status.RUNNING:
                continue
            terms = [
                per_step,
                *(reward * amount for reward, amount in zip(per_signal, onsets, strict=True)),
            ]
            terms += [0.0] * (len(REWARD_TERMS) - len(terms))
            if any(terms):
                record.rewards.append((record.decision, uid, terms))

    def _bonuses(self, record: _CopyRecord) -> None:
        """Each option ended in this decision: its bonus as ``success`` when the node's last
        status in the decision was SUCCESS, else as ``failure``."""
        if not record.bonuses:
            return
        log, decision = record.tree.log, record.decision
        for uid, bonus in record.bonuses:
            finished = Status.FAILURE
            for index in range(len(log) - 1, -1, -1):
                if log.marks[index] != decision:
                    break
                if log.uids[index] == uid and log.statuses[index] != Status.IDLE:
                    finished = Status(log.statuses[index])
                    break
            terms = [0.0] * len(REWARD_TERMS)
            terms[REWARD_TERMS.index("success" if finished is Status.SUCCESS else "failure")] = (
                bonus
            )
            record.rewards.append((decision, uid, terms))
        record.bonuses.clear()

    def _finish(self, copy: int, record: _CopyRecord) -> None:
        self._snapshot(copy, record)  # the episode's end
        record.tree.stop()
        rows = record.rows
        state = self.world.state
        for name in ("scores", "events", "ray_fraction", "ray_tag"):
            rows[name].append(rows[name][-1] if rows[name] else None)
        if not self.rays_seen:
            rows["ray_fraction"] = rows["ray_tag"] = [None] * len(rows["times"])
        score = float(self.world.scores()[copy])
        if record.root_status in (Status.SUCCESS, Status.FAILURE):
            outcome = record.root_status.name.lower()
        elif bool(state.succeeded[copy]):
            outcome = "completed"
        else:
            outcome = "time limit"
        brains = {b.name: b for b in self.brains}
        answers = {
            name: answers.arrays(brains[name].space.discrete, brains[name].space.size)
            for name, answers in record.answers.items()
            if answers.rows
        }
        events = len(self.event_names)
        rays = len(self.world.rays.offsets) if self.rays_seen else 0
        self.finished.append(
            EpisodeRecord(
                index=record.episode,
                score=score,
                time=float(state.time[copy]),
                outcome=outcome,
                times=np.asarray(rows["times"], dtype=np.float64),
                agent=np.asarray(rows["agent"], dtype=np.float32).reshape(-1, 3),
                objects=np.asarray(rows["objects"], dtype=np.float32),
                visible=np.asarray(rows["visible"], dtype=bool),
                scores=np.asarray(_filled(rows["scores"], 0.0), dtype=np.float32),
                events=np.asarray(
                    _filled(rows["events"], np.zeros(events)), dtype=np.int16
                ).reshape(-1, events),
                ray_fraction=np.asarray(
                    _filled(rows["ray_fraction"], np.ones(rays)), dtype=np.float16
                ).reshape(len(rows["times"]), rays),
                ray_tag=np.asarray(
                    _filled(rows["ray_tag"], np.full(rays, -1)), dtype=np.int8
                ).reshape(len(rows["times"]), rays),
                **record.tree.transitions(),
                **record.tree.blackboard(self.keys),
                rw_decision=np.asarray([r[0] for r in record.rewards], dtype=np.uint32),
                rw_uid=np.asarray([r[1] for r in record.rewards], dtype=np.uint16),
                rw_terms=np.asarray([r[2] for r in record.rewards], dtype=np.float32).reshape(
                    -1, len(REWARD_TERMS)
                ),
                answers=answers,
            )
        )

    # -- the result ---------------------------------------------------------------------
    def recording(self) -> Recording:
        """The episodes recorded so far, in episode order."""
        brains = [
            BrainInfo(
                name=brain.name,
                kind=str(brain.kind),
                algorithm=str(brain.settings.algorithm),
                actions=self._action_names(brain),
                discrete=bool(brain.space.discrete),
            )
            for brain in self.brains
        ]
        return Recording(
            **self.header,
            created_us=now_us(),
            nodes=self.nodes,
            xml=tree_xml(self.doc, self.registry),
            brains=brains,
            arena=arena_of(self.world),
            blackboard_keys=list(self.keys),
            events=self.event_names,
            episodes=sorted(self.finished, key=lambda e: e.index),
        )

    def _action_names(self, brain: Brain) -> list[str]:
        size = brain.space.size
        if str(brain.kind) == "option":
            for node in self.nodes:
                if node.brain == brain.name and node.learning:
                    names = [n.name for n in self.nodes if n.parent == node.uid]
                    if len(names) == size:
                        return names
            return [f"child {i}" for i in range(size)]
        if brain.settings.actions == "move4":
            from mdrlbt.sim.world import MOVE4

            return [name.replace("_", " ") for name in MOVE4]
        if brain.settings.actions == "thrust_turn":
            return ["thrust", "turn"]
        return [f"action {i}" for i in range(size)]


def _filled(values: list[Any], empty: Any) -> list[Any]:
    return [empty if value is None else value for value in values]
