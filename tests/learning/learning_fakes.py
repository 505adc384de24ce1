"""Small worlds and hand-built trees for the learning tests (no MuJoCo, no compiler)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mdrlbt.bt.blackboard import Blackboard
from mdrlbt.bt.node import ActionNode, TreeNode
from mdrlbt.bt.ports import Constant
from mdrlbt.bt.status import FAILURE, IDLE, RUNNING, SUCCESS, Status
from mdrlbt.bt.tree import Tree
from mdrlbt.learning.attachment import CopyLearning, LearningRuntime, attach_brains
from mdrlbt.learning.brain_specs import BrainKind, BrainSpec, learner_factory
from mdrlbt.learning.brains import Brain
from mdrlbt.learning.observers import ArrayObserver, Observer
from mdrlbt.learning.transitions import SIGNALS
from mdrlbt.rl.config import BrainSettings
from mdrlbt.rl.transitions import ActionSpace
from mdrlbt.run.episodes import EpisodeLoop


@dataclass
class Spec:
    """A node to build: its class, port values and children."""

    cls: type[TreeNode]
    ports: dict[str, Any] = field(default_factory=dict)
    children: list[Spec] = field(default_factory=list)
    name: str = ""


@dataclass
class Context:
    learning: CopyLearning
    world: Any
    copy: int


def build_tree(spec: Spec, context: Context, clock: Callable[[], float]) -> Tree:
    tree = Tree(Blackboard(), context=context, clock=clock)

    def make(node_spec: Spec) -> TreeNode:
        children = [make(child) for child in node_spec.children]
        ports = {k: Constant(v) for k, v in node_spec.ports.items()}
        kind = node_spec.cls.__name__
        node = node_spec.cls(node_spec.name or kind, kind, tree, tree.blackboard, ports, children)
        tree.nodes.append(node)
        return node

    tree.root = make(spec)
    return tree


class FakeWorldBase:
    """Counters every fake world shares: time, walls, rules, finished flags."""

    dt = 1.0

    def __init__(self, n_envs: int, time_limit: float) -> None:
        self.n_envs = n_envs
        self.time_limit = time_limit
        self.time = np.zeros(n_envs)
        self.finished = np.zeros(n_envs, dtype=bool)
        self.walls = np.zeros(n_envs, dtype=np.int64)
        self.rules = np.zeros(n_envs, dtype=np.int64)
        self.tasks = np.zeros(n_envs, dtype=np.int64)
        self.resets = 0

    def mark_finished(self, mask: np.ndarray) -> None:
        self.finished |= mask

    def times(self) -> np.ndarray:
        return self.time

    def signal_totals(self) -> np.ndarray:
        counts = np.zeros((self.n_envs, len(SIGNALS)))
        counts[:, 0], counts[:, 1], counts[:, 2] = self.walls, self.rules, self.tasks
        return counts

    def timed_out(self) -> np.ndarray:
        return self.time >= self.time_limit

    def advance_clock(self) -> None:
        self.time += self.dt * ~self.finished

    def reset(self, copies: np.ndarray) -> None:
        self.time[copies] = 0.0
        self.finished[copies] = False
        self.walls[copies] = 0
        self.rules[copies] = 0
        self.tasks[copies] = 0
        self.resets += len(copies)


class LineWorld(FakeWorldBase):
    """Jobs at fixed points of a line; the agent walks one unit per step toward its goal.

    The order of the jobs decides the total walking time, so an option node over the jobs
    has a cheapest order to learn. Observation of the option brain: the agent's position
    as a one-hot over the job points and the start.
    """

    def __init__(self, n_envs: int, job_positions: list[int], time_limit: float = 100.0):
        super().__init__(n_envs, time_limit)
        self.job_positions = job_positions
        self.points = sorted({0, *job_positions})
        self.position = np.zeros(n_envs, dtype=np.int64)
        self.goal = np.zeros(n_envs, dtype=np.int64)
        self.obs = np.zeros((n_envs, len(self.points)), dtype=np.float32)
        self.visits = np.zeros((n_envs, len(job_positions)), dtype=np.int64)
        self.completed_orders: list[tuple[int, ...]] = []
        self.order = [[] for _ in range(n_envs)]
        self._refresh()

    def _refresh(self) -> None:
        self.obs[:] = 0.0
        index = np.searchsorted(self.points, self.position)
        self.obs[np.arange(self.n_envs), index] = 1.0

    def set_actions(self, actions: np.ndarray) -> None:
        return

    def step(self) -> None:
        self.position += np.sign(self.goal - self.position) * ~self.finished
        self.advance_clock()
        self._refresh()

    def reset(self, copies: np.ndarray) -> None:
        super().reset(copies)
        self.position[copies] = 0
        self.goal[copies] = 0
        for copy in copies.tolist():
            self.completed_orders.append(tuple(self.order[copy]))
            self.order[copy] = []
        self._refresh()

    def scores(self) -> np.ndarray:
        return -self.time


class WalkTo(ActionNode):
    """Walks the line agent to job ``job``: RUNNING until there, then SUCCESS."""

    __slots__ = ("job",)

    def setup(self) -> None:
        self.job = int(self.ports["job"].get())

    def tick(self) -> Status:
        context: Context = self.tree.context
        world: LineWorld = context.world
        target = world.job_positions[self.job]
        if self.status is IDLE:
            world.goal[context.copy] = target
            world.order[context.copy].append(self.job)
            world.visits[context.copy, self.job] += 1
        if world.position[context.copy] == target:
            return SUCCESS
        return RUNNING


class Fail(ActionNode):
    __slots__ = ()

    def tick(self) -> Status:
        return FAILURE


class PointWorld(FakeWorldBase):
    """A point in the square [-1, 1]^2 moved by four discrete actions (+x, -x, +y, -y) of
    ``speed`` per step; walls clamp it (a clamp is a wall contact). Observation: the
    offset to the target, and the position."""

    MOVES = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])

    def __init__(self, n_envs: int, seed: int, speed: float = 0.2, time_limit: float = 40.0):
        super().__init__(n_envs, time_limit)
        self.rng = np.random.default_rng(seed)
        self.speed = speed
        self.xy = np.zeros((n_envs, 2))
        self.target = np.zeros((n_envs, 2))
        self.reached = np.zeros(n_envs, dtype=bool)
        self.actions = np.zeros(n_envs, dtype=np.int64)
        self.obs = np.zeros((n_envs, 4), dtype=np.float32)
        self.reset(np.arange(n_envs))

    def _refresh(self) -> None:
        self.obs[:, :2] = self.target - self.xy
        self.obs[:, 2:] = self.xy
        self.reached = np.hypot(*(self.target - self.xy).T) < self.speed * 0.75

    def set_actions(self, actions: np.ndarray) -> None:
        self.actions = np.asarray(actions, dtype=np.int64)

    def step(self) -> None:
        moved = self.xy + self.MOVES[self.actions] * self.speed * ~self.finished[:, None]
        clamped = np.clip(moved, -1.0, 1.0)
        self.walls += np.any(clamped != moved, axis=1)
        self.xy = clamped
        self.advance_clock()
        self._refresh()

    def reset(self, copies: np.ndarray) -> None:
        super().reset(copies)
        grid = np.linspace(-1.0, 1.0, 11)
        self.xy[copies] = self.rng.choice(grid, size=(len(copies), 2))
        self.target[copies] = self.rng.choice(grid, size=(len(copies), 2))
        self._refresh()

    def scores(self) -> np.ndarray:
        return np.where(self.reached, 100.0, 0.0) - self.walls


class PointGoal:
    def __init__(self, world: PointWorld, copy: int) -> None:
        self.world, self.copy = world, copy

    def start(self) -> None:
        return

    def reached(self) -> bool:
        return bool(self.world.reached[self.copy])

    def impossible(self) -> bool:
        return False


def settings(algorithm: str = "ppo", **hyper: Any) -> BrainSettings:
    brain_keys = ("frozen", "init_from", "rewards", "action_repeat")
    extra = {k: hyper.pop(k) for k in brain_keys if k in hyper}
    network = hyper.pop("network_settings", {"hidden_units": 32, "num_layers": 2})
    gamma = hyper.pop("gamma", 0.99)
    return BrainSettings.model_validate(
        {
            "algorithm": algorithm,
            "hyperparameters": hyper,
            "network_settings": network,
            "reward_signals": {"extrinsic": {"gamma": gamma}},
            **extra,
        }
    )


@dataclass
class FakeRun:
    """A tree of hand-built nodes in every copy of a fake world, with its brains and loop."""

    runtime: LearningRuntime
    brains: dict[str, Brain]
    trees: list[Tree]
    loop: EpisodeLoop


def session(
    world: Any,
    tree: Spec,
    brains: dict[str, tuple[BrainSettings, BrainKind, ActionSpace]],
    observers: dict[str, Observer],
    goal: Callable[[str, str, int], Any] | None = None,
    seed: int = 0,
    max_episode_steps: int = 1000,
    learners: Callable[[Brain], Any] | None = None,
    reward_defaults: Callable[[str], dict[str, float]] | None = None,
) -> FakeRun:
    specs = [
        BrainSpec(name, brain_settings, kind, space, observers[name].size)
        for name, (brain_settings, kind, space) in brains.items()
    ]

    def no_goal(predicate: str, target: str, copy: int) -> Any:
        raise ValueError(f"no goal {predicate!r} {target!r}")

    runtime = LearningRuntime.of(
        specs,
        world.n_envs,
        world.times(),
        goal or no_goal,
        lambda brain, node: observers[brain.name],
        reward_defaults or (lambda goal: {}),
    )

    def make_tree(copy: int) -> Tree:
        context = Context(runtime.copy(copy), world, copy)
        return build_tree(tree, context, lambda: float(world.time[copy]))

    def plain(brain: Brain):  # noqa: ANN202
        return learner_factory(brain.settings, seed)

    action_out = np.zeros(world.n_envs, dtype=np.int64)
    trees = [make_tree(copy) for copy in range(world.n_envs)]
    attach_brains(runtime, trees, learners or plain, action_out)
    loop = EpisodeLoop(
        world, trees, list(runtime.brains.values()), action_out, max_episode_steps,
        ledger=runtime.ledger,
    )  # fmt: skip
    return FakeRun(runtime, runtime.brains, trees, loop)


def line_observer(world: LineWorld) -> ArrayObserver:
    return ArrayObserver(world.obs)


class RecordingLearner:
    """Wraps a learner and keeps a copy of every batch handed to it, and counts its acts."""

    def __init__(self, inner: Any) -> None:
        self.inner = inner
        self.space = inner.space
        self.batches: list[dict[str, np.ndarray | None]] = []
        self.acts = 0

    @property
    def steps(self) -> int:
        return self.inner.steps

    def act(self, obs: np.ndarray, mask: np.ndarray | None = None, deterministic: bool = False):  # noqa: ANN201
        self.acts += 1
        return self.inner.act(obs, mask, deterministic)

    def record(self, batch: Any) -> None:
        fields = ("slots", "obs", "actions", "rewards", "steps", "terminated", "truncated")
        copied = {name: np.array(getattr(batch, name)) for name in fields}
        copied["next_obs"] = np.array(batch.next_obs)
        copied["masks"] = None if batch.masks is None else np.array(batch.masks)
        self.batches.append(copied)
        self.inner.record(batch)

    def ready(self) -> bool:
        return self.inner.ready()

    def update(self) -> dict[str, float]:
        return self.inner.update()

    def column(self, name: str) -> np.ndarray:
        return np.concatenate([b[name] for b in self.batches])


def recording(seed: int = 0) -> Callable[[Brain], Any]:
    """A ``learners`` argument for ``session`` whose learners record their batches."""

    def learners(brain: Brain):  # noqa: ANN202
        inner = learner_factory(brain.settings, seed)
        return lambda obs_size, space, max_batch: RecordingLearner(
            inner(obs_size, space, max_batch)
        )

    return learners


class ReachedAfter:
    """A goal that holds from ``seconds`` of copy 0's simulated time on, whatever the actions."""

    def __init__(self, world: FakeWorldBase, seconds: float) -> None:
        self.world, self.seconds = world, seconds

    def start(self) -> None:
        return

    def reached(self) -> bool:
        return bool(self.world.time[0] >= self.seconds)

    def impossible(self) -> bool:
        return False
