"""Ranges of command-line values shared by several commands (typer checks them: a value
outside is a usage error, exit 2)."""

SEED_MAX = 2**32 - 1
"""Seeds are numpy's: 0 to 2**32 - 1 (each brain's learner seeds torch from it)."""

EPISODES_MAX = 10**8
"""The most episodes one evaluation plays: each one's score, time and counts are kept (about
60 bytes) for its statistics, and 10**8 of them take days at the loop's speed."""
