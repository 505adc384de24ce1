"""Each logic command runs without loading torch, mujoco, gymnasium, onnx or ray (they take
seconds to import): every command runs in a fresh interpreter that reports what it
imported."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "trees" / "examples"
HEAVY = ("torch", "mujoco", "gymnasium", "onnx", "onnxruntime", "ray")
RUN_AND_REPORT = (
    "import sys\n"
    "from mdrlbt import cli\n"
    "try:\n"
    "    cli.main(sys.argv[1:])\n"
    "except SystemExit:\n"
    "    pass\n"
    f"print('heavy:', sorted(m for m in {HEAVY!r} if m in sys.modules), file=sys.stderr)\n"
)


@pytest.mark.parametrize(
    "args",
    [
        ["validate", str(EXAMPLES / "option_sac.yaml"), str(EXAMPLES / "retry_standard.xml")],
        ["show", str(EXAMPLES / "option_sac.yaml")],
        ["convert", str(EXAMPLES / "counter.yaml"), "--to", "xml"],
        ["schema"],
        ["tick", str(EXAMPLES / "counter.yaml"), "--ticks", "2"],
        ["scenarios"],
        ["init", "fire_rescue_1", "--to", "{tmp}"],
        ["validate", "trees/exp1_bt.yaml"],
    ],
    ids=lambda args: args[0],
)
def test_command_imports_neither_torch_nor_mujoco(args: list[str], tmp_path: Path) -> None:
    args = [arg.replace("{tmp}", str(tmp_path)) for arg in args]
    done = subprocess.run(
        [sys.executable, "-c", RUN_AND_REPORT, *args],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=tmp_path,  # a built-in tree found by its checkout path from elsewhere
    )
    assert done.stderr.splitlines()[-1] == "heavy: []"


def _heavy_imports(args: list[str]) -> str:
    done = subprocess.run(
        [sys.executable, "-c", RUN_AND_REPORT, *args], capture_output=True, text=True, timeout=60
    )
    return done.stderr.splitlines()[-1]


def test_recording_commands_import_neither_torch_nor_mujoco(tmp_path: Path) -> None:
    """``tick --record`` writes a recording; ``trace`` and ``view`` read it."""
    recording = tmp_path / "counter.mdrlrec"
    counter = str(EXAMPLES / "counter.yaml")
    assert _heavy_imports(["tick", counter, "--ticks", "3", "--record", str(recording)]) == (
        "heavy: []"
    )
    assert recording.is_file()
    trace = ["trace", str(recording), "--out", str(tmp_path / "t.btlog")]
    view = ["view", str(recording), "--out", str(tmp_path / "v.html")]
    assert _heavy_imports(trace) == "heavy: []"
    assert _heavy_imports(view) == "heavy: []"
    assert (tmp_path / "t.btlog").is_file() and (tmp_path / "v.html").is_file()
