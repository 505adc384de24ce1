"""Ranges of command-line values shared by several commands (typer checks them: a value
outside is a usage error, exit 2)."""

SEED_MAX = 2**32 - 1
"""Seeds are numpy's: 0 to 2**32 - 1 (each brain's learner seeds torch from it)."""

EPISODES_MAX = 10**8
"""The most episodes one evaluation plays: each one's score, time and counts are kept (about
60 bytes) for its statistics, and 10**8 of them take days at the loop's speed."""

TICKS_MAX = 10**6
"""The most ticks ``mdrlbt tick`` runs: it prints a line per tick (and a recording keeps
each), all held until the run ends."""

PERIOD_MS_MAX = 86_400_000.0
"""The longest simulated time between two ticks, a day: the clock must stay finite."""

BUDGET_SCALE_MAX = 1000.0
"""The most ``experiment --budget-scale`` multiplies a table's training steps by: every
budget stays a count of steps a run can reach (a thousand times Table 1's is 10**10)."""

ENVS_MAX = 65_536
"""The most copies a command steps together: each holds its MuJoCo data, its tree and its
buffers' rows (65,536 copies of fire_rescue_1 take about 1.3 GB before any buffer)."""
