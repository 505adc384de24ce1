"""Tools the tests and the benchmarks share: build tree documents in code, a scripted
leaf that returns a given sequence of statuses and records every tick and halt, and the
YAML text of a small learning tree that trains in a few hundred steps. It sits above the
compiler (it compiles the trees it builds).

    doc = document(node("Sequence", node("Scripted", name="a", statuses="R,S"), ...))
    tree = compile_tree(doc, scripted_registry()).instantiate(context=Recorder())

Positions are those of an XML file written one node per line: node ``k`` (pre-order,
counting from 1 over all trees) is on line ``k + 1``, column 1; its attributes follow
``<Kind`` on that line, and an attribute's ``pos`` is where its value's text starts.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from mdrlbt.bt.node import ActionNode
from mdrlbt.bt.registry import Category, NodeType, PortSpec, Registry
from mdrlbt.bt.status import FAILURE, RUNNING, SKIPPED, SUCCESS, Status
from mdrlbt.dsl.diagnostics import SourcePos
from mdrlbt.dsl.model import Attribute, BrainDoc, NodeDoc, TreeDocument
from mdrlbt.node_kinds import default_registry

TEST_FILE = "tree.xml"
_LETTERS = {"S": SUCCESS, "F": FAILURE, "R": RUNNING, "K": SKIPPED}
_LETTER_OF = {status: letter for letter, status in _LETTERS.items()}


@dataclass
class Recorder:
    """The context of a test tree: what scripted leaves did, in order."""

    events: list[str] = field(default_factory=list)

    def take(self) -> list[str]:
        events, self.events = self.events, []
        return events


class ScriptedLeaf(ActionNode):
    """Returns the statuses of its ``statuses`` port (``S``, ``F``, ``R``, ``K`` for
    SKIPPED), one per tick, repeating the last; logs ``name:S`` (the letter of the status)
    per tick and ``name:halt``."""

    __slots__ = ("_plan", "_next")

    def setup(self) -> None:
        self._plan = [_LETTERS[letter.strip()] for letter in self.get_input("statuses").split(",")]
        self._next = 0

    def tick(self) -> Status:
        status = self._plan[min(self._next, len(self._plan) - 1)]
        self._next += 1
        self.tree.context.events.append(f"{self.name}:{_LETTER_OF[status]}")
        return status

    def halt(self) -> None:
        self.tree.context.events.append(f"{self.name}:halt")
        super().halt()


SCRIPTED = NodeType(
    "Scripted",
    Category.ACTION,
    (PortSpec("statuses", str, default="S"),),
    factory=ScriptedLeaf,
    description="Test leaf returning a scripted sequence of statuses.",
)


def scripted_registry() -> Registry:
    registry = default_registry().copy()
    registry.add(SCRIPTED, replace=True)
    return registry


def node(kind: str, *children: NodeDoc, **attrs: Any) -> NodeDoc:
    """A NodeDoc; positions are assigned by :func:`document`. ``if_``/``else_`` stand for
    the Python keywords ``if``/``else``."""
    built = NodeDoc(kind, SourcePos(TEST_FILE, 0, 1), children=list(children))
    for name, value in attrs.items():
        built.attrs[name.rstrip("_")] = Attribute(str(value), SourcePos(TEST_FILE, 0, 0))
    return built


def _place(root: NodeDoc, first_line: int) -> int:
    line = first_line
    for current in root.walk():
        current.pos = SourcePos(TEST_FILE, line, 1)
        column = 2 + len(current.kind)
        for name, attribute in current.attrs.items():
            value_column = column + 1 + len(name) + 2
            attribute.pos = SourcePos(TEST_FILE, line, value_column)
            column = value_column + len(attribute.value) + 1
        line += 1
    return line


def document(
    root: NodeDoc,
    trees: dict[str, NodeDoc] | None = None,
    brains: dict[str, dict[str, Any]] | None = None,
) -> TreeDocument:
    """A TreeDocument with ``root`` as tree ``main``, other ``trees`` after it, and
    ``brains`` (name -> settings; positions after the trees, one key per line)."""
    doc = TreeDocument(TEST_FILE, SourcePos(TEST_FILE, 1, 1))
    doc.trees = {"main": root, **(trees or {})}
    line = 2
    for tree_root in doc.trees.values():
        line = _place(tree_root, line)
    for name, settings in (brains or {}).items():
        brain = BrainDoc(name, SourcePos(TEST_FILE, line, 1), dict(settings))
        line += 1
        for key, value in settings.items():
            brain.key_pos[key] = SourcePos(TEST_FILE, line, 3)
            line += 1
            if isinstance(value, dict):
                for inner in value:
                    brain.key_pos[f"{key}.{inner}"] = SourcePos(TEST_FILE, line, 5)
                    line += 1
        doc.brains[name] = brain
    return doc


def small_tree(
    name: str = "tiny",
    *,
    hyperparameters: str = "{batch_size: 32, buffer_size: 96, num_epoch: 1}",
    normalize: bool = False,
    extra_settings: tuple[str, ...] = (),
    max_steps: int | None = 30,
) -> str:
    """The YAML text of a small learning tree on fire_rescue_1: one PPO ``navigator``
    (observations ``[target, self]``, move4, 16 hidden units in one layer) under a Sequence
    of two Learn nodes reaching the victim, then the fire.

    ``hyperparameters`` is the brain's flow mapping as written; ``normalize`` adds
    ``normalize: true`` to its network settings; ``extra_settings`` are further lines of the
    brain (``"frozen: true"``), after its network settings; ``max_steps`` is each Learn
    node's ``max_steps`` (``None``: none, the brain follows the step budget). Tests edit the
    text with ``str.replace`` and expect diagnostics at its lines and columns, so its layout
    stays as it is.

        path.write_text(small_tree("small", max_steps=40, extra_settings=("frozen: true",)))
    """
    network = "hidden_units: 16, num_layers: 1" + (", normalize: true" if normalize else "")
    extra = "".join(f"    {line}\n" for line in extra_settings)
    limit = "" if max_steps is None else f", max_steps: {max_steps}"
    learns = "".join(
        f"      - Learn: {{brain: navigator, goal: reach, target: {target}{limit}}}\n"
        for target in ("victim", "fire")
    )
    return f"""\
mdrlbt: 1
name: {name}
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [target, self]
    actions: move4
    hyperparameters: {hyperparameters}
    network_settings: {{{network}}}
{extra}root:
  Sequence:
    children:
{learns}"""


def run_ticks(
    doc: TreeDocument,
    ticks: int,
    clock_steps: list[float] | None = None,
    blackboard: dict[str, Any] | None = None,
) -> tuple[list[tuple[str, list[str]]], str]:
    """Tick a test tree ``ticks`` times; per tick the root status name and the events of
    that tick. ``clock_steps[i]`` seconds are added to a manual clock before tick ``i``.
    Returns the log and the tree drawn after the last tick."""
    from mdrlbt.bt.blackboard import Blackboard
    from mdrlbt.bt.tree import ManualClock
    from mdrlbt.compiler import compile_tree

    clock = ManualClock()
    board = Blackboard()
    for key, value in (blackboard or {}).items():
        board[key] = value
    recorder = Recorder()
    tree = compile_tree(doc, scripted_registry()).instantiate(board, recorder, clock)
    log: list[tuple[str, list[str]]] = []
    for index in range(ticks):
        if clock_steps is not None:
            clock.advance(clock_steps[index])
        status = tree.tick_once()
        log.append((status.name, recorder.take()))
    return log, tree.render()


def xml_document(xml: str) -> TreeDocument:
    """A document read from BT.CPP-style XML text (file name ``tree.xml``); raises
    ``DiagnosticError`` if the XML loader reports an error."""
    from mdrlbt.dsl.diagnostics import DiagnosticError, Severity
    from mdrlbt.dsl.source import SourceText
    from mdrlbt.dsl.xml_loader import load_xml

    doc, diagnostics = load_xml(SourceText(TEST_FILE, xml))
    errors = [d for d in diagnostics if d.severity == Severity.ERROR]
    if doc is None or errors:
        raise DiagnosticError(errors)
    return doc


def run_xml(
    xml: str,
    ticks: int,
    blackboard: dict[str, Any] | None = None,
    clock_steps: list[float] | None = None,
    exactly_once: bool = False,
) -> tuple[list[tuple[str, list[str]]], Any]:
    """Like :func:`run_ticks` for XML text; returns the log and the tree (to read its
    blackboard). ``exactly_once`` ticks with ``tick_exactly_once`` instead of ``tick_once``."""
    from mdrlbt.bt.blackboard import Blackboard
    from mdrlbt.bt.clock import ManualClock
    from mdrlbt.compiler import compile_tree

    clock = ManualClock()
    board = Blackboard()
    for key, value in (blackboard or {}).items():
        board[key] = value
    recorder = Recorder()
    tree = compile_tree(xml_document(xml), scripted_registry()).instantiate(board, recorder, clock)
    tick = tree.tick_exactly_once if exactly_once else tree.tick_once
    log: list[tuple[str, list[str]]] = []
    for index in range(ticks):
        if clock_steps is not None:
            clock.advance(clock_steps[index])
        status = tick()
        log.append((status.name, recorder.take()))
    return log, tree
