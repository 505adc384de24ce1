"""Brain bookkeeping: one batched ``act`` per answer, repeats ignored, halts cancel requests."""

from __future__ import annotations

import numpy as np
import pytest
from learning_fakes import settings

from mdrlbt.learning.brain_specs import BrainKind, BrainSpec
from mdrlbt.learning.brains import ActionBrain
from mdrlbt.learning.observers import ArrayObserver
from mdrlbt.learning.transitions import RewardLedger
from mdrlbt.rl.transitions import ActionSpace, Decision


class CountingLearner:
    """Acts with action = row index; remembers batch sizes and recorded batches."""

    def __init__(self, space: ActionSpace) -> None:
        self.space = space
        self.steps = 0
        self.act_sizes: list[int] = []
        self.recorded: list[tuple[list[int], list[bool], list[bool]]] = []

    def act(self, obs: np.ndarray, mask=None, deterministic: bool = False) -> Decision:  # noqa: ANN001
        self.act_sizes.append(obs.shape[0])
        actions = np.arange(obs.shape[0], dtype=np.int64) % self.space.size
        return Decision(actions, np.zeros(obs.shape[0], dtype=np.float32))

    def record(self, batch) -> None:  # noqa: ANN001
        self.steps += len(batch)
        self.recorded.append(
            (batch.slots.tolist(), batch.terminated.tolist(), batch.truncated.tolist())
        )

    def ready(self) -> bool:
        return False

    def update(self) -> dict[str, float]:
        return {}


def _brain(world_obs_size: int, copies: int) -> ActionBrain:
    spec = BrainSpec("nav", settings(), BrainKind.ACTION, ActionSpace(True, 4), world_obs_size)
    return ActionBrain(spec, RewardLedger(copies))


def action_brain(copies: int = 3) -> tuple[ActionBrain, CountingLearner, np.ndarray]:
    rows = np.arange(copies * 2, dtype=np.float32).reshape(copies, 2)
    observer = ArrayObserver(rows)
    brain = _brain(2, copies)
    for copy in range(copies):
        brain.add_slot(copy, observer)
    learner = CountingLearner(brain.space)
    actions = np.full(copies, -1, dtype=np.int64)
    brain.finalize(lambda obs_size, space, batch: learner, actions)
    return brain, learner, actions


def test_all_requests_of_a_step_are_answered_in_one_batch() -> None:
    brain, learner, actions = action_brain()
    brain.new_control_step()
    for slot in (2, 0, 2, 1, 0):
        brain.request(slot)
    brain.answer()
    assert learner.act_sizes == [3]
    assert actions.tolist() == [1, 2, 0]  # scattered to each requesting slot's copy


def test_a_halt_before_the_answer_cancels_the_request_and_truncates() -> None:
    brain, learner, _ = action_brain()
    brain.new_control_step()
    brain.request(0)
    brain.request(1)
    brain.answer()
    brain.new_control_step()
    brain.request(0)
    brain.request(1)
    brain.end(1, terminated=False)  # halted by a parent in this step
    brain.answer()
    assert learner.act_sizes == [2, 1]
    # one batch: slot 1 truncated at its halt, slot 0's transition ended by its new decision
    assert learner.recorded == [([1, 0], [False, False], [True, False])]


def test_asking_again_after_a_halt_in_the_same_step_keeps_one_row() -> None:
    brain, learner, _ = action_brain()
    brain.new_control_step()
    brain.request(0)
    brain.end(0, terminated=True)
    brain.request(0)
    brain.answer()
    assert learner.act_sizes == [1]


def test_a_world_obs_size_mismatch_is_refused() -> None:
    brain = _brain(3, 1)
    message = "brain 'nav' expects 3 observations from the world, a node of copy 0 gives 2"
    with pytest.raises(ValueError, match=f"^{message}$"):
        brain.add_slot(0, ArrayObserver(np.zeros((1, 2), dtype=np.float32)))
