"""A real Ray head on loopback for the whole session: its own HOME (the authentication
token lives there), its own temp folder and port, two CPUs, every socket on 127.0.0.1.

``ray start --block`` runs in a session of its own, so that the fixture stops exactly the
processes it started (the head and everything it spawned), by their session id.
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
RAY = Path(sys.executable).with_name("ray")
START_SECONDS = 90


@dataclass(frozen=True)
class RayHead:
    address: str
    env: dict[str, str]
    """The environment a driver needs to join it (its HOME holds the token)."""
    session: int
    """The session id of the head and every process it started (its workers too)."""

    def workers_running(self, function: str) -> list[int]:
        """Process ids of the head's workers running ``function`` (Ray titles them
        ``ray::FUNCTION``)."""
        found = []
        for pid in _session_members(self.session):
            try:
                command = Path(f"/proc/{pid}/cmdline").read_bytes()
            except OSError:
                continue
            if command.startswith(f"ray::{function}".encode()):
                found.append(pid)
        return found


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _session_members(session: int) -> list[int]:
    """Live processes of ``session`` (zombies left out: they are gone already)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rpartition(")")[2].split()
            except OSError:
                continue
            if fields[0] != "Z" and int(fields[3]) == session:
                found.append(int(entry.name))
    return found


def _wait_for_port(port: int, head: subprocess.Popen) -> None:
    deadline = time.monotonic() + START_SECONDS
    while time.monotonic() < deadline:
        if head.poll() is not None:
            raise RuntimeError(f"ray start exited with {head.returncode}")
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1):
                return
        except OSError:
            time.sleep(0.5)
    raise RuntimeError(f"the Ray head did not open port {port} in {START_SECONDS} s")


@pytest.fixture(scope="session")
def ray_head(tmp_path_factory: pytest.TempPathFactory) -> Iterator[RayHead]:
    home = tmp_path_factory.mktemp("rayhome")
    env = {
        **os.environ,
        "HOME": str(home),
        "PYTHONPATH": str(REPO),  # the workers import this checkout
        "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0",  # resolve "this node" to 127.0.0.1
        "RAY_USAGE_STATS_ENABLED": "0",
        "RAY_DEDUP_LOGS": "0",
    }
    env.pop("RAY_AUTH_TOKEN_PATH", None)
    subprocess.run(
        [str(RAY), "get-auth-token", "--generate"], env=env, check=True, capture_output=True
    )
    port = _free_port()
    command = (
        f"{RAY} start --head --block --node-ip-address 127.0.0.1 --port {port} --num-cpus 2 "
        f"--include-dashboard false --disable-usage-stats --temp-dir {home / 'ray'}"
    )
    head = subprocess.Popen(
        command.split(),
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        _wait_for_port(port, head)
        yield RayHead(f"127.0.0.1:{port}", env, head.pid)
    finally:
        for sig, wait in ((signal.SIGTERM, 10.0), (signal.SIGKILL, 5.0)):
            members = _session_members(head.pid)
            if not members:
                break
            for pid in members:
                with contextlib.suppress(OSError):
                    os.kill(pid, sig)
            deadline = time.monotonic() + wait
            while time.monotonic() < deadline and _session_members(head.pid):
                time.sleep(0.2)
        head.wait(timeout=10)


@pytest.fixture
def ray_driver(ray_head: RayHead, monkeypatch: pytest.MonkeyPatch) -> Iterator[object]:
    """This process joined to the head (its environment set for the test's duration)."""
    from mdrlbt.cluster import connect
    from mdrlbt.cluster.connection import disconnect

    for name in ("HOME", "RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "RAY_USAGE_STATS_ENABLED"):
        monkeypatch.setenv(name, ray_head.env[name])
    monkeypatch.delenv("RAY_AUTH_TOKEN_PATH", raising=False)
    ray = connect(ray_head.address)
    yield ray
    disconnect()


@pytest.fixture
def run_cli() -> Callable[..., subprocess.CompletedProcess[str]]:
    """``python -m mdrlbt.cli ARGS`` in a fresh interpreter, as a user runs it (a driver
    that joins the head needs the head's ``env``), its output captured as text."""

    def run(
        *args: str, env: dict[str, str] | None = None, timeout: float = 900
    ) -> subprocess.CompletedProcess[str]:
        command = [sys.executable, "-m", "mdrlbt.cli", *args]
        return subprocess.run(command, capture_output=True, text=True, timeout=timeout, env=env)

    return run
