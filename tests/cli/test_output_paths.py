"""Output paths are checked before any work: each reason names what is wrong."""

from __future__ import annotations

from pathlib import Path

import pytest

from mdrlbt.output_paths import (
    ANIMATION_SUFFIXES,
    IMAGE_SUFFIXES,
    OutputPathError,
    check_output_dir,
    check_output_file,
)


def test_output_checks_name_what_is_wrong(tmp_path: Path) -> None:
    file = tmp_path / "f.txt"
    file.write_text("x")
    cases = [
        (lambda: check_output_file(tmp_path, "--out"), f"--out: {tmp_path} is a directory; "
         "give a file name"),
        (lambda: check_output_file(tmp_path / "no" / "x.png", "--plot"), f"--plot: folder "
         f"{tmp_path}/no does not exist"),
        (lambda: check_output_file(file / "x.png", "--out"), f"--out: {file} is not a folder"),
        (lambda: check_output_file(tmp_path / "p.txt", "--plot", IMAGE_SUFFIXES), f"--plot: "
         f"{tmp_path}/p.txt names no format to write; end it in .png, .svg or .pdf"),
        (lambda: check_output_file(tmp_path / "episode", "--out", ANIMATION_SUFFIXES), f"--out: "
         f"{tmp_path}/episode names no format to write; end it in .gif, .png or .webp"),
        (lambda: check_output_dir(file, "--run-dir"), f"--run-dir: {file} is a file, not a "
         "folder"),
        (lambda: check_output_dir(file / "a" / "b", "--run-dir"), f"--run-dir: {file} is a "
         "file, not a folder"),
    ]  # fmt: skip
    for check, message in cases:
        with pytest.raises(OutputPathError) as raised:
            check()
        assert str(raised.value) == message
    check_output_file(tmp_path / "curves.PNG", "--out", IMAGE_SUFFIXES)  # any case: no error
    check_output_dir(tmp_path / "new" / "run", "--run-dir")  # can be made: no error
    assert not (tmp_path / "new").exists()
