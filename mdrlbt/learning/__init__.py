"""Learning nodes of MDRL-BT: learning action nodes (``Learn``, Algorithm 2 of the paper) and
learning composite nodes (``LearningSequence`` / ``LearningFallback``, Algorithm 1)."""
