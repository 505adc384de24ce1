"""Where an overlapped PPO update's time goes: the threads of one training with and without
``overlap_updates``, sampled by py-spy.

    python bench/profile_overlap.py [--steps 131072]

Trains ``bench_train``'s BT_ppo tree (the peer's PPO sizes) four times, each in a fresh
interpreter under ``py-spy record`` (100 Hz, every thread): without the setting, with it,
with it sampling only threads on a CPU, and with it under ``--gil`` (only the thread
holding the interpreter lock is sampled). Prints, from the sample counts: the seconds the
main thread ran (the run's wall time, start-up included), the seconds spent in
``PPO._learn`` (the update), each thread's seconds off a CPU (waiting for the lock, a core
or the other thread: the every-thread count less the CPU-only run's, so approximate), and
the seconds the update held the lock.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

RATE = 100
PY_SPY = shutil.which("py-spy") or str(Path(sys.executable).with_name("py-spy"))
THREADS = (("ppo-update", "update"), ("MainThread", "main"))
"""py-spy's thread label -> the name printed."""
TRAIN = """
import sys, tempfile
from pathlib import Path
sys.path.insert(0, {bench!r})
from bench_train import bench_tree, train_round
with tempfile.TemporaryDirectory() as folder:
    tree = bench_tree(Path(folder), overlap_updates={overlap})
    train_round(tree, {steps}, 0)
"""


def sampled(steps: int, overlap: bool, mode: str) -> Counter[str]:
    """Seconds of samples per (thread, what): ``all`` and ``learn`` (in ``PPO._learn``).
    ``mode``: ``--idle`` samples every thread (wall time), ``--gil`` only the one holding
    the lock, ``""`` only threads on a CPU (py-spy's default drops idle ones)."""
    code = TRAIN.format(bench=str(Path(__file__).resolve().parent), overlap=overlap, steps=steps)
    with tempfile.TemporaryDirectory() as folder:
        raw = Path(folder) / "samples.txt"
        command = [PY_SPY, "record", "--threads", *([mode] if mode else []), "--format", "raw",
                   "-r", str(RATE), "-o", str(raw), "--", sys.executable, "-c", code]  # fmt: skip
        subprocess.run(command, check=True, capture_output=True)
        seconds: Counter[str] = Counter()
        for line in raw.read_text().splitlines():
            stack, _, count = line.rpartition(" ")
            frames = stack.split(";")
            thread = next((name for key, name in THREADS if key in frames[0]), "other")
            value = int(count) / RATE
            seconds[f"{thread} all"] += value
            if any(frame.startswith("PPO._learn ") for frame in frames):
                seconds[f"{thread} learn"] += value
        return seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=131_072)
    flags = parser.parse_args()
    plain = sampled(flags.steps, overlap=False, mode="--idle")
    overlapped = sampled(flags.steps, overlap=True, mode="--idle")
    running = sampled(flags.steps, overlap=True, mode="")
    locked = sampled(flags.steps, overlap=True, mode="--gil")
    idle = {name: overlapped[f"{name} all"] - running[f"{name} all"] for name in ("main", "update")}
    print(f"{flags.steps:,} env-steps of the BT_ppo tree at the peer's PPO sizes")
    print(f"without overlap_updates: main thread {plain['main all']:.1f} s, "
          f"of which updates {plain['main learn']:.1f} s")  # fmt: skip
    print(f"with overlap_updates   : main thread {overlapped['main all']:.1f} s "
          f"(off a CPU about {idle['main']:.1f} s); update thread "
          f"{overlapped['update all']:.1f} s (off a CPU about {idle['update']:.1f} s), holding "
          f"the lock {locked['update all']:.1f} s "
          f"(main thread {locked['main all']:.1f} s)")  # fmt: skip


if __name__ == "__main__":
    main()
