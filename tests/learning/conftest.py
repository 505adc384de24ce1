import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture(autouse=True)
def _torch_on_one_thread(one_torch_thread: None) -> None:
    """Every test of this folder runs on one torch thread (tests/conftest.py)."""
