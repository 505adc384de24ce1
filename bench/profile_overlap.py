"""Where an overlapped PPO update's time goes: the threads of one training with and without
``overlap_updates``, sampled by py-spy.

    python bench/profile_overlap.py [--steps 131072]

Trains ``bench_train``'s BT_ppo tree (the peer's PPO sizes) three times, each in a fresh
interpreter under ``py-spy record`` (100 Hz, every thread, idle samples kept): without the
setting, with it, and with it under ``--gil`` (only the thread holding the interpreter lock
is sampled). Prints, from the sample counts: the seconds the main thread ran (the run's
wall time, start-up included), the seconds spent in ``PPO._learn`` (the update), the update
thread's idle seconds, and the seconds it held the lock. If the lock limited the overlap,
the update thread would hold it much of its time or wait on it (idle); if the cores do, it
runs busy but slower than the same updates between rollouts.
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


def sampled(steps: int, overlap: bool, gil: bool) -> Counter[str]:
    """Seconds of samples per (thread, what): ``all``, ``learn``, ``idle``."""
    code = TRAIN.format(bench=str(Path(__file__).resolve().parent), overlap=overlap, steps=steps)
    with tempfile.TemporaryDirectory() as folder:
        raw = Path(folder) / "samples.txt"
        flags = ["--gil"] if gil else ["--idle"]
        command = [PY_SPY, "record", "--threads", *flags, "--format", "raw", "-r", str(RATE),
                   "-o", str(raw), "--", sys.executable, "-c", code]  # fmt: skip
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
            if "(idle)" in frames[-1] or frames[-1].startswith(("wait ", "acquire")):
                seconds[f"{thread} idle"] += value
        return seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=131_072)
    flags = parser.parse_args()
    plain = sampled(flags.steps, overlap=False, gil=False)
    overlapped = sampled(flags.steps, overlap=True, gil=False)
    locked = sampled(flags.steps, overlap=True, gil=True)
    print(f"{flags.steps:,} env-steps of the BT_ppo tree at the peer's PPO sizes")
    print(f"without overlap_updates: main thread {plain['main all']:.1f} s, "
          f"of which updates {plain['main learn']:.1f} s")  # fmt: skip
    print(f"with overlap_updates   : main thread {overlapped['main all']:.1f} s "
          f"(idle {overlapped['main idle']:.1f} s); update thread {overlapped['update all']:.1f} s "
          f"(idle {overlapped['update idle']:.1f} s), holding the lock "
          f"{locked['update all']:.1f} s (main thread {locked['main all']:.1f} s)")  # fmt: skip


if __name__ == "__main__":
    main()
