"""Evaluation speed of the hand-written BT (trees/exp1_bt.yaml) against the physics floor.

Both sides use a ``World`` of N copies of fire_rescue_1:

- floor: per decision, the batch's physics substeps (``Batch.step(nstep=substeps)``) with
  contacts on for every copy, as a plain ``mujoco.batch`` loop steps them: what a
  controller pays at least without the contact gate (a tree of normal nodes needs no rays);
- eval: the evaluation loop's steady state: tick every copy's tree, answer the MoveTo
  requests (``Navigator``), step the world (contact gate, physics, movers, rules), restart
  copies whose episode ended (new tree instance, re-placement).

Rounds alternate between the two; the medians of env-decisions per second are printed with
their ratio (eval / floor) and the load average. The machine is shared: run it a few times.

Run: ``python bench/bench_eval.py [--envs N] [--steps S] [--rounds R]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

from mdrlbt.evaluation import prepare
from mdrlbt.run.prepare import PreparedRun

TREE = str(Path(__file__).resolve().parents[1] / "trees" / "exp1_bt.yaml")


def floor_round(run: PreparedRun, steps: int) -> float:
    world = run.world
    substeps = world.config.substeps
    start = time.perf_counter()
    for _ in range(steps):
        world.batch.step(nstep=substeps)
    return steps * world.n_envs / (time.perf_counter() - start)


def eval_round(run: PreparedRun, steps: int) -> float:
    loop = run.loop
    start = time.perf_counter()
    for _ in range(steps):
        ended = loop.measure_step()
        if len(ended):
            loop.end_episodes(ended)
            loop.begin_episodes(ended)
    return steps * run.world.n_envs / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--envs", type=int, default=256)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args()
    floor_run = prepare(TREE, args.envs, seed=0)
    floor_run.world.contact_gate.keep_on()
    load_before = os.getloadavg()[0]
    eval_run = prepare(TREE, args.envs, seed=0)
    eval_round(eval_run, 20)  # warm-up: first placements, first instances
    floors, evals = [], []
    for _ in range(args.rounds):
        floors.append(floor_round(floor_run, args.steps))
        evals.append(eval_round(eval_run, args.steps))
    floor, evaluated = statistics.median(floors), statistics.median(evals)
    print(f"envs {args.envs}, {args.steps} decisions per round, {args.rounds} rounds (medians)")
    load_after = os.getloadavg()[0]
    print(f"load average (1 min)       : {load_before:12.2f} before, {load_after:.2f} after")
    print(f"physics floor, contacts on : {floor:12,.0f} env-decisions/s")
    print(f"eval exp1_bt               : {evaluated:12,.0f} env-decisions/s")
    print(f"ratio eval / floor         : {evaluated / floor:12.1%}")
    spread = (max(evals) - min(evals)) / evaluated
    print(f"spread of eval rounds      : {spread:12.0%} of the median")


if __name__ == "__main__":
    main()
