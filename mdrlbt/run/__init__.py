"""The run path: from a tree file to episodes running in its scenario, for every caller.

``prepare`` (``run.prepare``) loads and compiles a tree, checks it against its scenario as
``mdrlbt validate`` does, builds the world, one brain per declared brain (fresh and learning,
or acting from a checkpoint) and one tree instance per copy, and returns them with the
``EpisodeLoop`` (``run.episodes``): the one place a control step is taken (tick, answer,
step the world, route the rewards) and episodes end and restart. Training steps it until
its budget is spent; evaluation until a number of episodes is played. ``run.scenario`` is
the scenario as learning nodes see it: the world adapter, the goals, the observers and the
scenario's reward defaults.

Layers: this package sits above ``learning`` and ``sim`` (it joins them) and below
``training`` and ``evaluation`` (which call it).
"""
