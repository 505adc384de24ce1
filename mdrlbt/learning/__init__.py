"""Learning nodes of MDRL-BT and their brains.

- the nodes: ``Learn`` (learning action node, Algorithm 2 of the paper: ``action_node``),
  ``LearningSequence`` / ``LearningFallback`` (learning composite or option nodes,
  Algorithm 1: ``option_node``), their declarations without torch (``node_types``);
- how they attach to brains and to the world (``attachment``: goals, observers, the reward
  ledger, one ``CopyLearning`` per copy);
- the brains: what one is built from (``brain_specs``, defaults by role in ``defaults``),
  ``brains`` (the request queue, the parked ``Learn`` nodes whose trees wait on their brain
  and are checked all at once, ``Brain`` and ``ActionBrain``), ``option_brain``
  (``OptionBrain`` and the child orders it chooses), their transitions (``transitions``:
  open ones with their per-step rewards, staged ones, the ledger), observers
  (``observers``) and the one checkpoint format of a run (``checkpoints``).

Layers: above ``bt`` and ``rl``; it knows no scenario (``run`` joins it to ``sim``).
"""
