"""The ``mdrlbt`` command line, the top of the layers: it parses options, calls the layers
below and prints what they return. It owns every command (one module per command or group:
``tree_commands`` for validate/show/convert/schema, ``tick``, ``eval_render``, ``train``,
``plot``, ``experiment``), the typer app and console script (``program``), how a command
stops on bad input (``messages``: diagnostics and one-line refusals, exit codes from
``mdrlbt.exit_codes``), its output files (``output_files``) and option ranges (``limits``).

Importing it loads typer and nothing heavy: torch and mujoco load inside the commands that
need them, so validate, show, convert, schema and tick never load them.
"""

from mdrlbt.cli.program import SCENARIO_HELP, app, main

__all__ = ["SCENARIO_HELP", "app", "main"]
