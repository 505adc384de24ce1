"""A scenario's ``scene.xml`` read as text, without MuJoCo: what ``mdrlbt validate`` can check
of a scene, and what the world checks before MuJoCo compiles it.

The file must be UTF-8 text without NUL bytes, well-formed XML (read with the same hardened
parser as tree files: no DOCTYPE, no entities), every ``<option timestep>`` a finite
number of seconds above 0 (MuJoCo accepts ``timestep="nan"``, and a clock that never
advances would run an evaluation forever), and every number of every attribute finite.
Each problem names the scene file and its line.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, SourcePos
from mdrlbt.dsl.source import FileKind, read_source
from mdrlbt.dsl.xml_reader import XAttr, XElement, parse_xml
from mdrlbt.sim.task_loader import LoadedTask

SCENE_FILES = FileKind("a scene file", "scene files", "MJCF .xml", "an MJCF .xml file")


SCENE_START = "an MJCF scene starts with <mujoco>"


def _for_scenes(problem: Diagnostic) -> Diagnostic:
    """A problem the tree files' XML reader found, with its hint said of scenes."""
    hint = SCENE_START if problem.code == "xml.empty" else problem.hint
    return replace(problem, hint=hint.replace("tree files", "scene files"))


def scene_path(loaded: LoadedTask) -> Path:
    """The scene file a task file names (``scene:``, read from the task file's folder)."""
    return loaded.directory / loaded.config.scene


def timestep_problem(value: float | str, pos: SourcePos) -> Diagnostic | None:
    """A diagnostic unless ``value`` is a finite number of seconds above 0."""
    try:
        seconds = float(value)
    except ValueError:
        seconds = math.nan
    if math.isfinite(seconds) and seconds > 0:
        return None
    return Diagnostic(
        pos,
        f"option timestep must be a finite number of seconds above 0, got {str(value)!r}",
        'e.g. <option timestep="0.02"/>',
        code="scene-timestep",
    )


TEXT_ATTRIBUTES = frozenset(
    {
        "name", "class", "childclass", "model", "prefix", "file", "content_type", "material",
        "texture", "mesh", "hfield", "skin", "joint", "joint1", "joint2", "body", "body1",
        "body2", "site", "site1", "site2", "geom", "geom1", "geom2", "tendon", "actuator",
        "target", "objtype", "objname", "refname", "reftype", "key", "type", "slidersite",
        "cranksite", "jointinparent", "user",
    }
)  # fmt: skip
"""MJCF attributes that hold names or words, never numbers (a body may be named "inf")."""


def _number(token: str) -> float | None:
    try:
        return float(token)
    except ValueError:
        return None


def non_finite_problem(element: XElement, name: str, attribute: XAttr) -> Diagnostic | None:
    """A diagnostic when an attribute of numbers holds ``nan``, ``inf`` or a number too
    large for a double (``1e999``): MuJoCo accepts them and simulates nan."""
    if name in TEXT_ATTRIBUTES:
        return None
    numbers = [_number(token) for token in attribute.value.split()]
    if not numbers or None in numbers or all(math.isfinite(n) for n in numbers if n is not None):
        return None
    return Diagnostic(
        attribute.value_pos or attribute.pos,
        f"<{element.tag}> {name}={attribute.value!r} holds a number that is not finite",
        "write finite numbers: MuJoCo would simulate nan",
        code="scene-number",
    )


def _elements(root: XElement) -> list[XElement]:
    found, stack = [], [root]
    while stack:
        element = stack.pop()
        found.append(element)
        stack.extend(reversed(element.children))
    return found


MAX_SCENE_FILES = 64
"""A scene and its ``<include>`` files; more are refused (an include loop is one)."""


def scene_text_problems(loaded: LoadedTask) -> list[Diagnostic]:
    """Every problem found in the text of ``loaded``'s scene file and of the files it
    includes (none: MuJoCo may load them)."""
    path = scene_path(loaded)
    if not path.exists():
        return [
            Diagnostic(
                loaded.pos(("scene",)),
                f"scene: no file {loaded.config.scene!r} next to the task file",
                f"looked for {path}",
                code="scene-missing",
            )
        ]
    problems: list[Diagnostic] = []
    pending, read = [path], 0
    while pending and read < MAX_SCENE_FILES:
        problems += _file_problems(pending.pop(0), path.parent, pending)
        read += 1
    if pending:
        problems.append(
            Diagnostic(
                SourcePos(str(path), 1, 1),
                f"more than {MAX_SCENE_FILES} files included",
                "check the <include> elements for a loop",
                code="scene-include",
            )
        )
    return problems


def _file_problems(path: Path, folder: Path, pending: list[Path]) -> list[Diagnostic]:
    """The problems of one MJCF file; the files it includes go to ``pending`` (MuJoCo reads
    them from the main scene's folder)."""
    try:
        source = read_source(str(path), SCENE_FILES)
    except DiagnosticError as error:
        return list(error.diagnostics)
    root, problems = parse_xml(source)
    if root is None or problems:
        return [_for_scenes(problem) for problem in problems]
    if root.tag != "mujoco":
        return [
            Diagnostic(
                root.pos,
                f"the document element is <{root.tag}>",
                SCENE_START,
                code="scene-root",
            )
        ]
    for element in _elements(root):
        included = element.attrs.get("file") if element.tag == "include" else None
        if included is not None:
            target = folder / included.value
            if target.is_file():
                pending.append(target)
            else:
                problems.append(
                    Diagnostic(
                        included.value_pos or included.pos,
                        f"<include> file {included.value!r} "
                        + ("is not a regular file" if target.exists() else "does not exist"),
                        f"looked for {target}",
                        code="scene-include",
                    )
                )
        for name, attribute in element.attrs.items():
            if element.tag == "option" and name == "timestep":
                found = timestep_problem(attribute.value, attribute.value_pos or attribute.pos)
            else:
                found = non_finite_problem(element, name, attribute)
            if found is not None:
                problems.append(found)
    return problems
