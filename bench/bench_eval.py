"""Evaluation speed of the hand-written BT (trees/exp1_bt.yaml), and of a trained tree
(Table 1's exp1_bt_ppo, seed 0), against the simulation floor.

Every side uses a ``World`` of N copies of fire_rescue_1:

- floor: per decision, the batch's physics substeps (``Batch.step(nstep=substeps)``) with
  contacts on for every copy, as a plain ``mujoco.batch`` loop steps them: what a
  controller pays at least without the contact gate (a tree of normal nodes needs no rays);
- floor with rays: the same, and the ray fan cast for every copy (``World.observe_rays``),
  which a policy observing rays needs at least;
- eval: the evaluation loop's steady state: tick the copies' trees (trees parked on a
  running MoveTo wait for the navigator), answer the MoveTo requests (``Navigator``) or the
  brains' (observations, a batched greedy ``act``), step the world (contact gate, physics,
  movers, rules), restart copies whose episode ended (re-placement; a new tree instance, or
  the trained tree halted).

Rounds alternate between the sides; the medians of env-decisions per second are printed
with the load average, and each eval side's ratio to its floor as the median over rounds of
the ratio to the floor measured just before it (the machine's speed drifts between rounds
by more than the sides differ). The machine is shared: run it a few times.

Run: ``python bench/bench_eval.py [--envs N] [--steps S] [--rounds R] [--run RUN]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

from mdrlbt.evaluation import prepare
from mdrlbt.run.prepare import PreparedRun

ROOT = Path(__file__).resolve().parents[1]
TREE = str(ROOT / "trees" / "exp1_bt.yaml")
TRAINED = str(ROOT / "experiments" / "results" / "runs" / "exp1_bt_ppo" / "seed_0")


def floor_round(run: PreparedRun, steps: int, rays: bool = False) -> float:
    world = run.world
    substeps = world.config.substeps
    start = time.perf_counter()
    for _ in range(steps):
        world.batch.step(nstep=substeps)
        if rays:
            world.observe_rays()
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
    parser.add_argument("--run", default=TRAINED, help="the trained run to evaluate")
    args = parser.parse_args()
    floor_run = prepare(TREE, args.envs, seed=0)
    floor_run.world.contact_gate.keep_on()
    load_before = os.getloadavg()[0]
    eval_run = prepare(TREE, args.envs, seed=0)
    trained_run = prepare(args.run, args.envs, seed=0)
    eval_round(eval_run, 20)  # warm-up: first placements, first instances
    eval_round(trained_run, 20)
    rounds: dict[str, list[float]] = {"floor": [], "rays": [], "bt": [], "trained": []}
    for _ in range(args.rounds):
        rounds["floor"].append(floor_round(floor_run, args.steps))
        rounds["rays"].append(floor_round(floor_run, args.steps, rays=True))
        rounds["bt"].append(eval_round(eval_run, args.steps))
        rounds["trained"].append(eval_round(trained_run, args.steps))
    floor, rays, bt, trained = (statistics.median(rounds[side]) for side in rounds)
    # each round's ratio to the floor measured just before it: the machine's speed drifts
    # between rounds by more than the sides differ
    bt_ratios = [b / f for b, f in zip(rounds["bt"], rounds["floor"], strict=True)]
    trained_ratios = [t / r for t, r in zip(rounds["trained"], rounds["rays"], strict=True)]
    name = f"{Path(args.run).parent.name}/{Path(args.run).name}"
    print(f"envs {args.envs}, {args.steps} decisions per round, {args.rounds} rounds (medians)")
    load_after = os.getloadavg()[0]
    print(f"load average (1 min)       : {load_before:12.2f} before, {load_after:.2f} after")
    print(f"physics floor, contacts on : {floor:12,.0f} env-decisions/s")
    print(f"the floor with rays        : {rays:12,.0f} env-decisions/s")
    print(f"eval exp1_bt               : {bt:12,.0f} env-decisions/s")
    print(f"eval {name:22}: {trained:12,.0f} env-decisions/s")
    for label, ratios in (
        ("exp1_bt / floor", bt_ratios),
        (f"{name} / floor with rays", trained_ratios),
    ):
        print(
            f"{label:38}: {statistics.median(ratios):6.1%} "
            f"(rounds {min(ratios):.1%} to {max(ratios):.1%})"
        )


if __name__ == "__main__":
    main()
