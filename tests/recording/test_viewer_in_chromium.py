"""``mdrlbt view``'s page in a real browser (Debian's ``chromium``, headless, driven
through the DevTools protocol): the tree and the arena draw, scrubbing the timeline to a
decision colours every node as the recording says it was then, and the page reports no
error. The screenshot is kept in ``ARTIFACTS``."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import numpy as np
import pytest

from mdrlbt.recording.format import Arena, ObjectInfo, Recording
from mdrlbt.recording.viewer import write_view

from .chromium import Chromium, browser_path
from .conftest import tick_and_record

pytestmark = pytest.mark.skipif(
    browser_path() is None, reason="needs Debian's chromium (.ci/run installs it)"
)
ARTIFACTS = Path(
    os.environ.get("MDRLBT_ARTIFACTS", Path(__file__).resolve().parents[2] / "artifacts")
)

BRANCH = """<Fallback><ScriptCondition code="n &lt; {k}0"/><Sequence>
<Script code="m := n"/><Inverter><ScriptCondition code="m &lt; {k}5"/></Inverter>
<ForceSuccess><AlwaysFailure/></ForceSuccess></Sequence></Fallback>"""
"""Eight nodes; seven of them under a ReactiveSequence make a tree of 63 nodes."""


def big_tree() -> str:
    branches = "".join(BRANCH.format(k=k) for k in range(2, 9))
    return (
        '<root BTCPP_format="4" main_tree_to_execute="main"><BehaviorTree ID="main">'
        '<Sequence><RunOnce><Script code="n := 0"/></RunOnce><ReactiveSequence>'
        '<Script code="n := n + 1"/>'
        f"{branches}<KeepRunningUntilFailure><AlwaysSuccess/></KeepRunningUntilFailure>"
        "</ReactiveSequence></Sequence></BehaviorTree></root>"
    )


def with_arena(recording: Recording) -> Recording:
    """The recording with a square arena, two objects and an agent driving a circle."""
    episode = recording.episodes[0]
    rows = episode.times.shape[0]
    angle = np.linspace(0, 2 * np.pi, rows)
    agent = np.stack([3 * np.cos(angle), 3 * np.sin(angle), angle + np.pi / 2], 1)
    objects = np.tile(np.array([[[2.0, 2.0], [-2.0, -3.0]]]), (rows, 1, 1))
    visible = np.ones((rows, 2), dtype=bool)
    visible[rows // 2 :, 0] = False
    rays = np.linspace(0.2, 1.0, 5)[None, :].repeat(rows, 0)
    walls = [
        [0, 6, 6, 0.2, 1, 0],
        [0, -6, 6, 0.2, 1, 0],
        [6, 0, 0.2, 6, 1, 0],
        [-6, 0, 0.2, 6, 1, 0],
    ]
    arena = Arena(
        walls=walls,
        objects=[ObjectInfo("victim", 0.4, [0.9, 0.2, 0.2]), ObjectInfo("fire", 0.5, [1, 0.5, 0])],
        agent_radius=0.3,
        ray_offsets=list(np.linspace(-1, 1, 5)),
        ray_length=4.0,
        ray_tags=["victim", "fire", "wall"],
    )
    episode = dataclasses.replace(
        episode,
        agent=agent.astype(np.float32),
        objects=objects.astype(np.float32),
        visible=visible,
        ray_fraction=rays.astype(np.float16),
        ray_tag=np.where(rays < 0.5, 2, -1).astype(np.int8),
    )
    return dataclasses.replace(recording, arena=arena, episodes=[episode])


STATUSES = (
    "Array.from(document.querySelectorAll('#tree .node'))"
    ".map(g => [Number(g.dataset.uid), g.dataset.status])"
)
SCRUB = (
    "(() => { const s = document.getElementById('scrub'); s.value = {k};"
    " s.dispatchEvent(new Event('input')); return Number(document.body.dataset.decision); })()"
)
ARENA_INK = (
    "(() => { const c = document.getElementById('arena'); const d = c.getContext('2d')"
    ".getImageData(0, 0, c.width, c.height).data; let ink = 0;"
    " for (let i = 0; i < d.length; i += 4) if (d[i] < 200) ink++; return ink; })()"
)


@pytest.fixture
def browser():  # noqa: ANN201
    chromium = Chromium()
    yield chromium
    chromium.close()


def test_the_page_draws_and_scrubbing_colours_the_nodes_as_recorded(
    browser: Chromium, tmp_path: Path
) -> None:
    recording = with_arena(tick_and_record(big_tree(), 600, tmp_path, period_ms=50))
    episode = recording.episodes[0]
    assert len(recording.nodes) == 63 and episode.decisions == 600
    page = tmp_path / "view.html"
    write_view(recording, page)
    browser.open(page)
    assert browser.evaluate("document.querySelectorAll('#tree .node').length") == 63
    assert browser.evaluate("document.querySelectorAll('#tree .node.learning').length") == 0
    assert browser.evaluate(ARENA_INK) > 1000
    statuses = ("IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED")
    for decision in (0, 1, 7, 299, 600):
        assert browser.evaluate(SCRUB.replace("{k}", str(decision))) == decision
        expected = episode.statuses_at(decision, len(recording.nodes))
        shown = dict(browser.evaluate(STATUSES))
        assert shown == {uid: statuses[expected[uid]] for uid in range(1, 64)}
    browser.evaluate("window.mdrlbtView.select(3)")
    assert "uid 3" in browser.evaluate("document.getElementById('panel').textContent")
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    browser.screenshot(ARTIFACTS / "view_63_nodes.png")
    assert (ARTIFACTS / "view_63_nodes.png").stat().st_size > 10_000
    assert browser.errors() == []


def test_playing_moves_through_the_decisions(browser: Chromium, tmp_path: Path) -> None:
    recording = with_arena(tick_and_record(big_tree(), 40, tmp_path, period_ms=10))
    page = tmp_path / "view.html"
    write_view(recording, page)
    browser.open(page)
    browser.evaluate(
        "document.getElementById('speed').value = '8'; document.getElementById('play').click()"
    )
    reached = browser.evaluate(
        "new Promise(done => setTimeout(() => done(Number(document.body.dataset.decision)), 400))"
    )
    assert reached > 0
    assert browser.errors() == []


def test_an_evaluated_episode_draws_its_arena(browser: Chromium, tmp_path: Path) -> None:
    from mdrlbt.evaluation.evaluate import prepare, record

    tree = str(Path(__file__).resolve().parents[2] / "trees" / "exp1_bt.yaml")
    run = prepare(tree, 2, seed=1)
    recorder = record(run, 2, tree, seed=1)
    run.loop.run(2)
    recording = recorder.recording()
    page = tmp_path / "view.html"
    write_view(recording, page)
    browser.open(page)
    assert browser.evaluate("document.querySelectorAll('#episode option').length") == 2
    episode = recording.episodes[1]
    browser.evaluate("window.mdrlbtView.setEpisode(1)")
    middle = episode.decisions // 2
    assert browser.evaluate(SCRUB.replace("{k}", str(middle))) == middle
    expected = episode.statuses_at(middle, len(recording.nodes))
    statuses = ("IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED")
    shown = dict(browser.evaluate(STATUSES))
    assert shown == {n.uid: statuses[expected[n.uid]] for n in recording.nodes}
    assert browser.evaluate(ARENA_INK) > 1000
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    browser.screenshot(ARTIFACTS / "view_exp1_bt.png")
    assert browser.errors() == []
