"""``mdrlbt experiment``: train and evaluate every row of a results table (the MDRL-BT
paper's Table 1 in ``experiments/table1.yaml``), resumably, and compare with the paper."""

from mdrlbt.experiment.table import Claim, Defaults, ExperimentTable, PaperValues, Row
from mdrlbt.experiment.table_loader import LoadedTable, load_table

__all__ = [
    "Claim",
    "Defaults",
    "ExperimentTable",
    "LoadedTable",
    "PaperValues",
    "Row",
    "load_table",
]
