"""Greedy evaluation of trained runs with the torch and the onnx backend, side by side.

For each run, rounds alternate between the backends: the same ``mdrlbt.evaluate.prepare``
(the same seed, copies and episodes), with every brain acting through its learner (torch:
PPO's numpy mirror, SAC's torch actor) or through its exported model in onnxruntime
(``mdrlbt.export.onnx_backend``, the model ``mdrlbt export`` writes). Printed per run: the
episodes whose score and time are the same under both backends, each backend's mean score
and time, and the median seconds of playing the episodes (the world and brains are built
before the clock starts) with their ratio. Then the acting alone: each brain answering a
batch of ``--envs`` requests (observations drawn around the normalizer's mean, every
action allowed), microseconds per batch, learner against onnxruntime. The machine is
shared: run it a few times.

Run: ``python bench/bench_onnx_eval.py RUN [RUN ...] [--episodes 2000] [--envs 256]
[--rounds 2]``; without RUN it trains trees/exp1_bt_ppo.yaml and trees/exp1_option_sac.yaml
for ``--steps`` each into a temporary folder first.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
from mdrlbt.evaluate import copies_for, prepare

from mdrlbt.export.exporter import brain_model
from mdrlbt.export.onnx_backend import onnx_acting
from mdrlbt.export.onnx_policy import OnnxPolicy
from mdrlbt.export.trained_brains import load_brains

TREES = Path(__file__).resolve().parents[1] / "trees"


def play(run: Path, backend: str, episodes: int, envs: int, seed: int):  # noqa: ANN201
    acting = onnx_acting(run) if backend == "onnx" else None
    prepared = prepare(str(run), copies_for(episodes, envs), seed, acting=acting)
    start = time.perf_counter()
    log = prepared.loop.run(episodes)
    return time.perf_counter() - start, log


def acting_alone(run: Path, batch: int, calls: int = 2000) -> list[str]:
    """One line per brain: microseconds per batch of ``batch`` greedy decisions."""
    lines = []
    for name, brain in load_brains(run).brains.items():
        learner = brain.learner
        onnx = OnnxPolicy(brain_model(name, brain, run.name).SerializeToString())
        policy = learner.inference_policy()
        rng = np.random.default_rng(0)
        shift = 0.0 if policy.normalization is None else policy.normalization.shift
        obs = (shift + rng.normal(size=(batch, policy.obs_size))).astype(np.float32)
        mask = np.ones((batch, policy.action_size), dtype=bool) if policy.discrete else None
        times = {"torch": [], "onnx": []}
        for _ in range(3):
            for backend, actor in (("torch", learner), ("onnx", onnx)):
                start = time.perf_counter()
                for _ in range(calls):
                    actor.act(obs, mask, deterministic=True)
                times[backend].append((time.perf_counter() - start) / calls * 1e6)
        torch_us, onnx_us = (statistics.median(times[k]) for k in ("torch", "onnx"))
        kind = f"{brain.settings.algorithm} {'discrete' if policy.discrete else 'continuous'}"
        lines.append(
            f"{run.name} | {name} ({kind}) | {batch} | {torch_us:.0f} | {onnx_us:.0f} | "
            f"{torch_us / onnx_us:.2f}x"
        )
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="*", type=Path)
    parser.add_argument("--episodes", type=int, default=2000)
    parser.add_argument("--envs", type=int, default=256)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--steps", type=int, default=100_000, help="training steps without RUN")
    args = parser.parse_args()
    runs = list(args.runs)
    if not runs:
        from mdrlbt.training import train

        folder = Path(tempfile.mkdtemp(prefix="bench_onnx_"))
        for tree in ("exp1_bt_ppo", "exp1_option_sac"):
            train(TREES / f"{tree}.yaml", args.steps, folder / tree, seed=0)
            runs.append(folder / tree)
    print(f"{args.episodes} greedy episodes, {args.envs} copies, seed {args.seed}; "
          f"load {os.getloadavg()[0]:.1f}")  # fmt: skip
    header = "run", "same episodes", "torch score/time", "onnx score/time", "torch s", "onnx s"
    print(" | ".join(header) + " | onnx speed")
    for run in runs:
        seconds = {"torch": [], "onnx": []}
        logs = {}
        for _ in range(args.rounds):
            for backend in ("torch", "onnx"):
                wall, logs[backend] = play(run, backend, args.episodes, args.envs, args.seed)
                seconds[backend].append(wall)
        torch_log, onnx_log = logs["torch"], logs["onnx"]
        same = int(
            ((torch_log.scores == onnx_log.scores) & (torch_log.times == onnx_log.times)).sum()
        )
        medians = {backend: statistics.median(values) for backend, values in seconds.items()}
        print(
            f"{run.name} | {same}/{args.episodes} | "
            f"{np.mean(torch_log.scores):.2f}/{np.mean(torch_log.times):.2f} s | "
            f"{np.mean(onnx_log.scores):.2f}/{np.mean(onnx_log.times):.2f} s | "
            f"{medians['torch']:.1f} | {medians['onnx']:.1f} | "
            f"{medians['torch'] / medians['onnx']:.2f}x"
        )
    print("run | brain | batch | torch µs | onnx µs | onnx speed")
    for run in runs:
        for line in acting_alone(run, args.envs):
            print(line)


if __name__ == "__main__":
    main()
