"""Training beside other CPU work: ``mdrlbt train`` quiet and with busy processes running,
side by side in one run.

    python bench/bench_under_load.py                  # 65,536 env-steps, 3 rounds, 1 hog
    python bench/bench_under_load.py --hogs 2 --tree trees/exp1_bt_sac.yaml

Each round trains the tree (``trees/exp1_bt_ppo.yaml`` unless ``--tree``; 32 copies, its
own settings) once on a quiet machine and once while ``--hogs`` processes spin in a pure
Python loop (one core each, as another user's job would take it), in alternating order, and
prints the medians and their ratio. Only the training is timed (the hogs start before the
clock). A training whose threads fight the hog (BLAS or torch threads spinning at their
barriers) falls far below half its quiet speed; one that shares the cores keeps about
``cores / (cores + hogs)`` of it, the machine's fair share.

Run it on an otherwise quiet machine: the "quiet" side must be quiet.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

# as the mdrlbt commands do (mdrlbt/cli/blas_threads.py), before numpy loads
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_train import N_ENVS, TREE, train_round  # noqa: E402

SPIN = "while True: pass"


def loaded_speed(tree: Path, steps: int, seed: int, hogs: int) -> float:
    spinning = [subprocess.Popen([sys.executable, "-c", SPIN]) for _ in range(hogs)]
    try:
        time.sleep(0.5)  # the hogs are running before the clock starts
        return train_round(tree, steps, seed)
    finally:
        for hog in spinning:
            hog.kill()
            hog.wait()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tree", type=Path, default=TREE)
    parser.add_argument("--steps", type=int, default=65_536, help="env-steps per side and round")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--hogs", type=int, default=1, help="busy processes beside the loaded side")
    flags = parser.parse_args()
    train_round(flags.tree, 2048, 99)  # untimed warm-up (torch._dynamo loads with the optimizer)
    load_before = os.getloadavg()[0]
    quiet: list[float] = []
    loaded: list[float] = []
    for round_index in range(flags.rounds):
        sides = [("quiet", quiet, 0), ("loaded", loaded, flags.hogs)]
        for name, speeds, hogs in reversed(sides) if round_index % 2 else sides:
            speeds.append(loaded_speed(flags.tree, flags.steps, round_index, hogs))
            print(f"round {round_index + 1}: {name}: {speeds[-1]:,.0f} env-steps/s", flush=True)
    quiet_median, loaded_median = statistics.median(quiet), statistics.median(loaded)
    cores = os.cpu_count() or 1
    print(f"{flags.tree.name}, {N_ENVS} copies, {flags.steps:,} env-steps, {flags.rounds} rounds "
          f"(medians), {flags.hogs} busy process(es) on {cores} cores")  # fmt: skip
    print(f"quiet                : {quiet_median:>10,.0f} env-steps/s")
    print(f"beside the busy ones : {loaded_median:>10,.0f} env-steps/s")
    print(f"ratio                : {loaded_median / quiet_median:>10.1%} "
          f"(a fair share of the cores: {cores / (cores + flags.hogs):.0%})")  # fmt: skip
    print(f"load average (1 min) : {load_before:.2f} before, {os.getloadavg()[0]:.2f} after")


if __name__ == "__main__":
    main()
