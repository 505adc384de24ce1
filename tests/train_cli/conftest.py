import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
import torch
import typer

sys.path.insert(0, str(Path(__file__).parent))

from train_helpers import TREE, make_app  # noqa: E402


@pytest.fixture(autouse=True)
def one_torch_thread() -> Iterator[None]:
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)


@pytest.fixture(scope="module")
def app() -> typer.Typer:
    return make_app()


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(TREE)
    return path
