"""Evaluation: a tree or a trained run measured over an exact number of episodes, and what
is made of it.

- ``evaluate``: the run (``prepare``: a tree file of normal nodes as written, or a training
  run directory whose brains act from a checkpoint, ``trained.load_run``) played for exactly
  the episodes asked for by the run path's ``EpisodeLoop.run``, summed up as an
  ``EvalSummary`` (mean, std, min, max and 95 % intervals of score and time);
- ``report``: the summary as a rich table and as JSON, and the distributions of score and
  time as a PNG (the paper's Figure 9);
- ``episode_gif``: one episode drawn from above as an animated GIF (``mdrlbt render``).

Layers: above ``run`` (which it calls) and ``training`` (whose run directories it reads);
the experiment tables and the commands call it.
"""

from mdrlbt.evaluation.evaluate import DEFAULT_ENVS, EvalSummary, copies_for, evaluate, prepare
from mdrlbt.evaluation.trained import TrainedRun, load_run

__all__ = [
    "DEFAULT_ENVS",
    "EvalSummary",
    "TrainedRun",
    "copies_for",
    "evaluate",
    "load_run",
    "prepare",
]
