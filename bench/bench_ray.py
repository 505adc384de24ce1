"""``eval --ray --workers 2`` against the local ``eval``, side by side in one run.

Both sides evaluate the same episodes of the same tree (``trees/exp1_bt.yaml`` unless
``--tree``) with the same seed, and get the same results episode by episode (checked each
round):

- local: ``evaluation.evaluate`` in this process, on ``--envs`` copies stepped on two
  MuJoCo threads, as ``mdrlbt eval`` runs;
- ray: ``cluster.sharded_eval.evaluate_on_ray``: ``--workers`` actors of one CPU each (one
  MuJoCo thread), the episodes in shards by index, the logs merged on the driver. Each
  round starts its actors afresh (process, imports, the run prepared in each), as
  ``mdrlbt eval --ray`` does;
- ray, warm actors: the same on actors started and prepared before the timer starts (and
  stopped after, since they hold the cluster's CPUs): the part that grows with the episodes.

Decisions are the control steps of the measured episodes (their simulated time over the
control period); both sides play the same ones. Rounds alternate; medians are printed with
the ratio ray / local and the load average (the machine may be shared: say so beside any
figure). The cluster is ``--ray`` (default ``local``: a Ray instance of ``--workers`` CPUs
started for the bench).

With ``--learner`` it measures instead what the README's scaling estimate for a distributed
PPO training rests on: for ``trees/exp1_bt_ppo.yaml`` at 32 copies, the seconds of one PPO
update of a full buffer against the seconds the copies take to collect it, and the bytes of
the weights and of a buffer of transitions.

With ``--train`` it measures training instead: ``training.train`` of ``--train-tree``
(``trees/exp1_bt_ppo.yaml``) for ``--steps`` steps on ``--train-envs`` copies (32),
locally and with ``--workers`` rollout workers on the cluster (``train --ray``), in
alternating rounds, each into a fresh run directory. It prints steps per second of the whole
call (preparing the run, starting the workers, checkpoints, metrics) and of the training
loop alone (from the moment the workers are ready), the updates each side made, and the
bytes a round sends out to each worker (the weights) and an update's transitions back (from
all workers; with PPO one round fills the buffer for one update).

Run: ``python bench/bench_ray.py [--episodes E] [--workers W] [--rounds R] [--ray ADDRESS]``,
``python bench/bench_ray.py --learner [--rounds R]`` or
``python bench/bench_ray.py --train [--steps S] [--train-envs N] [--workers W] [--rounds R]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import numpy as np

from mdrlbt.cluster import connect
from mdrlbt.cluster.connection import disconnect
from mdrlbt.cluster.sharded_eval import EvalTarget, WorkerPool, evaluate_on_ray
from mdrlbt.evaluation import evaluate
from mdrlbt.sim.world import World

TREE = str(Path(__file__).resolve().parents[1] / "trees" / "exp1_bt.yaml")
TREE_PPO = Path(__file__).resolve().parents[1] / "trees" / "exp1_bt_ppo.yaml"


def control_period(scenario: str) -> float:
    world = World(scenario, 1)
    return world.config.substeps * float(world.scene.model.opt.timestep)


def learner_figures(rounds: int) -> None:
    """Update against collection time of exp1_bt_ppo's navigator, and its bytes."""
    from mdrlbt.run.prepare import Learning, prepare

    tree = str(Path(__file__).resolve().parents[1] / "trees" / "exp1_bt_ppo.yaml")
    run = prepare(tree, 32, 0, brains=Learning(10_000_000))
    (spec,) = run.specs
    brain = run.brains[spec.name]
    parameters = sum(p.numel() for p in brain.learner.network.parameters())
    buffer = int(spec.settings.hyperparameters["buffer_size"])
    collect, update = [], []
    start = time.perf_counter()
    while len(update) < rounds + 1:
        before = len(brain.updates)
        step_started = time.perf_counter()
        run.loop.step()
        if len(brain.updates) > before:
            update.append(time.perf_counter() - step_started)
            collect.append(time.perf_counter() - start - update[-1])
            start = time.perf_counter()
    collect, update = collect[1:], update[1:]  # the first buffer also warms up
    transition = spec.world_obs_size + 6  # observation, action, log-prob, value, reward, ends
    print(f"{tree}: {spec.name}, {parameters:,} parameters, buffer {buffer}, 32 copies")
    print(f"load average (1 min)      : {os.getloadavg()[0]:10.2f}")
    print(f"weights                   : {4 * parameters:10,} bytes")
    print(f"a buffer of transitions   : {4 * transition * buffer:10,} bytes")
    print(f"collect a buffer          : {statistics.median(collect):10.2f} s (median)")
    print(f"one update of it          : {statistics.median(update):10.2f} s (median)")


def train_figures(args: argparse.Namespace) -> None:
    """``train`` locally against ``train --ray --workers W``, alternating rounds."""
    import tempfile

    from mdrlbt.cluster.ray_training import collector_on
    from mdrlbt.learning.checkpoints import read_checkpoint
    from mdrlbt.rl.learner_state import acting_state
    from mdrlbt.training import train
    from mdrlbt.training.trainer import LocalCollector

    ray = connect(args.ray, num_cpus=args.workers)
    envs = args.train_envs
    load_before = os.getloadavg()[0]
    whole: dict[str, list[float]] = {"local": [], "ray": []}
    loop: dict[str, list[float]] = {"local": [], "ray": []}
    updates: dict[str, list[int]] = {"local": [], "ray": []}
    back: list[int] = []
    weights_bytes = 0
    try:
        for _ in range(args.rounds):
            for side in ("local", "ray"):
                ready: list[float] = []
                rounds = collector_on(ray, args.workers, on_round=lambda c, r: back.append(
                    sum(result.nbytes for result in r)))  # fmt: skip
                make = LocalCollector if side == "local" else rounds

                def timed(prepared, make=make, ready=ready):
                    collector = make(prepared)
                    ready.append(time.perf_counter())
                    return collector

                with tempfile.TemporaryDirectory() as folder:
                    start = time.perf_counter()
                    result = train(args.train_tree, args.steps, Path(folder) / "run",
                                   n_envs=envs, collector=timed)  # fmt: skip
                    end = time.perf_counter()
                    payload = read_checkpoint(result.checkpoint)
                whole[side].append(result.steps / (end - start))
                loop[side].append(result.steps / (end - ready[0]))
                updates[side].append(int(payload["brains"]["navigator"]["counters"]["updates"]))
                if side == "ray" and not weights_bytes:
                    weights_bytes = _acting_bytes(args.train_tree, envs, acting_state)
    finally:
        disconnect()
    median = statistics.median
    print(
        f"{args.train_tree}: {args.steps:,} steps, {envs} copies, {args.workers} workers, "
        f"{args.rounds} rounds (medians), cluster {args.ray}"
    )
    print(f"load average (1 min)      : {load_before:10.2f} before, {os.getloadavg()[0]:.2f} after")
    for side, label in (("local", "local train"), ("ray", f"train --ray --workers {args.workers}")):
        print(
            f"{label:26}: {median(whole[side]):10,.0f} steps/s whole run, "
            f"{median(loop[side]):,.0f} in the loop, updates {updates[side]}"
        )
    ratio_whole = median(whole["ray"]) / median(whole["local"])
    ratio_loop = median(loop["ray"]) / median(loop["local"])
    print(
        f"ratio ray / local         : {ratio_whole:10.1%} whole run ({ratio_loop:.1%} in the loop)"
    )
    print(f"weights to each worker    : {weights_bytes:10,} bytes a round")
    per_update = sum(back) // max(sum(updates["ray"]), 1)
    print(f"transitions back (all)    : {per_update:10,} bytes an update (over the workers)")
    for side in ("local", "ray"):
        print(f"rounds {side:19}: " + " ".join(f"{r:,.0f}" for r in whole[side]))


def _acting_bytes(tree: str, envs: int, acting_state) -> int:
    """Bytes of the tensors one round's weights hold (every brain's acting state)."""
    import torch

    from mdrlbt.run.prepare import Learning, prepare

    run = prepare(tree, envs, 0, brains=Learning(10_000_000))
    total = 0
    for brain in run.brains.values():
        state = acting_state(brain.learner)
        parts = [*state["modules"].values(), state["normalizer"]]
        total += sum(v.numel() * v.element_size() for part in parts for v in part.values()
                     if isinstance(v, torch.Tensor))  # fmt: skip
    return total


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tree", default=TREE)
    parser.add_argument("--episodes", type=int, default=4096)
    parser.add_argument("--envs", type=int, default=256)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--ray", default="local", metavar="ADDRESS")
    parser.add_argument("--learner", action="store_true")
    parser.add_argument("--train", action="store_true")
    parser.add_argument("--train-tree", default=str(TREE_PPO))
    parser.add_argument("--steps", type=int, default=60_000)
    parser.add_argument("--train-envs", type=int, default=32)
    args = parser.parse_args()
    if args.learner:
        learner_figures(args.rounds)
        return
    if args.train:
        train_figures(args)
        return
    ray = connect(args.ray, num_cpus=args.workers)
    target = EvalTarget(str(Path(args.tree).resolve()), 0, args.envs)
    load_before = os.getloadavg()[0]
    local_rates, ray_rates, warm_rates = [], [], []
    decisions = 0
    try:
        for _ in range(args.rounds):
            start = time.perf_counter()
            summary, local_log = evaluate(args.tree, args.episodes, seed=0, envs=args.envs)
            local_seconds = time.perf_counter() - start
            start = time.perf_counter()
            _, ray_log = evaluate_on_ray(ray, target, args.episodes, args.workers)
            ray_seconds = time.perf_counter() - start
            warm = WorkerPool(ray, target, args.workers)
            # shards of at least --envs episodes: the measured run's copy count, prepared
            evaluate_on_ray(ray, target, 2 * args.workers * args.envs, args.workers, pool=warm)
            start = time.perf_counter()
            _, warm_log = evaluate_on_ray(ray, target, args.episodes, args.workers, pool=warm)
            warm_seconds = time.perf_counter() - start
            warm.close()
            for log in (ray_log, warm_log):
                np.testing.assert_array_equal(log.scores, local_log.scores)
                np.testing.assert_array_equal(log.times, local_log.times)
            decisions = round(float(local_log.times.sum()) / control_period(summary.scenario))
            local_rates.append(decisions / local_seconds)
            ray_rates.append(decisions / ray_seconds)
            warm_rates.append(decisions / warm_seconds)
    finally:
        disconnect()
    local, on_ray = statistics.median(local_rates), statistics.median(ray_rates)
    warmed = statistics.median(warm_rates)
    print(
        f"{args.tree}: {args.episodes} episodes ({decisions:,} decisions), envs {args.envs}, "
        f"{args.workers} workers, {args.rounds} rounds (medians), cluster {args.ray}"
    )
    print(f"load average (1 min)      : {load_before:10.2f} before, {os.getloadavg()[0]:.2f} after")
    print(f"local eval                : {local:10,.0f} decisions/s")
    print(f"eval --ray --workers {args.workers}    : {on_ray:10,.0f} decisions/s")
    print(f"  on warm actors          : {warmed:10,.0f} decisions/s")
    print(f"ratio ray / local         : {on_ray / local:10.1%} (warm actors {warmed / local:.1%})")
    for name, rates in (("local", local_rates), ("ray", ray_rates), ("warm", warm_rates)):
        print(f"rounds {name:19}: " + " ".join(f"{r:,.0f}" for r in rates))


if __name__ == "__main__":
    main()
