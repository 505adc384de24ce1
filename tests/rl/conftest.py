"""Shared setup of the rl tests: one torch thread (the machine is shared) and the slow mark."""

import pytest
import torch


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: trains an agent to a return threshold (seconds)")


@pytest.fixture(autouse=True)
def _one_torch_thread() -> None:
    torch.set_num_threads(1)
