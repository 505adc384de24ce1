"""Training throughput: ``mdrlbt train`` of trees/exp1_bt_ppo.yaml against Stable-Baselines3
PPO on the same fire_rescue_1 task, side by side, one run.

    /work/venv/bin/python bench/bench_train.py            # 60k env-steps per side, 2 rounds
    /work/venv/bin/python bench/bench_train.py --quick    # 16k env-steps, 1 round

Both sides train the same number of copies (32) with the same PPO sizes: 8192-step rollouts
(256 per copy), 3 epochs of 512-sample minibatches, a 128x128 ReLU MLP, observation
normalization and one OpenBLAS thread. Torch threads: mdrlbt runs as ``mdrlbt train`` does
(torch's default, one per core: it acts with numpy, so torch only runs in the updates, while
the physics threads are idle); SB3 runs with 1 and with 2 torch threads and the faster of
the two is the baseline of the ratios. mdrlbt runs the behavior tree
(three ``Learn`` nodes; rays, target, self); SB3 runs the flat gym task through
``mdrlbt.sim.sb3_vec_env`` (rays, self, tasks, targets: a larger observation, the same
physics and ray casts). steps/s counts env-steps (control steps of all copies) per
wall-clock second, collection and updates, from construction to the end of training,
after an untimed warm-up of both; rounds alternate the sides and the median is printed.

The physics and the ray casts (the same calls on both sides) bound what either can reach, so
a third line measures that floor: the same 32 copies stepped with random move4 actions and
observed as the tree observes them (rays, target, self), resets included, with no policy and
no learning. ``floor / SB3`` is the most any trainer could gain over SB3 on this task.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
from pathlib import Path

# as the mdrlbt commands do (mdrlbt/commands/__init__.py): numpy's OpenBLAS threads spin
# against MuJoCo's on two cores; set before numpy loads, for both sides alike
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import torch  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import console, timed  # noqa: E402
from rich.table import Table  # noqa: E402

TREE = Path(__file__).resolve().parents[1] / "trees" / "exp1_bt_ppo.yaml"
N_ENVS = 32
ROLLOUT_PER_COPY = 256
BATCH = 512
EPOCHS = 3


def mdrlbt_round(steps: int, seed: int) -> float:
    from mdrlbt.training import train

    with tempfile.TemporaryDirectory() as run_dir:
        run = lambda: train(  # noqa: E731
            TREE, steps, Path(run_dir) / "run", seed=seed, n_envs=N_ENVS,
            checkpoint_every=10 * steps, log_every=10 * steps,
        )  # fmt: skip
        result, seconds = timed(run)
    return result.steps / seconds


def floor_round(steps: int, seed: int) -> float:
    import numpy as np

    from mdrlbt.sim.world import World

    def run() -> int:
        world = World("fire_rescue_1", N_ENVS, seed=seed)
        rng = np.random.default_rng(seed)
        world.reset()
        for _ in range(steps // N_ENVS):
            world.set_actions(rng.integers(0, 4, N_ENVS))
            world.step()
            world.observe(["rays", "target", "self"])
            finished = world.state.finished
            if finished.any():
                world.reset(finished)
        return steps // N_ENVS * N_ENVS

    stepped, seconds = timed(run)
    return stepped / seconds


def sb3_round(steps: int, seed: int) -> float:
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    from mdrlbt.sim.sb3_vec_env import WorldVecEnv

    def run() -> PPO:
        env = VecNormalize(WorldVecEnv(N_ENVS, "fire_rescue_1", seed=seed), norm_reward=False)
        model = PPO(
            "MlpPolicy",
            env,
            n_steps=ROLLOUT_PER_COPY,
            batch_size=BATCH,
            n_epochs=EPOCHS,
            learning_rate=3e-4,
            ent_coef=5e-3,
            policy_kwargs={"net_arch": [128, 128], "activation_fn": torch.nn.ReLU},
            seed=seed,
            device="cpu",
        )
        return model.learn(total_timesteps=steps)

    model, seconds = timed(run)
    return model.num_timesteps / seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="16k env-steps, one round")
    parser.add_argument("--steps", type=int, default=None, help="env-steps per side and round")
    parser.add_argument("--rounds", type=int, default=None, help="rounds (default 2)")
    flags = parser.parse_args()
    steps = flags.steps or (16_384 if flags.quick else 65_536)
    rounds = flags.rounds or (1 if flags.quick else 2)
    # untimed warm-up of both sides: the first optimizer loads torch._dynamo (seconds), and
    # whichever side ran first would pay for it
    mdrlbt_round(2048, 99)
    sb3_round(2048, 99)
    cores = torch.get_num_threads()
    trainers = [
        (f"mdrlbt train (BT_ppo tree), {cores} torch threads", mdrlbt_round, cores),
        ("Stable-Baselines3 PPO, 1 torch thread", sb3_round, 1),
        ("Stable-Baselines3 PPO, 2 torch threads", sb3_round, 2),
    ]
    floor = ("simulation floor (no learning)", floor_round, 1)
    speeds: dict[str, list[float]] = {name: [] for name, _, _ in [*trainers, floor]}
    for round_index in range(rounds):
        sides = [*(reversed(trainers) if round_index % 2 else trainers), floor]
        for name, measure, threads in sides:
            torch.set_num_threads(threads)
            speeds[name].append(measure(steps, round_index))
            console.print(f"round {round_index + 1}: {name}: {speeds[name][-1]:,.0f} env-steps/s")
    base = max(statistics.median(speeds[name]) for name, _, _ in trainers[1:])
    table = Table(title=f"Training fire_rescue_1, {N_ENVS} copies, {steps:,} env-steps per round")
    for column in ("implementation", "env-steps/s (median)", "per round", "ratio vs SB3"):
        table.add_column(column, justify="left" if column == "implementation" else "right")
    for name, values in speeds.items():
        median = statistics.median(values)
        rounds_text = " ".join(f"{value:,.0f}" for value in values)
        table.add_row(name, f"{median:,.0f}", rounds_text, f"{median / base:.2f}x")
    console.print(table)
    ceiling = statistics.median(speeds[floor[0]]) / base
    console.print(f"ratios are against the faster SB3; floor / SB3 = {ceiling:.2f}x is the most")
    console.print("any trainer could gain over it on this task")


if __name__ == "__main__":
    main()
