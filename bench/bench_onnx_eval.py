"""Greedy evaluation of trained runs with the torch and the onnx backend, side by side.

Each run is exported first (``mdrlbt.export``, into a temporary folder). Three ways of
evaluating it are compared, on the same seed, copies and episodes:

- ``torch``: ``mdrlbt eval RUN``, every brain acting through its learner (PPO's numpy
  mirror, SAC's torch actor);
- ``onnx run``: ``mdrlbt eval RUN --backend onnx``, every brain acting through onnxruntime
  from the model ``export`` writes for it, made from the learner the checkpoint restores;
- ``onnx folder``: ``mdrlbt eval FOLDER --backend onnx`` on the exported folder, every brain
  acting from its ``.onnx`` file, with neither torch nor a learner.

Printed per run: the episodes whose score and time equal torch's, and two timings, each the
median over ``--rounds`` rounds that alternate between the three (each round starting with
the next one, so that a load that rises within a round favours none):

- the loop: the seconds of ``loop.run`` (the world and brains are built before the clock
  starts, once per way, in this process);
- the command: the wall seconds of the whole ``mdrlbt eval ... --json`` in a fresh
  interpreter, imports and set-up included, as a user waits for it.

Then the acting alone: each brain answering a batch of ``--envs`` requests (observations
drawn around the normalizer's mean, every action allowed), microseconds per batch, learner
against onnxruntime. The machine is shared: give several rounds and read the medians.

Run: ``python bench/bench_onnx_eval.py RUN [RUN ...] [--episodes 2000] [--envs 256]
[--rounds 3]``; without RUN it trains trees/exp1_bt_ppo.yaml and trees/exp1_option_sac.yaml
for ``--steps`` each into a temporary folder first.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from mdrlbt.evaluation import copies_for, prepare
from mdrlbt.export.exporter import brain_model, export_run
from mdrlbt.export.onnx_backend import onnx_acting, prepare_exported
from mdrlbt.export.onnx_policy import OnnxPolicy
from mdrlbt.export.trained_brains import load_brains

CHECKOUT = Path(__file__).resolve().parents[1]
TREES = CHECKOUT / "trees"
WAYS = ("torch", "onnx run", "onnx folder")


def prepared(way: str, run: Path, folder: Path, episodes: int, envs: int, seed: int):  # noqa: ANN201
    copies = copies_for(episodes, envs)
    if way == "onnx folder":
        return prepare_exported(folder, copies, seed)
    return prepare(str(run), copies, seed, acting=onnx_acting(run) if way == "onnx run" else None)


def command(way: str, run: Path, folder: Path, episodes: int, envs: int, seed: int):  # noqa: ANN201
    """The wall seconds of the whole ``mdrlbt eval`` in a fresh interpreter, and its JSON."""
    target = [str(folder), "--backend", "onnx"] if way == "onnx folder" else [str(run)]
    if way == "onnx run":
        target += ["--backend", "onnx"]
    args = [*target, "--episodes", str(episodes), "--envs", str(envs), "--seed", str(seed)]
    env = {**os.environ, "PYTHONPATH": str(CHECKOUT)}
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "mdrlbt.cli", "eval", *args, "--json"],
        capture_output=True, text=True, env=env, check=True,
    )  # fmt: skip
    return time.perf_counter() - start, json.loads(done.stdout)


def acting_alone(run: Path, batch: int, calls: int = 2000) -> list[str]:
    """One line per brain: microseconds per batch of ``batch`` greedy decisions."""
    lines = []
    for name, brain in load_brains(run).brains.items():
        learner = brain.learner
        onnx = OnnxPolicy(brain_model(name, brain, run.name))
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
            f"{label(run)} | {name} ({kind}) | {batch} | {torch_us:.0f} | {onnx_us:.0f} | "
            f"{torch_us / onnx_us:.2f}x"
        )
    return lines


def label(run: Path) -> str:
    """``exp1_bt_ppo/seed_0`` for a seed folder of an experiment, the run's name otherwise."""
    return f"{run.parent.name}/{run.name}" if run.name.startswith("seed_") else run.name


def _speeds(medians: dict[str, float]) -> str:
    return " / ".join(f"{medians['torch'] / medians[way]:.2f}x" for way in WAYS[1:])


def compare(run: Path, folder: Path, args: argparse.Namespace) -> str:
    loops = {way: prepared(way, run, folder, args.episodes, args.envs, args.seed) for way in WAYS}
    loop_s: dict[str, list[float]] = {way: [] for way in WAYS}
    command_s: dict[str, list[float]] = {way: [] for way in WAYS}
    logs, summaries = {}, {}
    for round_index in range(args.rounds):
        turn = round_index % len(WAYS)  # each round starts with another way
        order = WAYS[turn:] + WAYS[:turn]
        for way in order:
            start = time.perf_counter()
            logs[way] = loops[way].loop.run(args.episodes)
            loop_s[way].append(time.perf_counter() - start)
        for way in order:
            wall, summaries[way] = command(way, run, folder, args.episodes, args.envs, args.seed)
            command_s[way].append(wall)
    torch_log = logs["torch"]
    same = [
        int(((log.scores == torch_log.scores) & (log.times == torch_log.times)).sum())
        for log in (logs["onnx run"], logs["onnx folder"])
    ]
    same_command = all(
        summaries[way]["score_mean"] == summaries["torch"]["score_mean"]
        and summaries[way]["time_mean"] == summaries["torch"]["time_mean"]
        for way in WAYS[1:]
    )
    loop_m = {way: statistics.median(values) for way, values in loop_s.items()}
    command_m = {way: statistics.median(values) for way, values in command_s.items()}
    return (
        f"{label(run)} | {same[0]}/{args.episodes} and {same[1]}/{args.episodes}"
        f"{'' if same_command else ' (commands differ!)'} | "
        f"{np.mean(torch_log.scores):.2f}/{np.mean(torch_log.times):.2f} s | "
        + " / ".join(f"{loop_m[way]:.1f}" for way in WAYS)
        + f" | {_speeds(loop_m)} | "
        + " / ".join(f"{command_m[way]:.1f}" for way in WAYS)
        + f" | {_speeds(command_m)}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="*", type=Path)
    parser.add_argument("--episodes", type=int, default=2000)
    parser.add_argument("--envs", type=int, default=256)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--steps", type=int, default=100_000, help="training steps without RUN")
    args = parser.parse_args()
    runs = list(args.runs)
    folder = Path(tempfile.mkdtemp(prefix="bench_onnx_"))
    if not runs:
        from mdrlbt.training import train

        for tree in ("exp1_bt_ppo", "exp1_option_sac"):
            train(TREES / f"{tree}.yaml", args.steps, folder / tree, seed=0)
            runs.append(folder / tree)
    exported = {}
    for index, run in enumerate(runs):
        # numbered: runs of different trees share names (``.../seed_0``)
        exported[run] = folder / "exported" / f"{index}_{run.name}"
        export_run(run, exported[run])
    print(f"{args.episodes} greedy episodes, {args.envs} copies, seed {args.seed}, "
          f"{args.rounds} rounds; load {os.getloadavg()[0]:.1f}")  # fmt: skip
    print(
        "run | same episodes as torch (onnx run and folder) | torch score/time | "
        "loop s: torch / onnx run / onnx folder | onnx speed (run / folder) | "
        "command s: torch / onnx run / onnx folder | onnx speed (run / folder)"
    )
    for run in runs:
        print(compare(run, exported[run], args), flush=True)
    print(f"load {os.getloadavg()[0]:.1f}")
    print("run | brain | batch | torch µs | onnx µs | onnx speed")
    for run in runs:
        for line in acting_alone(run, args.envs):
            print(line)


if __name__ == "__main__":
    main()
