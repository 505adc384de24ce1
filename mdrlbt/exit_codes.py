"""The exit codes of every ``mdrlbt`` command, one contract for all of them.

- ``OK`` (0): the command did what was asked.
- ``FAILED`` (1): an internal error: one line ``mdrlbt: error: KIND: message`` on stderr
  (``--debug`` shows the traceback), or training that diverged.
- ``INVALID`` (2): bad input or usage: file:line:col diagnostics or one line saying what is
  wrong and what would be right. Nothing was written.
- ``INTERRUPTED`` (130): stopped by Ctrl-C (SIGINT), as shells report it; ``train`` has
  written a checkpoint first.

This module imports nothing, so the commands that need no simulation stay light.
"""

OK = 0
FAILED = 1
INVALID = 2
INTERRUPTED = 130
