"""Node models: BT.CPP's ``<TreeNodesModel>`` declarations of custom node IDs and their ports.

A file may declare the nodes it uses (Groot2 writes these). The compiler reads them from
``TreeDocument.node_models`` (shape documented there) to know the ports of IDs the registry
lacks. In XML a port is ``<input_port name="goal" type="str" default="x">text</input_port>``
(``output_port``, ``inout_port``); in YAML it is ``goal: {direction: input, type: str,
default: x, description: text}``.
"""

from __future__ import annotations

CATEGORIES = ("Action", "Condition", "Control", "Decorator", "SubTree")
DIRECTIONS = ("input", "output", "inout")
MODEL_KEYS = ("category", "ports", "attributes")
PORT_KEYS = ("direction", "type", "default", "description")
PORT_ELEMENTS = {f"{direction}_port": direction for direction in DIRECTIONS}
PORT_ATTRIBUTES = ("name", "type", "default")
