"""Where a training or evaluation run's time goes, per control step, over a steady-state window.

    python bench/profile_run.py train [TREE] [--warm-up 20] [--seconds 30] [--steps N]
    python bench/profile_run.py eval TREE_OR_RUN [--warm-up 10] [--seconds 30]

Starts ``mdrlbt train`` (or ``eval``) in a subprocess, waits ``--warm-up`` seconds (imports,
building the world and the brains, the first updates), then samples the process's Python
stacks with ``py-spy`` for ``--seconds`` (every thread, idle ones left out) and sorts each
sample into the first bucket, in this order, whose function is on its stack:

=================  ============================================================================
update             the learners' updates (``PPO.update``, ``OffPolicyLearner.update``)
physics            ``mujoco.batch`` stepping (``Batch.step``)
rays               the ray casts (``Batch.ray`` and their encoding, ``RayFan.cast``)
observation        assembling the other observation groups (``World.observe_group``)
acting             the learners answering a batch of requests (``act``)
reward routing     per-step rewards and transitions (``after_world_step``, ``flush``, ``record``)
tree ticks         ticking the copies' trees (``tick_once``) outside the buckets above
loop and rules     the rest of the control step (``EpisodeLoop.step``/``measure_step``: goals,
                   task rules, resets, metrics)
other              whatever else the window caught (logging, checkpoints)
=================  ============================================================================

Prints each bucket's share of the samples and, for training, its time per env-step (the
window's env-steps read from the run's ``metrics.csv``, which gains a row every ~10k
steps). Sampling (100 Hz) costs the run a little; the shares, not the absolute times, are
the figure to quote.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

BUCKETS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("update", ("PPO.update", "OffPolicyLearner.update")),
    ("physics", ("Batch.step",)),
    ("rays", ("Batch.ray", "RayFan.cast")),
    ("observation", ("World.observe_group", "World.observe")),
    ("acting", ("PPO.act", "SAC.act", "DiscreteSAC.act", "OnnxPolicy.act")),
    (
        "reward routing",
        ("after_world_step", "Brain.flush", "PPO.record", "OffPolicyLearner.record"),
    ),
    ("tree ticks", ("tick_once",)),
    ("loop and rules", ("EpisodeLoop.step", "EpisodeLoop.measure_step", "EpisodeLoop.run")),
)
FRAME = re.compile(r"^(?P<function>[^ ]+) \((?P<file>[^:]+)(?::\d+)?\)$")


def bucket_of(frames: list[str]) -> str:
    functions = set()
    for frame in frames:
        match = FRAME.match(frame)
        function = match.group("function") if match else frame
        functions.add(function)
        functions.add(function.rpartition(".")[2])  # a marker without its class matches too
    for name, markers in BUCKETS:
        if any(marker in functions for marker in markers):
            return name
    return "other"


def read_samples(raw: Path) -> Counter[str]:
    counts: Counter[str] = Counter()
    for line in raw.read_text().splitlines():
        stack, _, count = line.rpartition(" ")
        if stack:
            counts[bucket_of(stack.split(";"))] += int(count)
    return counts


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("command", choices=("train", "eval"))
    parser.add_argument("target", nargs="?", default=str(ROOT / "trees" / "exp1_bt_ppo.yaml"))
    parser.add_argument("--warm-up", type=float, default=20.0)
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--steps", type=int, default=2_000_000, help="train: the budget")
    parser.add_argument("--episodes", type=int, default=32000, help="eval: the episodes")
    flags = parser.parse_args()

    with tempfile.TemporaryDirectory() as folder:
        work = Path(folder)
        if flags.command == "train":
            args = [
                "train",
                flags.target,
                "--steps",
                str(flags.steps),
                "--run-dir",
                str(work / "run"),
            ]
        else:
            args = ["eval", flags.target, "--episodes", str(flags.episodes)]
        log = (work / "log").open("w")
        env = dict(os.environ, PYTHONPATH=str(ROOT), COLUMNS="200")
        run = subprocess.Popen(
            [sys.executable, "-m", "mdrlbt.cli", *args],
            stdout=log,
            stderr=subprocess.STDOUT,
            env=env,
        )
        time.sleep(flags.warm_up)
        metrics = work / "run" / "metrics.csv"
        before = _last_steps(metrics)
        raw = work / "profile.txt"
        subprocess.run(
            ["py-spy", "record", "--pid", str(run.pid), "--duration", str(int(flags.seconds)),
             "--rate", "100", "--format", "raw", "--output", str(raw), "--nonblocking"],
            check=True, capture_output=True,
        )  # fmt: skip
        after = _last_steps(metrics)
        run.terminate()
        run.wait()
        counts = read_samples(raw)
    total = sum(counts.values())
    steps = None if before is None or after is None else after - before
    print(f"{' '.join(args[:2])}: {total} samples over {flags.seconds:.0f} s", end="")
    print(f", {steps} env-steps in the window" if steps else "")
    for name, _ in (*BUCKETS, ("other", ())):
        share = counts[name] / total if total else 0.0
        per_step = f"  {share * flags.seconds / steps * 1e6:7.1f} µs per env-step" if steps else ""
        print(f"  {name:15s} {share:6.1%}{per_step}")


def _last_steps(metrics: Path) -> int | None:
    """The env-steps of the last row of a run's metrics.csv, if it has one."""
    if not metrics.is_file():
        return None
    rows = metrics.read_text().splitlines()
    return int(rows[-1].split(",")[0]) if len(rows) > 1 else None


if __name__ == "__main__":
    main()
