import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

sys.path.insert(0, str(Path(__file__).parent))

from trained_runs import train_runs  # noqa: E402


@pytest.fixture(scope="session")
def exported(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """The tiny runs of ``trained_runs`` and their exports (``mdrlbt export``)."""
    from mdrlbt import cli

    root = tmp_path_factory.mktemp("export")
    runs = train_runs(root)
    folders = {}
    for name, run in runs.items():
        folders[name] = root / "out" / name
        result = CliRunner().invoke(cli.app, ["export", str(run), "--out", str(folders[name])])
        assert result.exit_code == 0, result.output
    return {"runs": runs, "out": folders}
