"""mdrlbt: behavior trees with deep-RL learning nodes (MDRL-BT), trained in MuJoCo scenes.

Layers, bottom first (a module imports only its own package and lower layers; the order is
written down and checked in ``tests/test_layers.py``): modules of the standard library only
(``package_data``: the built-in scenarios and trees, ``exit_codes``, ...); the ground floor
``bt`` (tick runtime), ``dsl`` (tree files as text) and ``rl`` (PPO, SAC); ``learning`` and
``sim``; ``node_kinds``; ``compiler``; ``testing`` and ``recording`` (recorded episodes,
Groot2 traces, the viewer); the training, evaluation and experiment runs; ``export``
(ONNX brains, BehaviorTree.CPP XML, a manifest); ``cli``.
"""

__version__ = "0.1.0"
