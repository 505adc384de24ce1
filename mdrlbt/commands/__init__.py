"""Commands of the ``mdrlbt`` command line that need the simulator or the learners (each
module has ``register(app)``; heavy imports happen inside the command functions).

Importing this package limits OpenBLAS (numpy's matrix products) to one thread unless the
user chose otherwise. Acting runs small matrix products (tens of rows) on the numpy mirror
of each policy, next to MuJoCo's stepping threads: on two cores OpenBLAS's worker threads
then spin against them and one product costs ~50x its single-threaded time. The variable is
read when numpy loads, which for these commands happens only once a command runs.
"""

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
