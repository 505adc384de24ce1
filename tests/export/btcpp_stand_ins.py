"""Loading a tree file into BehaviorTree.CPP itself (the ``behaviortreepy`` wheel, which
wraps BehaviorTree.CPP 4.8) with a stand-in class for every kind its ``<TreeNodesModel>``
declares.

``behaviortreepy`` registers Python callbacks as actions, conditions and decorators, but
declares no ports for them and registers no control nodes. So the file goes to
BehaviorTree.CPP as written when its declared kinds have no ports in use and are no
controls; otherwise with the attributes of declared kinds left out and declared controls
loaded as ``Sequence``, while ``compiler.tree_nodes_model.undeclared`` checks those
attributes against the declared ports. BehaviorTree.CPP still reads the whole file: its
structure, the children of every node, the standard nodes and their ports, the subtrees
and remappings, and the ``<TreeNodesModel>`` itself.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Any

import pytest

KEPT = ("name",)


def stand_in_factory(models: dict[str, str]) -> Any:
    """A factory with a stand-in for every declared kind (``models``: ID -> category)."""
    bt = pytest.importorskip("behaviortreepy")
    factory = bt.BehaviorTreeFactory()
    for kind, category in models.items():
        if category == "Action":
            factory.register_simple_action(kind, lambda node: bt.NodeStatus.SUCCESS)
        elif category == "Condition":
            factory.register_simple_condition(kind, lambda node: bt.NodeStatus.SUCCESS)
        elif category == "Decorator":
            factory.register_simple_decorator(kind, lambda status, node: status)
    return factory


def as_stand_ins(text: str) -> tuple[str, dict[str, str]]:
    """The file with declared kinds reduced to what stand-ins can load, and the declared
    kinds by category."""
    root = ET.fromstring(text)
    models = {
        model.get("ID", ""): model.tag
        for element in root.iter("TreeNodesModel")
        for model in element
    }
    for tree in root.iter("BehaviorTree"):
        for node in tree.iter():
            if node.tag not in models:
                continue
            for key in [k for k in node.attrib if k not in KEPT]:
                del node.attrib[key]
            if models[node.tag] == "Control":
                node.tag = "Sequence"
    return ET.tostring(root, encoding="unicode"), models


def load_in_btcpp(text: str) -> list[str]:
    """Build the file's main tree in BehaviorTree.CPP (not ticked: a loop over stand-ins
    that always succeed would never end); the tree IDs it registered. Raises
    BehaviorTree.CPP's error for a file it refuses."""
    reduced, models = as_stand_ins(text)
    factory = stand_in_factory(models)
    if "Control" not in models.values():
        factory.register_behavior_tree_from_text(text)  # the file as written, checked whole
        factory = stand_in_factory(models)
    factory.register_behavior_tree_from_text(reduced)
    factory.create_tree(ET.fromstring(reduced).get("main_tree_to_execute", "main"))
    return sorted(factory.registered_behavior_trees())
