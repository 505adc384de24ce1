"""Runs on a Ray cluster: an experiment table's units as tasks, an evaluation's episodes in
shards over worker actors.

Ray is an optional extra (``pip install -e '.[ray]'``): only this package imports it, and
only when a command is given ``--ray``. The workers read the tree files, run directories and
table folders at the same paths as the driver (one machine, or a cluster whose nodes share
the project folder); what they compute comes back to the driver, which merges it and writes
the results as a local run does.
"""

from mdrlbt.cluster.connection import LOCAL, ClusterError, connect

__all__ = ["LOCAL", "ClusterError", "connect"]
