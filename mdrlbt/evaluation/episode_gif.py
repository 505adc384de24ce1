"""One episode of a tree drawn from above and written as an animated GIF.

MuJoCo's offscreen ``mujoco.Renderer`` needs an OpenGL context; where one can be made the
frames come from it (a camera looking straight down), otherwise (headless machines without
EGL/OSMesa) from a matplotlib drawing: walls as boxes, objects as discs in their scene
colours with their names, the agent with its heading and its trail. Used objects vanish.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

FRAME_SECONDS = 0.1


@dataclass(frozen=True)
class EpisodeTrace:
    """Everything drawn, one row per control step (the first row is the start)."""

    agent_xy: npt.NDArray[np.float64]  # (S, 2)
    agent_yaw: npt.NDArray[np.float64]  # (S,)
    object_xy: npt.NDArray[np.float64]  # (S, O, 2)
    visible: npt.NDArray[np.bool_]  # (S, O)
    times: npt.NDArray[np.float64]  # (S,)
    score: float


def record_episode(
    path: str, seed: int, checkpoint: Path | None = None, recording: Path | None = None
) -> tuple[EpisodeTrace, Any]:
    """Run one episode of the tree (or trained run, at its latest checkpoint or
    ``checkpoint``) at ``path`` in a one-copy world; the trace and world. With
    ``recording`` the episode is also written there as a recording (``mdrlbt view``)."""
    from mdrlbt.evaluation.evaluate import prepare, record

    run = prepare(path, 1, seed, checkpoint=checkpoint)
    recorder = None
    if recording is not None:
        recorder = record(
            run, 1, path, seed, checkpoint="" if checkpoint is None else str(checkpoint)
        )
        recorder.started(np.arange(1))
    world = run.world
    state = world.state
    rows: list[tuple[np.ndarray, float, np.ndarray, np.ndarray, float]] = []

    def snapshot() -> None:
        rows.append(
            (
                world.agent_xy[0].copy(),
                float(world.agent_yaw[0]),
                state.object_xy[0].copy(),
                state.visible[0].copy(),
                float(state.time[0]),
            )
        )

    snapshot()
    while len(run.loop.measure_step()) == 0:
        snapshot()
    snapshot()
    if recorder is not None and recording is not None:
        from mdrlbt.recording.format import write_recording

        recorder.ended(np.arange(1))
        write_recording(recorder.recording(), recording)
    trace = EpisodeTrace(
        agent_xy=np.array([r[0] for r in rows]),
        agent_yaw=np.array([r[1] for r in rows]),
        object_xy=np.array([r[2] for r in rows]),
        visible=np.array([r[3] for r in rows]),
        times=np.array([r[4] for r in rows]),
        score=float(world.scores()[0]),
    )
    return trace, world


def _draw_walls(axis: Any, world: Any) -> None:
    from matplotlib.patches import Rectangle

    walls = world.scene.walls
    for centre, half, cos, sin in zip(walls.centre, walls.half, walls.cos, walls.sin, strict=True):
        corner = centre - (cos * half[0] - sin * half[1], sin * half[0] + cos * half[1])
        angle = float(np.degrees(np.arctan2(sin, cos)))
        axis.add_patch(
            Rectangle(corner, 2 * half[0], 2 * half[1], angle=angle, color="0.45", zorder=1)
        )


def write_topdown_gif(trace: EpisodeTrace, world: Any, out: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.patches import Circle

    figure, axis = plt.subplots(figsize=(6, 6))
    _draw_walls(axis, world)
    extent = np.abs(np.concatenate([world.scene.walls.centre + world.scene.walls.half])).max()
    axis.set(xlim=(-extent, extent), ylim=(-extent, extent), aspect="equal")
    axis.set_xticks([])
    axis.set_yticks([])
    radii = [spec.radius for spec in world.config.objects.values()]
    discs = []
    labels = []
    for index, (name, colour) in enumerate(
        zip(world.rules.object_names, world.object_colours(), strict=True)
    ):
        disc = Circle(tuple(trace.object_xy[0, index]), radii[index], color=colour, zorder=2)
        axis.add_patch(disc)
        discs.append(disc)
        labels.append(axis.text(0, 0, name, fontsize=7, ha="center", va="bottom", zorder=4))
    agent = Circle(tuple(trace.agent_xy[0]), world.config.agent.radius, color="tab:blue", zorder=3)
    axis.add_patch(agent)
    (heading,) = axis.plot([], [], color="black", linewidth=2, zorder=4)
    (trail,) = axis.plot([], [], color="tab:blue", linewidth=1, alpha=0.6, zorder=2)
    caption = axis.set_title(title)

    def draw(frame: int) -> list[Any]:
        xy, yaw = trace.agent_xy[frame], trace.agent_yaw[frame]
        agent.center = tuple(xy)
        tip = xy + 0.6 * np.array([np.cos(yaw), np.sin(yaw)])
        heading.set_data([xy[0], tip[0]], [xy[1], tip[1]])
        trail.set_data(trace.agent_xy[: frame + 1, 0], trace.agent_xy[: frame + 1, 1])
        for index, (disc, label) in enumerate(zip(discs, labels, strict=True)):
            shown = bool(trace.visible[frame, index])
            disc.center = tuple(trace.object_xy[frame, index])
            disc.set_visible(shown)
            label.set_position(trace.object_xy[frame, index] + (0.0, radii[index]))
            label.set_visible(shown)
        caption.set_text(f"{title}  t = {trace.times[frame]:.1f} s")
        return [agent, heading, trail, *discs, *labels, caption]

    animation = FuncAnimation(figure, draw, frames=len(trace.times), blit=False)
    animation.save(str(out), writer=PillowWriter(fps=round(1 / FRAME_SECONDS)))
    plt.close(figure)


_NO_GL: list[bool] = []
"""Set once making a GL context failed: MuJoCo aborts the process on a second try."""


def _mujoco_renderer(world: Any) -> Any | None:
    """An offscreen renderer, or None where no OpenGL context can be made."""
    import warnings

    if _NO_GL:
        return None
    try:
        import mujoco

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return mujoco.Renderer(world.scene.model, height=480, width=480)
    except Exception:  # noqa: BLE001 - any GL failure means: draw with matplotlib instead
        _NO_GL.append(True)
        return None


def write_mujoco_gif(trace: EpisodeTrace, world: Any, renderer: Any, out: Path) -> None:
    import mujoco
    from PIL import Image

    model = world.scene.model
    data = mujoco.MjData(model)
    camera = mujoco.MjvCamera()
    camera.elevation, camera.azimuth = -90.0, 90.0
    camera.distance = 2.2 * float(np.abs(world.scene.walls.centre).max() + 1.0)
    frames = []
    address = world.scene.agent_qpos
    for step in range(len(trace.times)):
        data.qpos[address : address + 2] = trace.agent_xy[step]
        data.qpos[address + 2] = trace.agent_yaw[step]
        mocap = world.scene.object_mocap
        data.mocap_pos[mocap, :2] = trace.object_xy[step]
        data.mocap_pos[mocap, 2] = np.where(trace.visible[step], 0.3, -50.0)
        mujoco.mj_forward(model, data)
        renderer.update_scene(data, camera)
        frames.append(Image.fromarray(renderer.render()))
    duration = int(FRAME_SECONDS * 1000)
    frames[0].save(out, save_all=True, append_images=frames[1:], duration=duration, loop=0)


def render_episode(
    path: str,
    out: Path,
    seed: int = 0,
    checkpoint: Path | None = None,
    recording: Path | None = None,
) -> tuple[EpisodeTrace, str]:
    """Record one episode and write it to ``out`` (and as a recording to ``recording``);
    returns the trace and the renderer used (``"mujoco"`` or ``"matplotlib"``)."""
    trace, world = record_episode(path, seed, checkpoint, recording)
    renderer = _mujoco_renderer(world)
    if renderer is not None:
        write_mujoco_gif(trace, world, renderer, out)
        return trace, "mujoco"
    title = f"{Path(path).name} seed {seed}, final score {trace.score:.0f}"
    write_topdown_gif(trace, world, out, title)
    return trace, "matplotlib"
