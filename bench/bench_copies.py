"""Training speed against the number of copies in one batch, beside the simulation floor at
each count, side by side in one run.

    python bench/bench_copies.py                          # 32, 64, 128, 256 copies
    python bench/bench_copies.py --copies 32,128 --steps 131072 --rounds 3

Each round trains ``trees/exp1_bt_ppo.yaml`` at its own settings (``mdrlbt train``'s path:
its buffers and minibatches are counted in decisions, so an update costs the same per
env-step at every count) with each number of copies, and steps the floor (the same copies
with random actions, observed as the tree observes them, no policy, no learning) with each;
rounds alternate the order, and the medians are printed with each count's share of its own
floor and its speed against 32 copies (``mdrlbt train``'s default). More copies make fewer,
larger physics and acting calls; they also make each copy's rollout shorter, which is a
question for learning, not for this bench.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # before numpy loads, as in bench_train

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import console  # noqa: E402
from bench_train import TREE, floor_round, mdrlbt_round, train_round  # noqa: E402
from rich.table import Table  # noqa: E402

DEFAULT_COPIES = (32, 64, 128, 256)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--copies", default=",".join(map(str, DEFAULT_COPIES)))
    parser.add_argument("--steps", type=int, default=65_536, help="env-steps per side and round")
    parser.add_argument("--rounds", type=int, default=3)
    flags = parser.parse_args()
    counts = [int(value) for value in flags.copies.split(",")]
    mdrlbt_round(2048, 99)  # untimed warm-up: the first optimizer loads torch._dynamo
    load_before = os.getloadavg()[0]
    train: dict[int, list[float]] = {count: [] for count in counts}
    floor: dict[int, list[float]] = {count: [] for count in counts}
    for round_index in range(flags.rounds):
        for count in reversed(counts) if round_index % 2 else counts:
            train[count].append(train_round(TREE, flags.steps, round_index, count))
            floor[count].append(floor_round(flags.steps, round_index, count))
            speeds = f"train {train[count][-1]:,.0f}, floor {floor[count][-1]:,.0f} env-steps/s"
            console.print(f"round {round_index + 1}: {count} copies: {speeds}")
    trained = {count: statistics.median(values) for count, values in train.items()}
    floors = {count: statistics.median(values) for count, values in floor.items()}
    base = trained[counts[0]]
    table = Table(title=f"Training {TREE.name} (its own settings), {flags.steps:,} env-steps "
                        f"per round, {flags.rounds} rounds (medians)")  # fmt: skip
    for column in ("copies", "train env-steps/s", "per round", "floor", "share of floor",
                   f"vs {counts[0]} copies"):  # fmt: skip
        table.add_column(column, justify="right")
    for count in counts:
        table.add_row(
            str(count),
            f"{trained[count]:,.0f}",
            " ".join(f"{value:,.0f}" for value in train[count]),
            f"{floors[count]:,.0f}",
            f"{trained[count] / floors[count]:.0%}",
            f"{trained[count] / base:.2f}x",
        )
    console.print(table)
    console.print(f"load average (1 min) {load_before:.2f} before, {os.getloadavg()[0]:.2f} after")


if __name__ == "__main__":
    main()
