"""``mdrlbt eval --ray``: episodes in shards over worker actors of a real Ray head, every
episode as the local evaluation plays it, a worker killed mid-run, and the one-line errors
for a cluster that is not there."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mdrlbt.cluster.sharded_eval import EvalTarget, evaluate_on_ray, shards
from mdrlbt.evaluation import evaluate

TREES = Path(__file__).resolve().parents[2] / "trees"
EXP1 = str(TREES / "exp1_bt.yaml")
EPISODES = 512


@pytest.fixture(scope="module")
def local_log():
    return evaluate(EXP1, EPISODES, seed=0, envs=256)[1]


def assert_same_episodes(log, expected) -> None:
    for field in ("scores", "times", "completed", "wall_contacts", "violations"):
        np.testing.assert_array_equal(getattr(log, field), getattr(expected, field), field)


def test_shards_cover_every_episode_once() -> None:
    assert shards(10, 4) == [(0, 2), (2, 3), (5, 2), (7, 3)]
    assert shards(3, 8) == [(0, 1), (1, 1), (2, 1)]


def test_two_workers_play_every_episode_as_the_local_run(ray_driver, local_log) -> None:
    scenario, log = evaluate_on_ray(ray_driver, EvalTarget(EXP1, 0, 256), EPISODES, 2)
    assert scenario == "fire_rescue_1"
    assert_same_episodes(log, local_log)


def test_a_killed_worker_is_replaced_and_its_shard_played_again(ray_driver, local_log) -> None:
    killed: list[int] = []
    done: list[int] = []
    pools = []

    def kill_the_other_worker(pool, shard: int) -> None:
        pools.append(pool)
        done.append(shard)
        if not killed:
            killed.append(pool.pids[1])
            os.kill(pool.pids[1], signal.SIGKILL)

    scenario, log = evaluate_on_ray(
        ray_driver, EvalTarget(EXP1, 0, 256), EPISODES, 2, on_shard=kill_the_other_worker
    )
    assert killed and pools[-1].replacements == 1
    assert sorted(done) == list(range(4))  # each shard counted once
    assert_same_episodes(log, local_log)


def test_the_command_prints_and_plots_as_the_local_one(run_cli, ray_head, tmp_path: Path) -> None:
    common = ("eval", EXP1, "--episodes", "64", "--seed", "3", "--json")
    local = run_cli(*common, "--plot", str(tmp_path / "local.png"))
    on_ray = run_cli(
        *common, "--plot", str(tmp_path / "ray.png"), "--ray", ray_head.address,
        "--workers", "2", env=ray_head.env,
    )  # fmt: skip
    assert local.returncode == 0, local.stderr
    assert on_ray.returncode == 0, on_ray.stderr
    assert json.loads(on_ray.stdout) == json.loads(local.stdout)
    assert (tmp_path / "ray.png").read_bytes() == (tmp_path / "local.png").read_bytes()


def test_auto_finds_the_cluster_ray_address_names(run_cli, ray_head) -> None:
    common = ("eval", EXP1, "--episodes", "16", "--json")
    local = run_cli(*common)
    on_ray = run_cli(
        *common, "--ray", "auto", env={**ray_head.env, "RAY_ADDRESS": ray_head.address}
    )
    assert on_ray.returncode == 0, on_ray.stderr
    assert json.loads(on_ray.stdout) == json.loads(local.stdout)


@pytest.mark.parametrize(
    ("address", "message"),
    [
        (
            "127.0.0.1:1",
            "mdrlbt eval: no Ray cluster answers at 127.0.0.1:1 (connection refused); start one "
            "with 'ray start --head --port 1' or give its address",
        ),
        (
            "headnode",
            "mdrlbt eval: --ray 'headnode': expected auto, local or HOST:PORT (a head's port, "
            "as 'ray start --head --port PORT' gives it)",
        ),
    ],
)
def test_no_cluster_is_one_line(run_cli, address: str, message: str) -> None:
    done = run_cli("eval", EXP1, "--episodes", "4", "--ray", address)
    assert (done.returncode, done.stderr.strip()) == (2, message)


def test_a_local_eval_never_imports_ray() -> None:
    report = (
        "import sys\nfrom mdrlbt import cli\ntry:\n    cli.main(sys.argv[1:])\n"
        "except SystemExit:\n    pass\nprint('ray' in sys.modules, file=sys.stderr)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", report, "eval", EXP1, "--episodes", "2"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert done.stderr.splitlines()[-1] == "False"
