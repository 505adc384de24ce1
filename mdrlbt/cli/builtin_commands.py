"""The built-in scenarios and trees from any folder: ``mdrlbt scenarios`` lists them,
``mdrlbt init NAME`` copies one to start from, and every command's tree argument that is no
file names one (``trees/exp1_bt.yaml``, ``exp1_bt``: ``mdrlbt.package_data``). Neither
command loads torch, mujoco or onnx."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Annotated

import typer

from mdrlbt.cli.messages import refuse
from mdrlbt.package_data import (
    builtin_scenarios,
    builtin_trees,
    existing_or_builtin,
    find_builtin,
    scenarios_dir,
    trees_dir,
)

SUMMARY_WIDTH = 72


def tree_path(given: Path | None) -> Path | None:
    """A command's tree (or table, or run) argument: the file itself, or the built-in one it
    names when there is no such file (a typer callback)."""
    return None if given is None else existing_or_builtin(given)


def tree_paths(given: list[Path]) -> list[Path]:
    return [existing_or_builtin(path) for path in given]


def is_builtin(path: Path) -> bool:
    """Whether ``path`` lies in the built-in scenarios or trees (never written over)."""
    resolved = path.resolve()
    roots = {each.path.resolve().parent for each in builtin_scenarios()}
    roots |= {each.path.resolve() for each in builtin_trees()}
    return any(resolved == root or root in resolved.parents for root in roots)


def _summary(path: Path) -> str:
    """The first sentence of a file's leading comment (its description)."""
    file = path / "task.yaml" if path.is_dir() and (path / "task.yaml").is_file() else path
    if file.is_dir():
        file = next(iter(sorted(file.glob("*.xml")) + sorted(file.glob("*.yaml"))), file)
    if not file.is_file():
        return ""
    words: list[str] = []
    for line in file.read_text(encoding="utf-8").splitlines():
        text = line.strip()
        if text.startswith("<!--"):
            text = text.removeprefix("<!--").removesuffix("-->").strip()
        elif text.startswith("#"):
            text = text.lstrip("#").strip()
        elif text.startswith("<?xml"):
            continue
        else:
            break
        if not text:
            break
        words.append(text)
    first = " ".join(words)
    sentence = first.split(". ")[0].rstrip(".")
    if len(sentence) > SUMMARY_WIDTH:
        sentence = sentence[: SUMMARY_WIDTH - 3].rstrip() + "..."
    return sentence


def scenarios(
    as_json: Annotated[bool, typer.Option("--json", help="One JSON object.")] = False,
) -> None:
    """List the built-in scenarios and trees (mdrlbt init NAME copies one to start from)."""
    groups = {"scenarios": builtin_scenarios(), "trees": builtin_trees()}
    if as_json:
        listed = {
            key: [{"name": e.name, "path": str(e.path), "summary": _summary(e.path)} for e in items]
            for key, items in groups.items()
        }
        typer.echo(json.dumps(listed, indent=2))
        return
    width = max(len(each.name) for items in groups.values() for each in items)
    folders = {"scenarios": scenarios_dir(), "trees": trees_dir()}
    for key, items in groups.items():
        typer.echo(f"{key} (in {folders[key]}):")
        for each in items:
            typer.echo(f"  {each.name:<{width}}  {_summary(each.path)}".rstrip())
    typer.echo("copy one to start from: mdrlbt init NAME")


def init(
    name: Annotated[str, typer.Argument(help="A built-in scenario or tree (mdrlbt scenarios).")],
    to: Annotated[
        Path, typer.Option("--to", help="The folder to copy into (default: this one).")
    ] = Path("."),
) -> None:
    """Copy a built-in scenario (its folder: task.yaml, scene.xml) or tree to start from."""
    from mdrlbt.dsl.names import choices_hint

    found = find_builtin(name.removesuffix("/"))
    if found is None:
        names = [each.name for each in builtin_scenarios() + builtin_trees()]
        refuse("init", f"no built-in scenario or tree {name!r}; {choices_hint(name, names)}")
    if not to.is_dir():
        refuse("init", f"--to {to} is not a folder")
    target = to / found.path.name
    if target.exists():
        refuse("init", f"{target} exists already; remove it or copy into another --to folder")
    if found.path.is_dir():
        shutil.copytree(found.path, target, ignore=shutil.ignore_patterns("__pycache__"))
    else:
        shutil.copyfile(found.path, target)
    if found.kind == "scenario":
        typer.echo(
            f"copied scenario {found.name} to {target}; a tree beside it uses it with "
            f"'scenario: ./{target.name}' (relative to the tree file)"
        )
    else:
        typer.echo(f"copied tree {found.name} to {target}")


def register(app: typer.Typer) -> None:
    for command in (scenarios, init):
        app.command()(command)
