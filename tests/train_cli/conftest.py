import shutil
import sys
from pathlib import Path

import pytest
import typer

sys.path.insert(0, str(Path(__file__).parent))

from train_helpers import SMALL, TREE, make_app  # noqa: E402

from mdrlbt.training import train  # noqa: E402


@pytest.fixture(autouse=True)
def _torch_on_one_thread(one_torch_thread: None) -> None:
    """Every test of this folder runs on one torch thread (tests/conftest.py)."""


@pytest.fixture(scope="module")
def app() -> typer.Typer:
    return make_app()


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(TREE)
    return path


@pytest.fixture(scope="module")
def trained(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A run of the tiny tree: 200 steps, checkpoints and metrics rows at 100 and 200."""
    folder = tmp_path_factory.mktemp("trained")
    tree = folder / "tiny.yaml"
    tree.write_text(TREE)
    train(tree, 200, folder / "run", **SMALL)
    return folder / "run"


@pytest.fixture
def run(trained: Path, tmp_path: Path) -> Path:
    copy = tmp_path / "run"
    shutil.copytree(trained, copy)
    return copy
