"""``mdrlbt eval FOLDER --backend onnx`` on a folder ``mdrlbt export`` wrote: the brains act
from their ``.onnx`` files in the run path's episode loop, torch is never imported, and the
episodes are those the torch backend plays on the run itself. Nor is the onnx package: the
files are read and run by onnxruntime alone.

Each check runs in a fresh interpreter: the test process has torch loaded already."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from mdrlbt import cli
from mdrlbt.evaluation import prepare

pytest.importorskip("onnxruntime")
CHECKOUT = Path(__file__).resolve().parents[2]
runner = CliRunner()

PLAY = """
import json, sys
from mdrlbt.export.onnx_backend import prepare_exported
log = prepare_exported(sys.argv[1], 16, 4, deterministic=sys.argv[2] == "greedy").loop.run(48)
print(json.dumps({"torch": "torch" in sys.modules, "onnx": "onnx" in sys.modules,
                  "scores": log.scores.tolist(),
                  "times": log.times.tolist()}))
"""
COMMAND = """
import sys
from mdrlbt.cli import main
sys.argv = ["mdrlbt", *sys.argv[1:]]
try:
    main()
finally:
    print("torch" in sys.modules, file=sys.stderr)
"""


def _python(script: str, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(CHECKOUT), "OMP_NUM_THREADS": "1"}
    return subprocess.run(
        [sys.executable, "-c", script, *args], capture_output=True, text=True, env=env, timeout=300
    )


@pytest.mark.parametrize(
    ("run", "mode"),
    [("discrete", "greedy"), ("sac", "greedy"), ("continuous", "greedy"), ("discrete", "sampled")],
)
def test_an_exported_folder_plays_the_torch_episodes_without_torch(
    run: str, mode: str, exported
) -> None:
    done = _python(PLAY, str(exported["out"][run]), mode)
    assert done.returncode == 0, done.stderr
    played = json.loads(done.stdout.splitlines()[-1])
    assert played["torch"] is False
    assert played["onnx"] is False  # reading and running the files takes onnxruntime alone
    torch_log = prepare(str(exported["runs"][run]), 16, 4, mode == "greedy").loop.run(48)
    assert played["scores"] == torch_log.scores.tolist()
    assert played["times"] == torch_log.times.tolist()


def test_the_eval_command_runs_an_exported_folder_without_torch(exported) -> None:
    folder, run = exported["out"]["discrete"], exported["runs"]["discrete"]
    args = ["--episodes", "24", "--envs", "8", "--seed", "2", "--json", "--backend"]
    done = _python(COMMAND, "eval", str(folder), *args, "onnx")
    assert done.returncode == 0, done.stderr
    assert done.stderr.splitlines()[-1] == "False"
    on_torch = runner.invoke(cli.app, ["eval", str(run), *args, "torch"])
    assert on_torch.exit_code == 0, on_torch.output
    onnx_summary, torch_summary = json.loads(done.stdout), json.loads(on_torch.stdout)
    for key in ("score_mean", "score_std", "time_mean", "completion_rate", "wall_contacts_mean"):
        assert onnx_summary[key] == torch_summary[key]


def test_an_exported_folder_needs_the_onnx_backend(exported) -> None:
    folder = exported["out"]["sac"]
    result = runner.invoke(cli.app, ["eval", str(folder), "--episodes", "4"])
    assert result.exit_code == 2
    assert result.stderr == (
        f"mdrlbt eval: {folder} is an exported folder (manifest.json): its brains run with "
        "--backend onnx\n"
    )
    result = runner.invoke(
        cli.app, ["eval", str(folder), "--backend", "onnx", "--checkpoint", "600"]
    )
    assert result.exit_code == 2
    assert result.stderr == (
        f"mdrlbt eval: {folder} is an exported folder: it has no checkpoints; leave out "
        "--checkpoint\n"
    )


def _eval_copy(exported, tmp_path: Path, change) -> str:  # noqa: ANN001
    folder = tmp_path / "sac"
    shutil.copytree(exported["out"]["sac"], folder)
    change(folder)
    result = runner.invoke(cli.app, ["eval", str(folder), "--episodes", "2", "--backend", "onnx"])
    assert result.exit_code == 2
    return result.stderr.replace(str(folder), "FOLDER")


def test_an_exported_folder_missing_a_brain_file_is_refused(exported, tmp_path: Path) -> None:
    message = _eval_copy(exported, tmp_path, lambda f: (f / "planner.onnx").unlink())
    assert message == (
        "mdrlbt eval: FOLDER/manifest.json: brain 'planner' names the file 'planner.onnx', "
        "which is not in FOLDER\n"
    )


def test_a_brain_file_that_does_not_fit_its_brain_is_refused(exported, tmp_path: Path) -> None:
    other = exported["out"]["discrete"] / "planner.onnx"
    message = _eval_copy(exported, tmp_path, lambda f: shutil.copyfile(other, f / "planner.onnx"))
    assert message == (
        "mdrlbt eval: FOLDER/planner.onnx: takes 21 observations and gives 3 discrete "
        "actions; brain 'planner' of the tree needs 8 and 2 discrete\n"
    )


def test_a_damaged_brain_file_is_refused(exported, tmp_path: Path) -> None:
    message = _eval_copy(exported, tmp_path, lambda f: (f / "planner.onnx").write_bytes(b"x"))
    assert message.startswith(
        "mdrlbt eval: FOLDER/planner.onnx: not a brain mdrlbt export wrote (InvalidProtobuf: "
    )


def test_an_onnx_file_of_another_tool_is_refused(exported, tmp_path: Path) -> None:
    import onnx

    def strip_metadata(folder: Path) -> None:
        model = onnx.load(str(folder / "planner.onnx"))
        del model.metadata_props[:]
        onnx.save(model, str(folder / "planner.onnx"))

    message = _eval_copy(exported, tmp_path, strip_metadata)
    assert message == (
        "mdrlbt eval: FOLDER/planner.onnx: not a brain mdrlbt export wrote (ValueError: its "
        "metadata has no 'mdrlbt.head' entry)\n"
    )


def test_a_manifest_of_another_format_is_refused(exported, tmp_path: Path) -> None:
    def other_format(folder: Path) -> None:
        manifest = folder / "manifest.json"
        written = json.loads(manifest.read_text(encoding="utf-8"))
        manifest.write_text(json.dumps({**written, "format": "other/9"}), encoding="utf-8")

    message = _eval_copy(exported, tmp_path, other_format)
    assert message == (
        "mdrlbt eval: FOLDER/manifest.json: format 'other/9' is not 'mdrlbt-export/1' (write "
        "it with mdrlbt export)\n"
    )


def test_acting_from_no_checkpoint_needs_a_backend() -> None:
    from mdrlbt.run.prepare import Acting

    with pytest.raises(ValueError, match="^acting from no checkpoint needs a backend"):
        Acting(None)
