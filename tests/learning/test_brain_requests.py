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


def parking_brain(copies: int, settled: list[bool], limits: list[int]) -> ActionBrain:
    """An action brain of one slot per copy whose goals are settled as ``settled`` says."""
    brain = _brain(2, copies)
    observer = ArrayObserver(np.zeros((copies, 2), dtype=np.float32))
    rows = np.array(settled)
    brain.goals_settled = lambda goal_rows: rows[goal_rows]
    for copy in range(copies):
        brain.add_slot(copy, observer, goal_row=copy, max_steps=limits[copy])
    learner = CountingLearner(brain.space)
    brain.finalize(lambda obs_size, space, batch: learner, np.zeros(copies, dtype=np.int64))
    return brain


def test_parked_slots_wake_the_copies_whose_learn_would_end_and_renew_the_others() -> None:
    brain = parking_brain(4, settled=[False, True, False, False], limits=[0, 0, 2, 3])
    parking, requests = brain.parking, brain.requests
    assert parking is not None
    requests.decisions[:] = [5, 0, 2, 2]  # copy 2 used up its 2 decisions, copy 3 has one left
    for copy in range(4):
        parking.park(copy, copy)
    brain.new_control_step()
    woken = parking.wake(np.arange(4))
    assert woken.tolist() == [False, True, True, False]
    assert requests.decisions.tolist() == [6, 0, 2, 3]  # a renewal counts a decision
    assert requests.asked_at.tolist() == [requests.tick, -1, -1, requests.tick]
    taken = requests.take(once_per_step=True, with_masks=False)
    assert taken is not None and taken[0].tolist() == [0, 3]


def test_renewed_requests_are_answered_in_copy_order_among_the_ticked_ones() -> None:
    brain = parking_brain(5, settled=[False] * 5, limits=[0] * 5)
    parking, requests = brain.parking, brain.requests
    assert parking is not None
    for copy in (1, 4):
        parking.park(copy, copy)
    brain.new_control_step()
    parking.wake(np.array([1, 4]))  # before any tree is ticked
    for slot in (0, 2, 3):  # the woken trees' ticks, in copy order
        brain.request(slot)
    parking.ticked()
    taken = requests.take(once_per_step=True, with_masks=False)
    assert taken is not None and taken[0].tolist() == [0, 1, 2, 3, 4]


def test_a_brain_without_a_goal_check_parks_nothing() -> None:
    brain, _, _ = action_brain()
    assert brain.parking is None
