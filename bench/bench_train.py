"""Training throughput: ``mdrlbt train`` of trees/exp1_bt_ppo.yaml against Stable-Baselines3
PPO on the same fire_rescue_1 task, side by side, one run.

    python bench/bench_train.py            # 65,536 env-steps per side, 2 rounds
    python bench/bench_train.py --quick    # 16,384 env-steps, 1 round

Every side trains 32 copies with the same PPO sizes: 8192-step rollouts (256 per copy),
3 epochs of 512-sample minibatches, a 128x128 ReLU MLP, observation normalization, one
OpenBLAS thread. Sides:

- mdrlbt: the behavior tree (three ``Learn`` nodes sharing a brain; rays, target, self) at
  those sizes (``bench_tree``: the tree's own settings hold each decision 3 steps), as
  ``mdrlbt train`` runs it (its learners pin torch to one thread, so that a seed gives the
  same run anywhere);
- mdrlbt with updates overlapped: the same tree with ``overlap_updates: true``, each PPO
  update in a thread while the next rollout is collected (one update of policy lag);
- mdrlbt with discrete SAC: trees/exp1_bt_sac.yaml, the same tree with a SAC brain at the
  settings that learn the task (no SB3 peer: SB3's SAC is continuous only);
- SB3 on the gym env: ``make_vec_env("mdrlbt/FireRescue1-v0", n_envs=32)``, what an
  SB3 user writes for a gymnasium task (a ``DummyVecEnv`` of single-copy envs);
- SB3 on the batched VecEnv: ``mdrlbt.sim.sb3_vec_env.WorldVecEnv``, all 32 copies on one
  ``mujoco.batch.Batch``, the fastest way we know to feed SB3 this task;
- the simulation floor: the same 32 copies stepped with random move4 actions and observed
  as the tree observes them (rays, target, self), resets included, with no policy and no
  learning: what any trainer pays at least. ``floor / SB3`` bounds the ratio any trainer
  could reach.

Each SB3 side runs with 1 and with 2 torch threads and the faster counts. The flat SB3 task
observes rays, self, tasks and targets (a larger observation, the same physics and ray
casts). steps/s counts env-steps (control steps of all copies) per wall-clock second,
collection and updates, from construction to the end of training, after an untimed warm-up;
rounds alternate the order of the sides and the medians are printed.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

# as the mdrlbt commands do (mdrlbt/cli/blas_threads.py): numpy's OpenBLAS threads spin
# against MuJoCo's on two cores; set before numpy loads, for every side alike
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import torch  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import console, timed  # noqa: E402
from rich.table import Table  # noqa: E402

TREE = Path(__file__).resolve().parents[1] / "trees" / "exp1_bt_ppo.yaml"
SAC_TREE = TREE.with_name("exp1_bt_sac.yaml")
N_ENVS = 32
ROLLOUT_PER_COPY = 256
BATCH = 512
EPOCHS = 3
GYM_ID = "mdrlbt/FireRescue1-v0"


FLOOR_CPU: list[float] = []
"""CPU seconds per env-step of each floor round: every thread of the process (MuJoCo's)."""
UPDATE_CPU: list[float] = []
"""CPU seconds per env-step that the PPO updates of each ``mdrlbt train`` round took."""


def train_round(
    tree: Path, steps: int, seed: int, n_envs: int = N_ENVS, update_cpu: list[float] | None = None
) -> float:
    """env-steps/s of one training; with ``update_cpu``, the CPU seconds per env-step its PPO
    updates took are appended to it (each update on the clock of the thread it runs in)."""
    from mdrlbt.rl.ppo import PPO
    from mdrlbt.training import train

    learn, spent = PPO._learn, [0.0]

    def timed_learn(self: PPO, *args: object) -> dict[str, float]:
        start = time.thread_time()
        try:
            return learn(self, *args)  # type: ignore[arg-type]
        finally:
            spent[0] += time.thread_time() - start

    PPO._learn = timed_learn  # type: ignore[method-assign]
    try:
        with tempfile.TemporaryDirectory() as run_dir:
            run = lambda: train(  # noqa: E731
                tree, steps, Path(run_dir) / "run", seed=seed, n_envs=n_envs,
                checkpoint_every=10 * steps, log_every=10 * steps,
            )  # fmt: skip
            result, seconds = timed(run)
    finally:
        PPO._learn = learn  # type: ignore[method-assign]
    if update_cpu is not None:
        update_cpu.append(spent[0] / result.steps)
    return result.steps / seconds


def bench_tree(folder: Path, overlap_updates: bool = False) -> Path:
    """trees/exp1_bt_ppo.yaml at the SB3 side's PPO sizes (8192-decision rollouts, 3 epochs
    of 512-sample minibatches, a decision every control step), so that both sides do the
    same work per env-step; the tree's own settings (8 epochs, 4096-decision buffers,
    decisions held 3 steps) would make 3x fewer decisions and flatter ours. With
    ``overlap_updates`` each update runs while the next rollout is collected."""
    from ruamel.yaml import YAML

    yaml = YAML()
    doc = yaml.load(TREE.read_text())
    brain = doc["brains"]["navigator"]
    brain["hyperparameters"].update(
        batch_size=BATCH, buffer_size=N_ENVS * ROLLOUT_PER_COPY, num_epoch=EPOCHS
    )
    brain.pop("action_repeat", None)
    if overlap_updates:
        brain["overlap_updates"] = True
    path = folder / TREE.name
    with path.open("w") as out:
        yaml.dump(doc, out)
    return path


def mdrlbt_round(steps: int, seed: int) -> float:
    with tempfile.TemporaryDirectory() as folder:
        return train_round(bench_tree(Path(folder)), steps, seed, update_cpu=UPDATE_CPU)


def mdrlbt_overlapped_round(steps: int, seed: int) -> float:
    with tempfile.TemporaryDirectory() as folder:
        return train_round(bench_tree(Path(folder), overlap_updates=True), steps, seed)


def mdrlbt_sac_round(steps: int, seed: int) -> float:
    """The BT_sac tree at its own settings (discrete SAC, n-step 5, action repeat 3): the
    update-to-data ratio that learns fire_rescue_1 (README, Defaults). SB3 has no discrete
    SAC, so this row has no peer; the floor beside it bounds it."""
    return train_round(SAC_TREE, steps, seed)


def _sb3_round(make_env: Callable[[int], object], steps: int, seed: int) -> float:
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecNormalize

    def run() -> PPO:
        env = VecNormalize(make_env(seed), norm_reward=False)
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


def _gym_vec_env(seed: int) -> object:
    from stable_baselines3.common.env_util import make_vec_env

    import mdrlbt.sim.envs  # noqa: F401  (registers the ids)

    return make_vec_env(GYM_ID, n_envs=N_ENVS, seed=seed, env_kwargs={"render_mode": None})


def _batched_vec_env(seed: int) -> object:
    from mdrlbt.sim.sb3_vec_env import WorldVecEnv

    return WorldVecEnv(N_ENVS, "fire_rescue_1", seed=seed)


def sb3_gym_round(steps: int, seed: int) -> float:
    return _sb3_round(_gym_vec_env, steps, seed)


def sb3_batched_round(steps: int, seed: int) -> float:
    return _sb3_round(_batched_vec_env, steps, seed)


def floor_round(steps: int, seed: int, n_envs: int = N_ENVS) -> float:
    import numpy as np

    from mdrlbt.sim.world import World

    def run() -> int:
        world = World("fire_rescue_1", n_envs, seed=seed)
        rng = np.random.default_rng(seed)
        world.reset()
        for _ in range(steps // n_envs):
            world.set_actions(rng.integers(0, 4, n_envs))
            world.step()
            world.observe(["rays", "target", "self"])
            finished = world.state.finished
            if finished.any():
                world.reset(finished)
        return steps // n_envs * n_envs

    cpu = time.process_time()
    stepped, seconds = timed(run)
    FLOOR_CPU.append((time.process_time() - cpu) / stepped)
    return stepped / seconds


@dataclass(frozen=True)
class Side:
    name: str
    group: str
    """Sides of one group are one implementation under different torch thread counts."""
    measure: Callable[[int, int], float]
    threads: int


def sides() -> list[Side]:
    return [
        Side("mdrlbt train (BT_ppo tree), 1 torch thread", "mdrlbt", mdrlbt_round, 1),
        Side(
            "mdrlbt train (BT_ppo tree), updates overlapped",
            "mdrlbt_overlapped",
            mdrlbt_overlapped_round,
            1,
        ),
        Side("mdrlbt train (BT_sac tree), 1 torch thread", "mdrlbt_sac", mdrlbt_sac_round, 1),
        *(
            Side(
                f"SB3 PPO, {label}, {threads} torch thread{'s' * (threads > 1)}",
                group,
                measure,
                threads,
            )  # fmt: skip
            for group, label, measure in (
                ("sb3_gym", "gym env", sb3_gym_round),
                ("sb3_batched", "batched VecEnv", sb3_batched_round),
            )
            for threads in (1, 2)
        ),
        Side("simulation floor (no policy, no learning)", "floor", floor_round, 1),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="16k env-steps, one round")
    parser.add_argument("--steps", type=int, default=None, help="env-steps per side and round")
    parser.add_argument("--rounds", type=int, default=None, help="rounds (default 2)")
    flags = parser.parse_args()
    steps = flags.steps or (16_384 if flags.quick else 65_536)
    rounds = flags.rounds or (1 if flags.quick else 2)
    every = sides()
    # untimed warm-up: the first optimizer loads torch._dynamo (seconds), and whichever side
    # ran first would pay for it
    mdrlbt_round(2048, 99)
    sb3_batched_round(2048, 99)
    load_before = os.getloadavg()[0]
    speeds: dict[str, list[float]] = {side.name: [] for side in every}
    for round_index in range(rounds):
        for side in reversed(every) if round_index % 2 else every:
            torch.set_num_threads(side.threads)
            speeds[side.name].append(side.measure(steps, round_index))
            console.print(f"round {round_index + 1}: {side.name}: "
                          f"{speeds[side.name][-1]:,.0f} env-steps/s")  # fmt: skip
    median = {name: statistics.median(values) for name, values in speeds.items()}
    best = {}
    for side in every:
        best[side.group] = max(best.get(side.group, 0.0), median[side.name])
    table = Table(title=f"Training fire_rescue_1, {N_ENVS} copies, {steps:,} env-steps per round")
    columns = ("side", "env-steps/s (median)", "per round", "vs SB3 gym env", "vs SB3 batched")
    for column in columns:
        table.add_column(column, justify="left" if column == "side" else "right")
    for side in every:
        value = median[side.name]
        rounds_text = " ".join(f"{v:,.0f}" for v in speeds[side.name])
        table.add_row(
            side.name,
            f"{value:,.0f}",
            rounds_text,
            f"{value / best['sb3_gym']:.2f}x",
            f"{value / best['sb3_batched']:.2f}x",
        )
    console.print(table)
    console.print(
        f"ratios are against each SB3 side's faster thread count; load average (1 min) "
        f"{load_before:.2f} before, {os.getloadavg()[0]:.2f} after"
    )
    # A training does at least the floor's work and its updates' on these cores: however its
    # threads are scheduled, it cannot be faster than cores / (CPU seconds per env-step).
    cores = len(os.sched_getaffinity(0))
    floor_cpu, update_cpu = statistics.median(FLOOR_CPU), statistics.median(UPDATE_CPU)
    ceiling = min(cores / (floor_cpu + update_cpu), best["floor"])
    console.print(
        f"ceiling on {cores} cores: the floor's {floor_cpu * 1e6:.1f} CPU-us per env-step (all "
        f"threads) and the PPO updates' {update_cpu * 1e6:.1f} (medians) allow at most "
        f"{ceiling:,.0f} env-steps/s: {ceiling / best['floor']:.0%} of the floor, "
        f"{ceiling / best['sb3_batched']:.2f}x SB3 batched, before any of the tree's, "
        "rewards' or buffers' own time"
    )


if __name__ == "__main__":
    main()
