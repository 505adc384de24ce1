"""The exported tree: the run's own tree as BehaviorTree.CPP v4 XML, each learning node
naming its brain's ONNX file in its ``brain_file`` port, the custom kinds declared in
``<TreeNodesModel>`` (``compiler.tree_nodes_model``), so that a C++ program with matching
node classes and onnxruntime can run it and ``mdrlbt validate`` reads it.

The brains keep their settings (``<Brains>``, which BehaviorTree.CPP ignores) except
``init_from``: the exported brains are the trained ones. A scenario of the run's own (a
path) is copied beside the tree and named ``./scenario``.
"""

from __future__ import annotations

import copy
from dataclasses import replace

from mdrlbt.compiler.tree_nodes_model import declared_models
from mdrlbt.dsl.model import Attribute, NodeDoc, TreeDocument
from mdrlbt.dsl.xml_writer import write_xml
from mdrlbt.node_kinds import default_registry

BRAIN_FILE_PORT = "brain_file"
SCENARIO_FOLDER = "scenario"
TRANSIENT_BRAIN_KEYS = ("init_from",)
"""Brain settings that name where training started, not what was trained."""


def brain_file_name(brain: str) -> str:
    return f"{brain}.onnx"


def exported_document(doc: TreeDocument, own_scenario: bool) -> TreeDocument:
    """``doc`` as it is exported (see the module docstring)."""
    registry = default_registry()
    learning = {name for name, node_type in registry.types.items() if node_type.learning}
    trees: dict[str, NodeDoc] = copy.deepcopy(doc.trees)
    for root in trees.values():
        for node in root.walk():
            brain = node.attr("brain")
            if node.kind in learning and brain:
                node.attrs[BRAIN_FILE_PORT] = Attribute(brain_file_name(brain), node.pos)
    brains = {
        name: replace(
            brain,
            settings={k: v for k, v in brain.settings.items() if k not in TRANSIENT_BRAIN_KEYS},
        )
        for name, brain in doc.brains.items()
    }
    scenario = f"./{SCENARIO_FOLDER}" if own_scenario else doc.scenario
    return replace(doc, trees=trees, brains=brains, scenario=scenario, includes=[])


def tree_xml(doc: TreeDocument) -> str:
    return write_xml(doc, declared_models(doc, default_registry()))
