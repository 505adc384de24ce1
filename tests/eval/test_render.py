"""``mdrlbt render``: one recorded episode drawn from above as an animated GIF."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from PIL import Image

from mdrlbt.evaluation.episode_gif import EpisodeTrace, record_episode, write_topdown_gif

EXP1 = str(Path(__file__).resolve().parents[2] / "trees" / "exp1_bt.yaml")


def _first(trace: EpisodeTrace, frames: int) -> EpisodeTrace:
    return replace(
        trace,
        agent_xy=trace.agent_xy[:frames],
        agent_yaw=trace.agent_yaw[:frames],
        object_xy=trace.object_xy[:frames],
        visible=trace.visible[:frames],
        times=trace.times[:frames],
    )


def test_an_episode_is_recorded_until_it_ends() -> None:
    trace, world = record_episode(EXP1, seed=4)
    assert trace.times[0] == 0.0 and world.state.finished[0]
    assert trace.times[-1] == world.state.time[0]
    assert not trace.visible[-1].any()  # every task done: every object used up
    assert trace.score == world.scores()[0]


def test_the_drawing_is_an_animated_gif(tmp_path: Path) -> None:
    trace, world = record_episode(EXP1, seed=4)
    out = tmp_path / "episode.gif"
    write_topdown_gif(_first(trace, 6), world, out, "exp1")
    with Image.open(out) as image:
        assert (image.format, image.n_frames, image.size) == ("GIF", 6, (600, 600))
