"""Connecting the driver to a Ray cluster, with one-line errors for every way it can fail.

``--ray ADDRESS`` takes ``auto`` (the cluster this machine belongs to, as ``ray start``
recorded it), ``host:port`` (a head's GCS port) or ``local`` (a Ray instance started for this
command alone and stopped with it). A ``host:port`` that nothing answers on is refused at
once, before Ray would spend minutes retrying it.
"""

from __future__ import annotations

import logging
import socket
from typing import Any

LOCAL = "local"
AUTO = "auto"
CONNECT_TIMEOUT_SECONDS = 3.0


class ClusterError(Exception):
    """The cluster cannot be used; the message says what is wrong and what would be right."""


def import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ClusterError(
            "ray is not installed; install the extra: pip install -e '.[ray]'"
        ) from None
    return ray


def parse_address(address: str) -> tuple[str, int] | None:
    """``(host, port)`` of a ``host:port`` address; ``None`` for ``auto`` and ``local``."""
    if address in (AUTO, LOCAL):
        return None
    host, colon, port = address.rpartition(":")
    if not colon or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ClusterError(
            f"--ray {address!r}: expected auto, local or HOST:PORT (a head's port, "
            "as 'ray start --head --port PORT' gives it)"
        )
    return host.strip("[]"), int(port)


def _check_reachable(host: str, port: int) -> None:
    try:
        with socket.create_connection((host, port), timeout=CONNECT_TIMEOUT_SECONDS):
            pass
    except OSError as error:
        reason = error.strerror or type(error).__name__
        raise ClusterError(
            f"no Ray cluster answers at {host}:{port} ({reason.lower()}); start one with "
            f"'ray start --head --port {port}' or give its address"
        ) from None


def _auto_address() -> tuple[str, int]:
    """The cluster ``auto`` means (``RAY_ADDRESS``, else the one ``ray start`` recorded on
    this machine), as ``ray.init`` would find it."""
    from ray._private.services import get_ray_address_from_environment

    try:
        found = get_ray_address_from_environment(AUTO, None)
    except Exception:  # Ray's own ConnectionError: nothing recorded
        found = AUTO
    if found == AUTO:
        raise ClusterError(
            "--ray auto: no Ray cluster was started on this machine; start one with "
            "'ray start --head' or give its address as HOST:PORT"
        )
    target = parse_address(found)
    assert target is not None
    return target


def connect(address: str, num_cpus: int | None = None) -> Any:
    """Connect this process to the cluster at ``address`` (or start a local instance of
    ``num_cpus`` CPUs); returns the ``ray`` module. ``ClusterError`` when it cannot."""
    ray = import_ray()
    if ray.is_initialized():
        return ray
    if address == LOCAL:
        target = None
    elif address == AUTO:
        target = _auto_address()
    else:
        target = parse_address(address)
    if target is not None:
        _check_reachable(*target)
    options: dict[str, Any] = {"logging_level": logging.WARNING, "log_to_driver": True}
    if address == LOCAL:  # this machine alone: every socket on loopback
        options |= {"num_cpus": num_cpus, "include_dashboard": False}
        options["_node_ip_address"] = "127.0.0.1"
    else:
        assert target is not None
        host, port = target
        options["address"] = f"{host}:{port}"
        if host in ("127.0.0.1", "localhost", "::1"):  # keep this driver on loopback too
            options["_node_ip_address"] = "127.0.0.1"
    try:
        ray.init(**options)
    except Exception as error:  # Ray raises ConnectionError, RuntimeError or its own kinds
        first = (str(error).strip().splitlines() or [type(error).__name__])[0]
        raise ClusterError(f"cannot use the Ray cluster at {address}: {first}") from None
    return ray


def disconnect() -> None:
    """Leave the cluster (and stop a local instance) if this process joined one."""
    import sys

    ray = sys.modules.get("ray")
    if ray is not None and ray.is_initialized():
        ray.shutdown()
