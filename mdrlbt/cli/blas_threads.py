"""Limits OpenBLAS (numpy's matrix products) to one thread unless the user chose otherwise;
the commands that simulate or learn import this module first.

Acting runs small matrix products (tens of rows) on the numpy mirror of each policy, next to
MuJoCo's stepping threads: on two cores OpenBLAS's worker threads then spin against them and
one product costs ~50x its single-threaded time. The variable is read when numpy loads,
which for these commands happens only once a command runs.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
