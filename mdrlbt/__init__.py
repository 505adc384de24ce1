"""mdrlbt: behavior trees with deep-RL learning nodes (MDRL-BT), trained in MuJoCo scenes."""

__version__ = "0.1.0"
