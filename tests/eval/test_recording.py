"""``eval --record``: the first episodes of an evaluation recorded while it runs. Recording
changes no result, records the same episodes whatever the copy count, and a trained option
tree's recording holds its brains' answers (probabilities, values, the option mask)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from mdrlbt.evaluation.evaluate import prepare, record
from mdrlbt.recording.format import REWARD_TERMS, Recording, read_recording, write_recording
from mdrlbt.training import train

EXP1 = str(Path(__file__).resolve().parents[2] / "trees" / "exp1_bt.yaml")
OPTION_TREE = """\
mdrlbt: 1
name: tiny-option
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [target, self]
    actions: move4
    hyperparameters: {batch_size: 32, buffer_size: 128, num_epoch: 1}
    network_settings: {hidden_units: 16, num_layers: 1}
  planner:
    algorithm: sac
    observations: [tasks]
    hyperparameters: {batch_size: 8, buffer_size: 256, buffer_init_steps: 0}
    network_settings: {hidden_units: 16, num_layers: 1}
root:
  LearningSequence:
    brain: planner
    children:
      - Learn: {name: save_victim, brain: navigator, goal: reach, target: victim}
      - Learn: {name: put_out_fire, brain: navigator, goal: reach, target: fire}
"""


def _evaluate(path: str, episodes: int, envs: int, count: int = 0, **options):  # noqa: ANN003, ANN202
    run = prepare(path, envs, seed=3, **options)
    recorder = record(run, count, path, seed=3) if count else None
    log = run.loop.run(episodes)
    return log, None if recorder is None else recorder.recording()


def _same_log(a, b) -> None:  # noqa: ANN001
    for name in ("scores", "times", "completed", "wall_contacts", "violations"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def _same_episodes(a: Recording, b: Recording) -> None:
    for ours, theirs in zip(a.episodes, b.episodes, strict=True):
        assert (ours.index, ours.score, ours.time, ours.outcome) == (
            theirs.index, theirs.score, theirs.time, theirs.outcome,
        )  # fmt: skip
        for name in ("times", "agent", "objects", "visible", "tr_uid", "tr_status", "events"):
            np.testing.assert_array_equal(getattr(ours, name), getattr(theirs, name))


def test_recording_changes_no_result_and_keeps_the_first_episodes() -> None:
    plain, _ = _evaluate(EXP1, 7, 3)
    log, recording = _evaluate(EXP1, 7, 3, count=4)
    _same_log(plain, log)
    assert [e.index for e in recording.episodes] == [0, 1, 2, 3]
    for episode in recording.episodes:
        assert episode.score == log.scores[episode.index]
        assert episode.time == pytest.approx(log.times[episode.index])
        assert episode.times[0] == 0.0 and episode.times[-1] == pytest.approx(episode.time)
        assert episode.agent.shape == (episode.decisions + 1, 3)
        assert episode.visible[0].any() and not episode.visible[-1].any()  # all used up
        assert episode.tr_uid[0] == 1 and episode.tr_status[0] == 1  # the root runs first
    assert recording.scenario == "fire_rescue_1" and len(recording.arena.walls) >= 4
    assert [o.name for o in recording.arena.objects][:1] == ["victim"]


def test_the_recorded_episodes_are_the_same_at_any_copy_count() -> None:
    _, two = _evaluate(EXP1, 3, 2, count=3)
    _, five = _evaluate(EXP1, 3, 5, count=3)
    _same_episodes(two, five)


@pytest.fixture(scope="module")
def option_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("option")
    tree = folder / "tiny_option.yaml"
    tree.write_text(OPTION_TREE)
    torch.set_num_threads(1)
    train(tree, 300, folder / "run", n_envs=2, checkpoint_every=300, log_every=300)
    return folder / "run"


@pytest.mark.parametrize("stochastic", [False, True], ids=["greedy", "stochastic"])
def test_a_trained_option_tree_records_its_brains(
    option_run: Path, stochastic: bool, tmp_path: Path
) -> None:
    options = {"deterministic": not stochastic}
    plain, _ = _evaluate(str(option_run), 3, 2, **options)
    log, recording = _evaluate(str(option_run), 3, 2, count=2, **options)
    _same_log(plain, log)
    out = tmp_path / "option.mdrlrec"
    write_recording(recording, out)
    recording = read_recording(out)
    kinds = {n.uid: n.kind for n in recording.nodes}
    assert list(kinds.values()) == ["LearningSequence", "Learn", "Learn"]
    assert [n.learning for n in recording.nodes] == [True, True, True]
    planner = {b.name: b for b in recording.brains}["planner"]
    assert (planner.kind, planner.actions) == ("option", ["save_victim", "put_out_fire"])
    for episode in recording.episodes:
        choices = episode.answers["planner"]
        assert set(choices.uid.tolist()) == {1}
        assert choices.mask[0].all()  # the first choice: both children open
        np.testing.assert_allclose(choices.probs.sum(axis=1), 1.0, rtol=1e-5)
        assert (choices.probs[~choices.mask] == 0).all()
        moves = episode.answers["navigator"]
        assert set(moves.uid.tolist()) <= {2, 3}
        assert np.isfinite(moves.value).all() and moves.probs.shape[1] == 4
        if not stochastic:
            np.testing.assert_array_equal(moves.action, moves.probs.argmax(axis=1))
        per_step = episode.rw_terms[:, REWARD_TERMS.index("per_step")]
        assert (per_step <= 0).all() and len(per_step) > 0
