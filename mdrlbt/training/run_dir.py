"""A run directory: what was trained, with what, and where its results go.

    RUN/config.json          the resolved configuration (brains with every default filled in)
                             and the run marker ``"mdrlbt_run": "mdrlbt-run/1"``
    RUN/<tree file>          a copy of the tree file as it was when training started
    RUN/checkpoints/*.pt     every brain, every ``checkpoint_every`` steps and on Ctrl-C
    RUN/metrics.csv          one row per log interval
    RUN/tensorboard/         TensorBoard event files
    RUN/.lock                held (``flock``) by the process training the run

An existing run directory is never overwritten unless ``force`` is given, and ``force``
replaces only a directory that is a run directory and holds nothing but the run's files
(like ``git clean`` and ``rsync --delete``, it refuses the current folder, a folder holding
the tree file and a folder with anything else in it). ``resume`` needs one with a checkpoint.

One process trains a run at a time (``training_lock``): a second training of the same directory,
new, resumed or forced, is refused before it changes anything. The lock goes with the
process that holds it, however that process ends, so a killed training leaves none behind;
the lock file itself stays (removing it would let a process that opened the old file lock it
while a third locks a new one).
"""

from __future__ import annotations

import errno
import json
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from mdrlbt.learning.checkpoints import CHECKPOINT_DIR, latest_checkpoint, saved_steps
from mdrlbt.output_paths import OutputPathError, check_output_dir

CONFIG_FILE = "config.json"
METRICS_FILE = "metrics.csv"
TENSORBOARD_DIR = "tensorboard"
SUPERSEDED_DIR = "superseded"
"""Checkpoints after the one a run was resumed from, kept under ``checkpoints/``."""
LOCK_FILE = ".lock"
NO_LOCKS = (errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS)
"""What ``flock`` says on a file system that keeps no locks."""
RUN_MARKER = "mdrlbt_run"
RUN_FORMAT = "mdrlbt-run/1"
UNMARKED_KEYS = frozenset({"tree_file", "brains", "n_envs", "seed", "checkpoint_every"})
"""Keys of the config.json that runs wrote before the marker existed."""


class RunDirError(Exception):
    """The run directory cannot be used as asked; the message says what to do instead."""


def read_marked_config(run_dir: Path) -> dict[str, Any] | None:
    """The run's configuration if ``run_dir`` is a run directory of this tool, else None."""
    try:
        config = json.loads((run_dir / CONFIG_FILE).read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(config, dict):
        return None
    if config.get(RUN_MARKER) == RUN_FORMAT or config.keys() >= UNMARKED_KEYS:
        return config
    return None


def _foreign_entries(run_dir: Path, config: dict[str, Any]) -> list[str]:
    """Entries of ``run_dir`` that training did not write (relative paths)."""
    own = {CONFIG_FILE, METRICS_FILE, TENSORBOARD_DIR, CHECKPOINT_DIR, LOCK_FILE}
    own.add(str(config.get("tree_file")))
    foreign = [p.name for p in run_dir.iterdir() if p.name not in own]
    checkpoints = run_dir / CHECKPOINT_DIR
    if checkpoints.is_dir():
        for path in checkpoints.iterdir():
            if path.name == SUPERSEDED_DIR and path.is_dir():
                foreign += [
                    f"{CHECKPOINT_DIR}/{SUPERSEDED_DIR}/{p.name}"
                    for p in path.iterdir()
                    if not _is_checkpoint_file(p)
                ]
            elif not _is_checkpoint_file(path):
                foreign.append(f"{CHECKPOINT_DIR}/{path.name}")
    tensorboard = run_dir / TENSORBOARD_DIR
    if tensorboard.is_dir():
        foreign += [
            f"{TENSORBOARD_DIR}/{p.name}"
            for p in tensorboard.iterdir()
            if not (p.is_file() and p.name.startswith("events.out.tfevents."))
        ]
    return sorted(foreign)


def _is_checkpoint_file(path: Path) -> bool:
    name = path.name
    written = name.startswith("step_") and name.endswith(".pt")
    unfinished = name.startswith(".") and name.endswith(".tmp")  # a write cut short
    return path.is_file() and not path.is_symlink() and (written or unfinished)


def _inside(path: Path, folder: Path) -> bool:
    return path == folder or folder in path.parents


def _refuse_force(run_dir: Path, tree_path: Path | None) -> None:
    """Why ``--force`` must not replace ``run_dir`` (a RunDirError), if it must not."""
    refuse = f"--force refuses to replace {run_dir}"
    if run_dir.is_symlink():
        raise RunDirError(f"{refuse}: it is a symbolic link (give the folder it points to)")
    target = run_dir.resolve()
    if _inside(Path.cwd().resolve(), target):
        where = "the current folder" if target == Path.cwd().resolve() else "a parent folder"
        raise RunDirError(f"{refuse}: it is {where} of this shell (give a run folder below it)")
    if tree_path is not None and _inside(tree_path.resolve(), target):
        raise RunDirError(
            f"{refuse}: it holds the tree file {tree_path} (copy the tree elsewhere first, "
            "or choose another --run-dir)"
        )
    config = read_marked_config(run_dir)
    if config is None:
        raise RunDirError(
            f"{refuse}: it is not a run directory of mdrlbt (no {CONFIG_FILE} written by "
            "mdrlbt train); choose another --run-dir"
        )
    foreign = _foreign_entries(run_dir, config)
    if foreign:
        more = f" and {len(foreign) - 5} more" if len(foreign) > 5 else ""
        shown = ", ".join(foreign[:5]) + more
        raise RunDirError(
            f"{refuse}: it holds files that are not the run's: {shown} (move them away first)"
        )


def check_new_run_dir(run_dir: Path, force: bool, tree_path: Path | None) -> bool:
    """Whether ``run_dir`` can take a new run; True when an old run must be cleared first
    (``force``). Changes nothing on disk."""
    try:
        check_output_dir(run_dir, "--run-dir")
    except OutputPathError as error:
        raise RunDirError(str(error)) from None
    if not run_dir.exists() or all(path.name == LOCK_FILE for path in run_dir.iterdir()):
        return False
    if not force:
        raise RunDirError(
            f"run directory {run_dir} already exists; pass --force to overwrite it "
            "or --resume to continue it"
        )
    _refuse_force(run_dir, tree_path)
    return True


def clear_run_dir(run_dir: Path) -> None:
    """Remove the files of the run in ``run_dir`` (checked by ``check_new_run_dir``); the
    folder itself and its lock file stay."""
    for path in run_dir.iterdir():
        if path.name == LOCK_FILE:
            continue
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path)
        else:
            path.unlink()


def make_run_dir(run_dir: Path) -> None:
    """Make ``run_dir`` and its parents; a ``RunDirError`` when the file system refuses (a
    read-only or special file system passes the permission check that
    ``check_new_run_dir`` makes)."""
    try:
        run_dir.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise RunDirError(f"--run-dir: {run_dir} cannot be made ({error.strerror})") from None


@contextmanager
def training_lock(run_dir: Path) -> Iterator[None]:
    """Hold the lock of ``run_dir`` (made if missing) while the block trains it; a
    ``RunDirError`` when another process holds it."""
    import fcntl

    make_run_dir(run_dir)
    with (run_dir / LOCK_FILE).open("a+") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as error:
            if error.errno in NO_LOCKS:  # a file system without locks: train unguarded
                yield
                return
            if not isinstance(error, BlockingIOError):
                raise
            handle.seek(0)
            holder = handle.read().strip()
            process = f" (process {holder})" if holder.isdigit() else ""
            raise RunDirError(
                f"{run_dir} is in use: another training writes it{process}; wait for it to "
                "end or stop it, then run this again"
            ) from None
        handle.seek(0)
        handle.truncate()
        handle.write(f"{os.getpid()}\n")
        handle.flush()
        yield  # closing the file releases the lock


def resume_checkpoint(run_dir: Path, checkpoint: str | None) -> Path:
    """The checkpoint ``--resume`` continues from: the latest, or ``checkpoint`` (a step or a
    file among the run's checkpoints)."""
    if checkpoint is None:
        found = latest_checkpoint(run_dir)
        if found is None:
            raise RunDirError(
                f"cannot resume {run_dir}: it holds no checkpoint (start it without --resume)"
            )
        return found
    found = choose_checkpoint(run_dir, checkpoint)
    if found.resolve().parent != (run_dir / CHECKPOINT_DIR).resolve():
        raise RunDirError(
            f"--checkpoint {checkpoint}: --resume continues from one of the run's own "
            f"checkpoints ({run_dir / CHECKPOINT_DIR}); use --init-from for another run's"
        )
    return found


def choose_checkpoint(run_dir: Path | None, checkpoint: str) -> Path:
    """``--checkpoint STEP|FILE``: the run's checkpoint at that step, or that file."""
    if checkpoint.isdigit() and run_dir is not None:
        steps = saved_steps(run_dir)
        if int(checkpoint) in steps:
            return steps[int(checkpoint)]
        valid = ", ".join(str(s) for s in steps) or "none yet"
        raise RunDirError(
            f"--checkpoint {checkpoint}: {run_dir} has no checkpoint at step {checkpoint} "
            f"(its steps: {valid})"
        )
    path = Path(checkpoint)
    if not path.is_file():
        raise RunDirError(
            f"--checkpoint {checkpoint}: no such file (give a step of the run or a .pt file)"
        )
    return path


def supersede_later_checkpoints(run_dir: Path, step: int) -> list[Path]:
    """Move the checkpoints after ``step`` to ``checkpoints/superseded/`` (a resumed run writes
    its own; the old ones are kept, out of the way of the latest-checkpoint search)."""
    later = [path for saved, path in saved_steps(run_dir).items() if saved > step]
    if not later:
        return []
    folder = run_dir / CHECKPOINT_DIR / SUPERSEDED_DIR
    folder.mkdir(exist_ok=True)
    moved = []
    for path in later:
        target = folder / path.name
        os.replace(path, target)
        moved.append(target)
    return moved


def write_config(run_dir: Path, tree_path: Path, config: dict[str, Any]) -> None:
    shutil.copyfile(tree_path, run_dir / tree_path.name)
    marked = {**config, "tree_file": tree_path.name, RUN_MARKER: RUN_FORMAT}
    text = json.dumps(marked, indent=2, sort_keys=True)
    (run_dir / CONFIG_FILE).write_text(text + "\n")


def read_config(run_dir: Path) -> dict[str, Any]:
    path = run_dir / CONFIG_FILE
    if not path.is_file():
        raise RunDirError(f"{run_dir} is not a run directory (no {CONFIG_FILE})")
    try:
        config = json.loads(path.read_text())
    except json.JSONDecodeError as error:
        raise RunDirError(f"{path}:{error.lineno}:{error.colno}: {error.msg}") from None
    if read_marked_config(run_dir) is None:
        raise RunDirError(f"{path}: not written by mdrlbt train (no {RUN_MARKER!r} key)")
    if (problem := _config_problem(config)) is not None:
        raise RunDirError(f"{path}: {problem} (mdrlbt train wrote it otherwise; it was changed)")
    return config


CONFIG_COUNTS = {"seed": 0, "n_envs": 1, "checkpoint_every": 1, "log_every": 1}
"""The whole-number keys of a run's config.json that the commands read, and their least
values."""


def _config_problem(config: dict[str, Any]) -> str | None:
    """What is wrong with the values of a run's config.json that the commands read: the
    tree file is read from inside the run (never from a path it names), counts are whole
    numbers."""
    tree = config.get("tree_file")
    if not isinstance(tree, str) or tree in ("", ".", "..") or Path(tree).name != tree:
        return f"'tree_file' is {tree!r}, not the name of a file in the run directory"
    for key, least in CONFIG_COUNTS.items():
        value = config.get(key)
        if type(value) is not int or value < least:
            return f"'{key}' is {value!r}, not a whole number of at least {least}"
    steps = config.get("steps")
    if steps is not None and (type(steps) is not int or steps < 0):
        return f"'steps' is {steps!r}, not a whole number of at least 0"
    scenario_file = config.get("scenario_file")
    if scenario_file is not None and not isinstance(scenario_file, str):
        return f"'scenario_file' is {scenario_file!r}, not a path"
    return None


def run_task_file(config: dict[str, Any]) -> Path | None:
    """The task file a run was trained in (``scenario_file`` of its config.json; runs
    written before it was recorded name a built-in scenario or a path from the cwd)."""
    recorded = config.get("scenario_file")
    return Path(recorded) if isinstance(recorded, str) else None
