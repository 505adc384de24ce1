"""The built-in scenarios, trees and experiment tables, wherever the tool is installed.

An installed wheel carries them as package data under ``mdrlbt/_data/`` (``setup.py``'s
build step copies the checkout's ``scenarios/``, ``trees/`` and ``experiments/`` folders
there), read through ``importlib.resources``; a checkout or an editable install reads the
folders themselves. Either way the same names work: a tree argument that is no file names a
built-in tree by its path in the checkout (``trees/exp1_bt.yaml``, as the README writes
it), its file name or its stem (``exp1_bt``), so the README's commands work from any folder.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

FOLDERS = ("scenarios", "trees", "experiments")
"""The checkout's folders a wheel carries, as package data of the same names."""
DATA_PACKAGE_FOLDER = "_data"
TREE_SUFFIXES = (".yaml", ".yml", ".xml")
_CHECKOUT = Path(__file__).resolve().parents[1]


def folder(name: str) -> Path:
    """One of ``FOLDERS``: the wheel's package data when installed so, else the checkout's."""
    if name not in FOLDERS:
        raise ValueError(f"no built-in folder {name!r}; valid: {', '.join(FOLDERS)}")
    packaged = resources.files("mdrlbt").joinpath(DATA_PACKAGE_FOLDER, name)
    if packaged.is_dir():
        return Path(str(packaged))
    return _CHECKOUT / name


def scenarios_dir() -> Path:
    return folder("scenarios")


def trees_dir() -> Path:
    return folder("trees")


@dataclass(frozen=True)
class BuiltIn:
    """A built-in scenario (a folder) or tree (a file, or a folder of files)."""

    name: str
    """How ``mdrlbt scenarios`` lists it and ``mdrlbt init`` takes it: ``fire_rescue_1``,
    ``exp1_bt``, ``examples/counter``."""
    path: Path
    kind: str
    """``"scenario"`` or ``"tree"``."""


def builtin_scenarios() -> list[BuiltIn]:
    return [
        BuiltIn(task.parent.name, task.parent, "scenario")
        for task in sorted(scenarios_dir().glob("*/task.yaml"))
    ]


def builtin_trees() -> list[BuiltIn]:
    """Every tree file under ``trees/`` (the files of a multi-file example as one folder)."""
    root = trees_dir()
    found: list[BuiltIn] = []
    for path in sorted(root.rglob("*")):
        if path.suffix not in TREE_SUFFIXES or "__pycache__" in path.parts:
            continue
        relative = path.relative_to(root)
        if len(relative.parts) > 2:  # inside a multi-file example: listed as its folder
            continue
        found.append(BuiltIn(relative.with_suffix("").as_posix(), path, "tree"))
    for example in sorted(p for p in root.glob("*/*") if p.is_dir()):
        found.append(BuiltIn(example.relative_to(root).as_posix(), example, "tree"))
    return sorted(found, key=lambda each: each.name)


def find_builtin(name: str) -> BuiltIn | None:
    """The built-in scenario or tree ``name`` names (``mdrlbt init``'s argument)."""
    for each in builtin_scenarios() + builtin_trees():
        if name in (each.name, each.path.name):
            return each
    return None


def builtin_path(given: str | Path) -> Path | None:
    """The built-in file or folder that a path which does not exist names: its path in the
    checkout (``trees/exp1_bt.yaml``, ``experiments/table1.yaml``, ``scenarios/coins_2d``),
    or a tree's file name or stem (``exp1_bt.yaml``, ``exp1_bt``); None if none does."""
    text = Path(given).as_posix().removeprefix("./")
    top, _, rest = text.partition("/")
    if top in FOLDERS and rest:
        inside = folder(top) / rest
        return inside if inside.exists() else None
    for tree in builtin_trees():
        if tree.path.is_file() and text in (tree.name, tree.path.name):
            return tree.path
    return None


def existing_or_builtin(given: Path) -> Path:
    """``given`` when it exists (a file of the user's always wins), else the built-in it
    names, else ``given`` unchanged (the command then says that it is missing)."""
    if given.exists():
        return given
    return builtin_path(given) or given
