"""Trained trees leave the tool: ``mdrlbt export RUN --out DIR`` writes one ONNX file per
brain in ML-Agents' layout (``onnx_graph``), the tree as BehaviorTree.CPP v4 XML whose
learning nodes name their brain's file (``tree_file``) and a ``manifest.json``
(``manifest``); ``onnx_policy`` runs an exported brain with onnxruntime.

Layers: this package sits above the training and evaluation of runs (it reads a trained
run's brains) and below the commands.
"""
