"""BehaviorTree.CPP v4 XML read into a ``TreeDocument`` (BT.CPP files of standard nodes load
unchanged; learning nodes are element names like any other).

::

    <root BTCPP_format="4" main_tree_to_execute="main" name="exp1" scenario="fire_rescue_1">
      <include path="rescue.xml"/>
      <Brains><Brain ID="planner" algorithm="sac" observations="tasks, targets"/></Brains>
      <BehaviorTree ID="main">
        <LearningSequence brain="planner">
          <Learn name="save_victim" brain="navigator" goal="reach" target="victim"/>
          <SubTree ID="Rescue" _autoremap="true"/>
        </LearningSequence>
      </BehaviorTree>
      <TreeNodesModel><Action ID="MoveTo"><input_port name="goal"/></Action></TreeNodesModel>
    </root>

``<Action ID="X"/>`` (and ``Condition``, ``Control``, ``Decorator``) is the node kind ``X``,
like ``<X/>``. ``name``, ``scenario`` and ``mdrlbt`` (format version) on ``<root>`` and the
``<Brains>`` element are this tool's additions; BT.CPP ignores them.

Includes: ``<include path="..."/>`` is read relative to the including file, recursively, as
in BT.CPP. To read a shared tree file without letting it read anything else on the machine,
an include must be a relative path, and the file it names (symbolic links resolved) must lie
inside the directory of the file given on the command line (or ``include_root``). A file
included twice is read once; an include cycle is reported at the include that closes it.

Comments: those before an element (:mod:`mdrlbt.dsl.xml_reader`) go to the node it is, to
the root node of a ``<BehaviorTree>`` (those after a node's last child, to that child's
``after_comments``), to the brain of a ``<Brain>`` (with those inside
it), to ``TreeDocument.comments`` under ``mdrlbt`` for ``<root>``, ``brains`` for
``<Brains>`` and ``node_models`` for ``<TreeNodesModel>`` (with those inside it). Comments
at an ``<include>`` are dropped.
"""

from __future__ import annotations

import os

from mdrlbt.dsl.diagnostics import Diagnostic, DiagnosticError, Severity, SourcePos
from mdrlbt.dsl.model import (
    END_COMMENTS,
    FORMAT_VERSION,
    Attribute,
    BrainDoc,
    NodeDoc,
    TreeDocument,
)
from mdrlbt.dsl.names import choices_hint, name_problem
from mdrlbt.dsl.source import SourceText, read_source
from mdrlbt.dsl.xml_brains import BRAIN_ID, BrainReader
from mdrlbt.dsl.xml_node_models import read_node_models
from mdrlbt.dsl.xml_reader import XElement, nested_comments, parse_xml

INSIDE_FILE_PROBLEMS = frozenset({"source.binary", "source.encoding"})
"""Problems of an included file found at a place inside it (the others concern the file
as a whole and are reported at the ``<include>``)."""
ROOT_ATTRIBUTES = ("BTCPP_format", "main_tree_to_execute", "mdrlbt", "name", "scenario")
ROOT_ELEMENTS = ("BehaviorTree", "include", "TreeNodesModel", "Brains")
WRAPPER_ELEMENTS = ("Action", "Condition", "Control", "Decorator")
MAX_INCLUDED_FILES = 256


class _XmlLoader:
    def __init__(self, top_path: str, include_root: str | None) -> None:
        base = include_root if include_root is not None else os.path.dirname(top_path) or "."
        self.include_root = os.path.realpath(base)
        self.diagnostics: list[Diagnostic] = []
        self.doc = TreeDocument(path=top_path, pos=SourcePos(top_path, 1, 1))
        self.tree_pos: dict[str, SourcePos] = {}
        self.reading: list[str] = []
        self.read: set[str] = set()
        self.main_attr: tuple[str, SourcePos] | None = None

    def error(self, pos: SourcePos, message: str, hint: str, code: str) -> None:
        self.diagnostics.append(Diagnostic(pos, message, hint, code))

    def warn(self, pos: SourcePos, message: str, hint: str, code: str) -> None:
        self.diagnostics.append(Diagnostic(pos, message, hint, code, Severity.WARNING))

    # -- files -----------------------------------------------------------------------------

    def read_file(self, source: SourceText, is_main: bool) -> bool:
        """Read one file's trees, brains and models; ``False`` if it is not a tree file."""
        root, problems = parse_xml(source)
        self.diagnostics.extend(problems)
        if root is None:
            return False
        if root.tag != "root":
            self.error(
                root.pos,
                f"the document element is <{root.tag}>",
                'a BehaviorTree.CPP file starts with <root BTCPP_format="4">',
                "xml.root",
            )
            return False
        if is_main:
            self.doc.pos = root.pos
            self.keep_comments("mdrlbt", root.comments)
            self.keep_comments(END_COMMENTS, root.end_comments)
        self.root_attributes(root, is_main)
        self.no_text(root)
        for child in root.children:
            if child.tag == "BehaviorTree":
                self.behavior_tree(child)
            elif child.tag == "include":
                self.include(child, source)
            elif child.tag == "TreeNodesModel":
                self.node_models(child)
            elif child.tag == "Brains":
                self.brains(child, source)
            else:
                self.error(
                    child.pos,
                    f"unknown element <{child.tag}> in <root>",
                    choices_hint(child.tag, ROOT_ELEMENTS),
                    "xml.root_element",
                )
        return True

    def root_attributes(self, root: XElement, is_main: bool) -> None:
        for name, attr in root.attrs.items():
            if name not in ROOT_ATTRIBUTES:
                self.error(
                    attr.pos,
                    f"unknown attribute '{name}' on <root>",
                    choices_hint(name, ROOT_ATTRIBUTES),
                    "xml.root_attribute",
                )
        version = root.attrs.get("BTCPP_format")
        if version is None:
            self.warn(
                root.pos,
                "<root> has no BTCPP_format: read as BehaviorTree.CPP version 4",
                'add BTCPP_format="4"',
                "xml.format_missing",
            )
        elif version.value == "3":
            self.error(
                version.pos,
                "BehaviorTree.CPP version 3 files are not supported",
                "convert it to version 4 (BT.CPP's convert_v3_to_v4.py) and write "
                'BTCPP_format="4"',
                "xml.format_v3",
            )
        elif version.value != "4":
            self.error(
                version.pos,
                f"unknown BTCPP_format '{version.value}'",
                'write BTCPP_format="4"',
                "xml.format",
            )
        if not is_main:
            return
        own = root.attrs.get("mdrlbt")
        if own is not None and own.value != str(FORMAT_VERSION):
            self.error(
                own.pos,
                f"unsupported format version '{own.value}'",
                f'this mdrlbt reads version {FORMAT_VERSION}: write mdrlbt="{FORMAT_VERSION}"',
                "xml.version",
            )
        for key in ("name", "scenario"):
            if key in root.attrs:
                setattr(self.doc, key, root.attrs[key].value)
        main = root.attrs.get("main_tree_to_execute")
        if main is not None:
            self.main_attr = (main.value, main.pos)

    def include(self, element: XElement, source: SourceText) -> None:
        self.no_text(element)
        path_attr = element.attrs.get("path")
        for name, attr in element.attrs.items():
            if name != "path":
                self.error(
                    attr.pos,
                    f"unknown attribute '{name}' on <include>",
                    "ROS packages are not searched; give path= relative to this file",
                    "xml.include_attribute",
                )
        if path_attr is None:
            self.error(
                element.pos,
                "<include> needs path=",
                'e.g. <include path="sub.xml"/>',
                "xml.include_path",
            )
            return
        path = path_attr.value
        if os.path.isabs(path) or not path:
            self.error(
                path_attr.pos,
                f"include path '{path}' is not a relative path",
                "give a path relative to this file, e.g. subtrees/rescue.xml",
                "xml.include_absolute",
            )
            return
        shown = os.path.normpath(os.path.join(os.path.dirname(source.path), path))
        real = os.path.realpath(shown)
        if os.path.commonpath([real, self.include_root]) != self.include_root:
            self.error(
                path_attr.pos,
                f"include '{path}' leads outside {self.include_root}",
                "tree files may include only files in the directory of the file given, or below it",
                "xml.include_outside",
            )
            return
        if real in self.reading:
            chain = " -> ".join(
                os.path.basename(p) for p in self.reading[self.reading.index(real) :]
            )
            self.error(
                path_attr.pos,
                f"include cycle: {chain} -> {os.path.basename(real)}",
                "remove one of these includes",
                "xml.include_cycle",
            )
            return
        if real in self.read:
            return
        if len(self.read) >= MAX_INCLUDED_FILES:
            self.error(
                path_attr.pos,
                "too many included files",
                f"at most {MAX_INCLUDED_FILES}",
                "xml.include_count",
            )
            return
        try:
            included = read_source(shown)
        except DiagnosticError as error:
            for problem in error.diagnostics:
                if problem.code in INSIDE_FILE_PROBLEMS:  # at its place in the included file
                    self.error(
                        problem.pos,
                        problem.message,
                        f"{problem.hint}; included at {path_attr.pos}",
                        problem.code,
                    )
                    continue
                self.error(
                    path_attr.pos,
                    f"cannot include '{path}': {problem.message}",
                    problem.hint if problem.code != "source.missing" else f"looked for {shown}",
                    "xml.include_file",
                )
            return
        self.read.add(real)
        self.doc.includes.append(shown)
        self.reading.append(real)
        self.read_file(included, is_main=False)
        self.reading.pop()

    # -- trees and nodes -------------------------------------------------------------------

    def behavior_tree(self, element: XElement) -> None:
        self.no_text(element)
        id_attr = element.attrs.get("ID")
        for name, attr in element.attrs.items():
            if name != "ID":
                self.warn(
                    attr.pos,
                    f"attribute '{name}' of <BehaviorTree> is ignored",
                    "a <BehaviorTree> has only ID=",
                    "xml.tree_attribute",
                )
        tree_id = id_attr.value if id_attr is not None else f"BehaviorTree_{len(self.tree_pos)}"
        if id_attr is not None and self.name_ok(tree_id, id_attr.pos, "tree ID") is None:
            return
        if tree_id in self.tree_pos:
            first = self.tree_pos[tree_id]
            self.error(
                element.pos,
                f"a second tree with ID '{tree_id}'",
                f"the first is at {first}; rename one",
                "xml.tree_twice",
            )
            return
        self.tree_pos[tree_id] = element.pos
        if len(element.children) != 1:
            where = element.children[1].pos if element.children else element.pos
            self.error(
                where,
                f'<BehaviorTree ID="{tree_id}"> must hold exactly one node, '
                f"not {len(element.children)}",
                "wrap several nodes in a <Sequence> or another control node",
                "xml.tree_children",
            )
            return
        node = self.node(element.children[0])
        if node is not None:
            node.comments[:0] = element.comments
            node.after_comments.extend(element.end_comments)
            self.doc.trees[tree_id] = node

    def node(self, element: XElement) -> NodeDoc | None:
        self.no_text(element)
        attrs = dict(element.attrs)
        kind = element.tag
        if kind in WRAPPER_ELEMENTS:
            id_attr = attrs.pop("ID", None)
            if id_attr is None:
                self.error(
                    element.pos,
                    f"<{kind}> needs ID=",
                    f'e.g. <{kind} ID="MoveTo"/>',
                    "xml.wrapper_id",
                )
                return None
            kind = id_attr.value
        if self.name_ok(kind, element.pos, "node kind") is None:
            return None
        node = NodeDoc(kind=kind, pos=element.pos, comments=list(element.comments))
        for name, attr in attrs.items():
            if self.name_ok(name, attr.pos, "attribute") is not None:
                node.attrs[name] = Attribute(attr.value, attr.pos, attr.value_pos, attr.anchors)
        children = (self.node(child) for child in element.children)
        node.children = [child for child in children if child is not None]
        # comments after the last child stay after it (inside a leaf: after the leaf)
        last = node.children[-1] if node.children else node
        last.after_comments.extend(element.end_comments)
        return node

    def name_ok(self, name: str, pos: SourcePos, what: str) -> str | None:
        problem = name_problem(name)
        if problem is None:
            return name
        self.error(pos, f"{what} '{name}' {problem}", "e.g. MoveTo", "xml.name")
        return None

    def no_text(self, element: XElement) -> None:
        if element.text_pos is not None:
            self.error(
                element.text_pos,
                f"text inside <{element.tag}> is not allowed",
                "give values as attributes; comments go in <!-- -->",
                "xml.text",
            )

    # -- node models and brains ------------------------------------------------------------

    def keep_comments(self, key: str, comments: list[str]) -> None:
        if comments:
            self.doc.comments.setdefault(key, []).extend(comments)

    def node_models(self, element: XElement) -> None:
        self.no_text(element)
        self.keep_comments("node_models", nested_comments(element))
        read_node_models(element, self.doc, self.diagnostics)

    def brains(self, element: XElement, source: SourceText) -> None:
        self.no_text(element)
        self.keep_comments("brains", element.comments)
        reader = BrainReader(source, self.diagnostics)
        for child in element.children:
            id_attr = child.attrs.get(BRAIN_ID)
            if child.tag != "Brain" or id_attr is None:
                self.error(
                    child.pos,
                    f"<Brains> holds <Brain ID=...> elements, not <{child.tag}>"
                    if child.tag != "Brain"
                    else "<Brain> needs ID=",
                    '<Brain ID="navigator" algorithm="ppo"/>',
                    "xml.brain",
                )
                continue
            if self.name_ok(id_attr.value, id_attr.pos, "brain name") is None:
                continue
            if id_attr.value in self.doc.brains:
                self.error(
                    id_attr.pos,
                    f"brain '{id_attr.value}' is defined twice",
                    f"the first is at {self.doc.brains[id_attr.value].pos}",
                    "xml.brain_twice",
                )
                continue
            brain = BrainDoc(name=id_attr.value, pos=child.pos, comments=nested_comments(child))
            brain.settings = reader.settings(child, "", brain.key_pos, top=True)
            self.doc.brains[brain.name] = brain

    # -- the main tree ---------------------------------------------------------------------

    def finish(self) -> None:
        trees = self.doc.trees
        if not trees and not self.tree_pos:
            self.error(
                self.doc.pos,
                "no <BehaviorTree> in the file",
                '<BehaviorTree ID="main"> holds the tree',
                "xml.no_tree",
            )
            return
        if self.main_attr is not None:
            main, pos = self.main_attr
            if main not in self.tree_pos:
                self.error(
                    pos,
                    f"main_tree_to_execute names no tree: '{main}'",
                    choices_hint(main, list(self.tree_pos)),
                    "xml.main_tree",
                )
                return
        elif len(self.tree_pos) == 1:
            main = next(iter(self.tree_pos))
        else:
            self.error(
                self.doc.pos,
                "several trees and no main_tree_to_execute",
                "name the tree to run: " + ", ".join(self.tree_pos),
                "xml.main_tree",
            )
            return
        self.doc.main_tree = main
        if main in trees:
            self.doc.trees = {main: trees[main], **{k: v for k, v in trees.items() if k != main}}


def load_xml(
    source: SourceText, include_root: str | None = None
) -> tuple[TreeDocument | None, list[Diagnostic]]:
    """Read an XML tree file and its includes; the document is ``None`` if unusable."""
    loader = _XmlLoader(source.path, include_root)
    loader.read.add(os.path.realpath(source.path))
    loader.reading.append(os.path.realpath(source.path))
    if not loader.read_file(source, is_main=True):
        return None, loader.diagnostics
    loader.finish()
    return loader.doc, loader.diagnostics
