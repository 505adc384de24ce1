"""What ``eval --record`` costs: the same evaluation with and without recording its first
episodes, wall time side by side.

Each round evaluates TREE_OR_RUN over ``--episodes`` episodes twice, once plain and once
recording the first ``--record`` of them (writing the ``.mdrlrec`` file included), in
alternating order; the medians and their ratio are printed, with the load average. The
recorded copies are read only while their episodes run, so the cost sits in the first
episodes: ``--episodes`` near ``--record`` shows the cost while recording, the default
32000 the cost of a whole evaluation (the issue's bound: at most 10 % more).

Run: ``python bench/bench_record.py [TREE_OR_RUN] [--episodes 32000] [--record 16]
[--envs 256] [--rounds 1]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

from mdrlbt.evaluation.evaluate import copies_for, prepare
from mdrlbt.evaluation.evaluate import record as record_episodes
from mdrlbt.recording.format import write_recording

TREE = str(Path(__file__).resolve().parents[1] / "trees" / "exp1_bt.yaml")


def evaluate(path: str, episodes: int, envs: int, record: int, out: Path) -> tuple[float, list]:
    """Seconds for one evaluation (building the world and trees included) and its scores."""
    start = time.perf_counter()
    run = prepare(path, copies_for(episodes, envs), seed=0)
    recorder = record_episodes(run, record, path, seed=0) if record else None
    log = run.loop.run(episodes)
    if recorder is not None:
        write_recording(recorder.recording(), out)
    return time.perf_counter() - start, log.scores.tolist()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tree", nargs="?", default=TREE, help="a tree file or a run directory")
    parser.add_argument("--episodes", type=int, default=32000)
    parser.add_argument("--record", type=int, default=16)
    parser.add_argument("--envs", type=int, default=256)
    parser.add_argument("--rounds", type=int, default=1)
    args = parser.parse_args()
    load_before = os.getloadavg()[0]
    plain, recorded = [], []
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "bench.mdrlrec"
        evaluate(args.tree, min(args.episodes, args.record), args.envs, args.record, out)  # warm-up
        for index in range(args.rounds):
            order = (0, args.record) if index % 2 == 0 else (args.record, 0)
            for record in order:
                seconds, scores = evaluate(args.tree, args.episodes, args.envs, record, out)
                (recorded if record else plain).append((seconds, scores))
        size = out.stat().st_size
    assert all(scores == plain[0][1] for _, scores in plain + recorded), "results differ"
    off = statistics.median(s for s, _ in plain)
    on = statistics.median(s for s, _ in recorded)
    print(f"{args.tree}: {args.episodes} episodes, {args.envs} copies, {args.rounds} rounds")
    print(
        f"load average (1 min)          : {load_before:9.2f} before, {os.getloadavg()[0]:.2f} after"
    )
    print(f"eval                          : {off:9.1f} s")
    print(f"eval --record {args.record:<4}            : {on:9.1f} s ({size / 1e6:.2f} MB written)")
    print(f"cost of recording             : {on / off - 1:9.1%}")
    rounds = ", ".join(f"{a:.1f}/{b:.1f}" for (a, _), (b, _) in zip(plain, recorded, strict=True))
    print(f"rounds (plain/recorded, s)    : {rounds}")
    print("results with and without      :  identical")


if __name__ == "__main__":
    main()
