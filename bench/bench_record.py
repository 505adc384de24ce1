"""What ``eval --record`` costs: the same evaluation with and without recording its first
episodes, wall time and CPU time side by side.

Each round evaluates TREE_OR_RUN over ``--episodes`` episodes twice, once plain and once
recording the first ``--record`` of them (writing the ``.mdrlrec`` file included), in
alternating order; the medians and their ratio are printed, with the load average, for the
wall time and for the process's CPU time (every thread's, MuJoCo's included), which another
process's load on the same cores disturbs far less than the wall time. The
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


def evaluate(
    path: str, episodes: int, envs: int, record: int, out: Path
) -> tuple[float, float, list]:
    """Wall and CPU seconds of one evaluation (building the world and trees included), and
    its scores."""
    start, cpu = time.perf_counter(), time.process_time()
    run = prepare(path, copies_for(episodes, envs), seed=0)
    recorder = record_episodes(run, record, path, seed=0) if record else None
    log = run.loop.run(episodes)
    if recorder is not None:
        write_recording(recorder.recording(), out)
    return time.perf_counter() - start, time.process_time() - cpu, log.scores.tolist()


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
                measured = evaluate(args.tree, args.episodes, args.envs, record, out)
                (recorded if record else plain).append(measured)
        size = out.stat().st_size
    assert all(scores == plain[0][2] for *_, scores in plain + recorded), "results differ"
    off, on = (statistics.median(m[0] for m in side) for side in (plain, recorded))
    cpu_off, cpu_on = (statistics.median(m[1] for m in side) for side in (plain, recorded))
    print(f"{args.tree}: {args.episodes} episodes, {args.envs} copies, {args.rounds} rounds")
    print(
        f"load average (1 min)          : {load_before:9.2f} before, {os.getloadavg()[0]:.2f} after"
    )
    print(f"eval                          : {off:9.1f} s")
    print(f"eval --record {args.record:<4}            : {on:9.1f} s ({size / 1e6:.2f} MB written)")
    print(f"cost of recording             : {on / off - 1:9.1%}")
    print(f"CPU time, plain / recorded    : {cpu_off:9.1f} s / {cpu_on:.1f} s")
    print(f"cost of recording in CPU time : {cpu_on / cpu_off - 1:9.1%}")
    pairs = zip(plain, recorded, strict=True)
    rounds = ", ".join(f"{a[0]:.1f}/{b[0]:.1f} ({a[1]:.1f}/{b[1]:.1f} CPU)" for a, b in pairs)
    print(f"rounds (plain/recorded, s)    : {rounds}")
    print("results with and without      :  identical")


if __name__ == "__main__":
    main()
