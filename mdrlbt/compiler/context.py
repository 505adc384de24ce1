"""What every check reads: the document, the node types it may use, and the diagnostics
found so far. ``node_type`` resolves a kind from the registry, then from the file's own
``TreeNodesModel`` declarations."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

from mdrlbt.bt.errors import TickError
from mdrlbt.bt.node import ActionNode, ControlNode, DecoratorNode
from mdrlbt.bt.registry import REQUIRED, Category, Direction, NodeType, PortSpec, Registry
from mdrlbt.bt.script import Script, parse_script
from mdrlbt.bt.status import Status
from mdrlbt.dsl.diagnostics import Diagnostic, SourcePos
from mdrlbt.dsl.model import Attribute, NodeDoc, TreeDocument

COMMON_ATTRIBUTES = ("name", "_description")
_MODEL_TYPES: dict[str, type] = {
    "int": int,
    "unsigned": int,
    "double": float,
    "float": float,
    "bool": bool,
    "str": str,
    "string": str,
    "std::string": str,
}
_MODEL_CHILDREN = {
    "Action": (0, 0),
    "Condition": (0, 0),
    "Control": (1, None),
    "Decorator": (1, 1),
    "SubTree": (0, 0),
}


@lru_cache(maxsize=4096)
def cached_script(text: str) -> Script:
    """Scripts parsed once per distinct text (a Script is immutable and shared)."""
    return parse_script(text)


def attribute_offset_pos(attribute: Attribute, offset: int) -> SourcePos:
    """The file position of character ``offset`` of an attribute's value (the loader maps
    entities, escapes and line breaks inside the value back to the file)."""
    return attribute.pos_at(offset)


def _declared_only(kind: str, category: str) -> type:
    message = (
        f"{kind} is declared in TreeNodesModel but no implementation is registered: "
        "register a node class for it with @register_node"
    )

    def refuse(self: object) -> Status:
        raise TickError(message)

    base = {"Control": ControlNode, "Decorator": DecoratorNode}.get(category, ActionNode)
    return type(kind, (base,), {"__slots__": (), "execute_tick": refuse})


def model_node_type(kind: str, model: dict[str, object]) -> NodeType:
    """A NodeType for a kind the file declares in ``TreeNodesModel`` (ports from the model)."""
    category = str(model.get("category", "Action"))
    ports: list[PortSpec] = []
    raw_ports = model.get("ports", {})
    for name, spec in raw_ports.items() if isinstance(raw_ports, dict) else ():
        spec = spec if isinstance(spec, dict) else {}
        direction = Direction(spec.get("direction", "input"))
        value_type = _MODEL_TYPES.get(str(spec.get("type", "")), object)
        default = spec.get("default", REQUIRED)
        ports.append(PortSpec(str(name), value_type, direction, default))
    low, high = _MODEL_CHILDREN.get(category, (0, 0))
    return NodeType(
        kind,
        Category(category) if category in Category.__members__.values() else Category.ACTION,
        tuple(ports),
        low,
        high,
        lambda: _declared_only(kind, category),
        "Declared in the file's TreeNodesModel.",
    )


@dataclass
class CheckContext:
    doc: TreeDocument
    registry: Registry
    diagnostics: list[Diagnostic] = field(default_factory=list)
    _model_types: dict[str, NodeType] = field(default_factory=dict)

    def node_type(self, kind: str) -> NodeType | None:
        found = self.registry.get(kind)
        if found is not None:
            return found
        if kind in self._model_types:
            return self._model_types[kind]
        model = self.doc.node_models.get(kind)
        if isinstance(model, dict):
            self._model_types[kind] = model_node_type(kind, model)
            return self._model_types[kind]
        return None

    def error(self, pos: SourcePos, message: str, hint: str = "", code: str = "") -> None:
        self.diagnostics.append(Diagnostic(pos, message, hint, code))


def node_label(node: NodeDoc) -> str:
    name = node.attr("name")
    return node.kind if not name or name == node.kind else f"{node.kind} '{name}'"
