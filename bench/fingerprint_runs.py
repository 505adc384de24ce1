"""Fingerprints of training runs and their evaluations, to show that a change of the code
leaves results bit-identical.

    python bench/fingerprint_runs.py train OUT           # train the reference trees into OUT
    python bench/fingerprint_runs.py hash OUT > a.json   # fingerprint every run in OUT
    python bench/fingerprint_runs.py compare a.json b.json

``train`` runs ``mdrlbt train TREE --steps N --seed 3 --run-dir OUT/NAME`` for each tree of
``TREES`` through the command line, as a user would. ``hash`` fingerprints, per run: every
tensor of the final checkpoint (one SHA-256 per tensor, by its path in the checkpoint), the
rows of ``metrics.csv`` without the timing column (``steps_per_second``), and the per-episode
results (score, time, completion, wall contacts, broken rules) of a greedy and a stochastic
evaluation of ``--episodes`` episodes; also the per-episode results of the plain tree
``trees/exp1_bt.yaml`` and the trace of one rendered episode of the first run. ``compare``
prints every fingerprint that differs and exits 1 if any does.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import io
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]
TREES = {
    "exp1_bt_ppo": 20_000,
    "exp1_bt_sac": 6_000,
    "exp1_option_sac": 6_000,
    "exp2_bt_ppo": 20_000,
    "coins_bt_ppo_curiosity": 10_000,
    "exp3_mixed": 10_000,
}
SEED = 3
TIMING_COLUMNS = ("steps_per_second",)
PLAIN_TREE = ROOT / "trees" / "exp1_bt.yaml"


def train_all(out: Path) -> None:
    for name, steps in TREES.items():
        command = [
            sys.executable, "-m", "mdrlbt.cli", "train", str(ROOT / "trees" / f"{name}.yaml"),
            "--steps", str(steps), "--seed", str(SEED), "--run-dir", str(out / name), "--force",
        ]  # fmt: skip
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _tensors(value: Any, prefix: str, found: dict[str, str]) -> None:
    import torch

    if isinstance(value, torch.Tensor):
        found[prefix] = _digest(
            str((value.dtype, tuple(value.shape))).encode() + value.numpy().tobytes()
        )
    elif isinstance(value, dict):
        for key in sorted(value, key=str):
            _tensors(value[key], f"{prefix}/{key}", found)
    elif isinstance(value, (list, tuple)):
        for index, item in enumerate(value):
            _tensors(item, f"{prefix}/{index}", found)
    else:
        found[prefix] = _digest(repr(value).encode())


def checkpoint_hashes(run: Path) -> dict[str, str]:
    import torch

    latest = sorted((run / "checkpoints").glob("step_*.pt"))[-1]
    payload = torch.load(latest, map_location="cpu", weights_only=True)
    found: dict[str, str] = {"file": latest.name}
    _tensors(payload, "", found)
    return found


def metrics_hash(run: Path) -> str:
    rows = list(csv.DictReader((run / "metrics.csv").open(encoding="utf-8")))
    kept = io.StringIO()
    for row in rows:
        kept.write(",".join(f"{k}={v}" for k, v in row.items() if k not in TIMING_COLUMNS) + "\n")
    return _digest(kept.getvalue().encode())


def _evaluate(path: str, episodes: int, deterministic: bool) -> Any:
    try:
        from mdrlbt.evaluation import evaluate
    except ImportError:
        from mdrlbt.evaluate import evaluate
    _summary, log = evaluate(path, episodes, deterministic=deterministic)
    return log


def log_hash(log: Any) -> str:
    parts = [log.scores, log.times, log.completed, log.wall_contacts, log.violations]
    return _digest(b"".join(part.tobytes() for part in parts))


def render_hash(path: str) -> str:
    try:
        from mdrlbt.evaluation.episode_gif import record_episode
    except ImportError:
        from mdrlbt.render import record_episode
    trace, _world = record_episode(path, seed=0)
    parts = [trace.agent_xy, trace.agent_yaw, trace.object_xy, trace.visible, trace.times]
    return _digest(b"".join(part.tobytes() for part in parts) + repr(trace.score).encode())


def hash_all(out: Path, episodes: int) -> dict[str, Any]:
    found: dict[str, Any] = {}
    for name in TREES:
        run = out / name
        found[name] = {
            "checkpoint": checkpoint_hashes(run),
            "metrics": metrics_hash(run),
            "eval_greedy": log_hash(_evaluate(str(run), episodes, True)),
            "eval_stochastic": log_hash(_evaluate(str(run), episodes, False)),
        }
    found["plain_tree"] = {"eval_greedy": log_hash(_evaluate(str(PLAIN_TREE), episodes, True))}
    found["render"] = {"trace": render_hash(str(out / next(iter(TREES))))}
    return found


def _flat(value: Any, prefix: str = "") -> dict[str, str]:
    if isinstance(value, dict):
        flat: dict[str, str] = {}
        for key, item in value.items():
            flat.update(_flat(item, f"{prefix}/{key}" if prefix else key))
        return flat
    return {prefix: str(value)}


def compare(first: Path, second: Path) -> int:
    a, b = _flat(json.loads(first.read_text())), _flat(json.loads(second.read_text()))
    differing = sorted(key for key in a.keys() | b.keys() if a.get(key) != b.get(key))
    for key in differing:
        print(f"differs: {key}: {a.get(key, '(missing)')[:16]} vs {b.get(key, '(missing)')[:16]}")
    print(
        f"{len(a.keys() | b.keys()) - len(differing)} fingerprints equal, {len(differing)} differ"
    )
    return 1 if differing else 0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("train").add_argument("out", type=Path)
    hashing = commands.add_parser("hash")
    hashing.add_argument("out", type=Path)
    hashing.add_argument("--episodes", type=int, default=300)
    comparing = commands.add_parser("compare")
    comparing.add_argument("first", type=Path)
    comparing.add_argument("second", type=Path)
    args = parser.parse_args()
    if args.command == "train":
        train_all(args.out)
    elif args.command == "hash":
        print(json.dumps(hash_all(args.out, args.episodes), indent=1))
    else:
        sys.exit(compare(args.first, args.second))


if __name__ == "__main__":
    main()
