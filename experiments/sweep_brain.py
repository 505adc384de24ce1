"""Train variants of one brain's settings over seeds, and evaluate each run greedily.

    python experiments/sweep_brain.py navigator [VARIANT ...] [--seeds 10,11,12] [--out DIR]
    python experiments/sweep_brain.py flat [VARIANT ...] [--seeds 10,11,12] [--out DIR]

A sweep names a tree, the brain it varies, a budget (the brain's ``max_steps``, so its
schedules decay over it as a Table 1 row's do) and its variants: changes to the brain's
``hyperparameters``, to its own keys (``action_repeat``, ``time_horizon``), its
``network_settings`` or its ``rewards``. Each
(variant, seed) is ``mdrlbt train`` into ``OUT/runs/VARIANT_sSEED`` then ``mdrlbt eval RUN
--episodes 500 --json``; a finished pair is kept, so a sweep resumes. Prints each variant's
greedy score per seed and their mean. Seeds other than Table 1's (0-2) keep the table's own
runs out of the choice.

The variants of the ``navigator`` sweep (exp1 BT_ppo's navigator at the Option_sac row's
300k steps) and of the ``flat`` sweep (exp1's flat PPO row at 1M) are the ones the README
reports.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML

ROOT = Path(__file__).resolve().parents[1]
OWN_KEYS = ("action_repeat", "time_horizon")
"""Keys of a brain itself; every other change goes to its ``hyperparameters``..."""
NETWORK_KEYS = ("activation", "hidden_units", "num_layers")
"""... except these, which go to its ``network_settings``..."""
REWARD_KEYS = ("progress_reward",)
"""... and these, to its ``rewards``."""

SWEEPS: dict[str, dict[str, Any]] = {
    "navigator": {
        "tree": "trees/exp1_bt_ppo.yaml",
        "brain": "navigator",
        "steps": 300_000,
        "variants": {
            "defaults": {"num_epoch": 3, "action_repeat": 1},
            "epoch8": {"num_epoch": 8, "action_repeat": 1},
            "lr1e-3": {"num_epoch": 3, "action_repeat": 1, "learning_rate": 1.0e-3},
            "buffer2048": {"num_epoch": 3, "action_repeat": 1, "buffer_size": 2048,
                           "batch_size": 128},
            "beta5e-3": {"num_epoch": 3, "action_repeat": 1, "beta": 5.0e-3},
            "epoch8_buffer2048": {"num_epoch": 8, "action_repeat": 1, "buffer_size": 2048,
                                  "batch_size": 128},
            "epoch8_constant": {"num_epoch": 8, "action_repeat": 1,
                                "learning_rate_schedule": "constant",
                                "beta_schedule": "constant", "epsilon_schedule": "constant"},
            "epoch8_lambda0.99": {"num_epoch": 8, "action_repeat": 1, "lambd": 0.99},
            "repeat3": {"num_epoch": 3, "action_repeat": 3},
            "repeat3_buffer2048": {"num_epoch": 3, "action_repeat": 3, "buffer_size": 2048,
                                   "batch_size": 128},
            "repeat3_epoch8": {"num_epoch": 8, "action_repeat": 3},
            "repeat3_epoch8_tanh": {"num_epoch": 8, "action_repeat": 3, "activation": "tanh"},
            "repeat3_epoch8_beta2e-2": {"num_epoch": 8, "action_repeat": 3, "beta": 2.0e-2},
            "repeat3_epoch8_progress": {"num_epoch": 8, "action_repeat": 3,
                                        "progress_reward": 0.1},  # the default's value
            "epoch10_batch128": {"num_epoch": 10, "action_repeat": 1, "batch_size": 128},
            "sb3_sizes": {"num_epoch": 10, "action_repeat": 1, "batch_size": 64,
                          "buffer_size": 2048},
        },
    },
    "flat": {
        "tree": "trees/exp1_ppo.yaml",
        "brain": "agent",
        "steps": 1_000_000,
        "variants": {
            "defaults": {"num_epoch": 3, "action_repeat": 1},
            "repeat3": {"num_epoch": 3, "action_repeat": 3},
            "repeat3_epoch8": {"num_epoch": 8, "action_repeat": 3},
        },
    },
}  # fmt: skip


def variant_tree(sweep: dict[str, Any], name: str, out: Path) -> Path:
    """The sweep's tree with variant ``name``'s changes, written to ``OUT/trees``."""
    yaml = YAML()
    doc = yaml.load((ROOT / sweep["tree"]).read_text())
    brain = doc["brains"][sweep["brain"]]
    brain["max_steps"] = sweep["steps"]
    for key, value in sweep["variants"][name].items():
        if key in OWN_KEYS:
            brain[key] = value
        elif key in NETWORK_KEYS:
            brain["network_settings"][key] = value
        elif key in REWARD_KEYS:
            brain["rewards"][key] = value
        else:
            brain["hyperparameters"][key] = value
    path = out / "trees" / f"{name}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w") as file:
        yaml.dump(doc, file)
    return path


def train_and_evaluate(tree: Path, steps: int, seed: int, out: Path) -> float:
    """The greedy score of ``tree`` trained ``steps`` with ``seed`` (kept once computed)."""
    run_dir = out / "runs" / f"{tree.stem}_s{seed}"
    result = run_dir.with_suffix(".json")
    if not result.is_file():
        mdrlbt = [sys.executable, "-m", "mdrlbt.cli"]
        env = dict(os.environ, PYTHONPATH=str(ROOT))
        train = ["train", str(tree), "--steps", str(steps), "--seed", str(seed)]
        subprocess.run(
            [*mdrlbt, *train, "--run-dir", str(run_dir), "--force"],
            check=True, env=env, capture_output=True,
        )  # fmt: skip
        evaluated = subprocess.run(
            [*mdrlbt, "eval", str(run_dir), "--episodes", "500", "--json"],
            check=True, env=env, capture_output=True, text=True,
        )  # fmt: skip
        result.write_text(evaluated.stdout)
    return float(json.loads(result.read_text())["score_mean"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("sweep", choices=sorted(SWEEPS))
    parser.add_argument("variants", nargs="*", help="default: every variant of the sweep")
    parser.add_argument("--seeds", default="10,11,12")
    parser.add_argument("--out", type=Path, default=Path("runs/sweeps"))
    flags = parser.parse_args()
    sweep = SWEEPS[flags.sweep]
    seeds = [int(seed) for seed in flags.seeds.split(",")]
    out = flags.out.resolve() / flags.sweep
    for name in flags.variants or sweep["variants"]:
        if name not in sweep["variants"]:
            parser.error(f"no variant {name!r}; the sweep has {', '.join(sweep['variants'])}")
        tree = variant_tree(sweep, name, out)
        scores = [train_and_evaluate(tree, sweep["steps"], seed, out) for seed in seeds]
        per_seed = " / ".join(f"{score:.2f}" for score in scores)
        print(f"{name}: {per_seed} (mean {sum(scores) / len(scores):.1f})", flush=True)


if __name__ == "__main__":
    main()
