"""Defaults for what a tree's brain leaves out, by the brain's role and the run's copies.

The settings classes (``mdrlbt.rl.config``) carry ML-Agents' names and defaults. Those were
made for Unity scenes; in this tool's scenes a brain that names only ``algorithm``,
``observations`` and ``actions`` did not learn with them (discrete SAC stayed near a score of 0
on fire_rescue_1, a PPO brain on fire_rescue_2 depended on luck of the seed). A brain of a tree
file therefore gets these defaults for every key it does not set; a key it sets always wins.
The values were chosen by measurement on the four scenes (the README's "Defaults" table gives
the runs):

- every brain normalizes its observations (the ray, target and self groups have very
  different scales);
- PPO action brains collect ``PPO_STEPS_PER_COPY`` steps of every copy per update, in 16
  minibatches (4096 and 256 at the 32 copies of ``mdrlbt train``), with twice ML-Agents'
  entropy bonus (``PPO_BETA``): fewer, larger updates left one fire_rescue_1 seed of three
  learning too slowly, and more updates at the old bonus let one fire_rescue_2 seed settle
  on a policy that completes half the tasks; and they cut a copy's trajectory every
  ``PPO_TIME_HORIZON`` decisions (ML-Agents' ``time_horizon`` default), bootstrapping from
  the value there, which took fire_rescue_2 from about 80 to 95 by 450k steps;
- SAC action brains hold each decision ``SAC_ACTION_REPEAT`` control steps and learn from
  ``SAC_N_STEP``-step returns, one gradient step per ``SAC_STEPS_PER_UPDATE`` decisions, with
  a lower start temperature and ML-Agents' discrete target entropy: at 0.1 s decisions on a
  frictionless floor one-step Q-targets hardly separate the four actions;
- option brains (learning composite nodes) see a few decisions per episode, so their
  buffers and update cadence are counted in decisions: PPO planners update every
  ``PLANNER_DECISIONS_PER_COPY`` decisions of every copy, SAC planners take
  ``1 / PLANNER_SAC_STEPS_PER_UPDATE`` gradient steps per decision;
- a ``Learn`` node with a target (``reach``, ``hold``, ``task``) that sets no
  ``progress_reward`` (and whose brain and task file set none) earns
  ``PROGRESS_PER_HALF_EXTENT`` over the half-width of the scene's placement area per metre
  it moves toward its target (0.1 on the 15 m fire_rescue arenas), and loses as much moving
  away. Without it the only positive reward is the goal's, which a random walk finds in
  a few percent of its episodes: a fire_rescue_2 tree whose first node fetches the
  extinguisher then learned nothing for 600k steps on one seed of three. The sum over an
  option telescopes to the distance it closed, so what the node is best at stays the
  same: getting to its target. The option nodes above it do not count it (their
  reward would grow with the length of the routes they choose).
"""

from __future__ import annotations

from typing import Any

from mdrlbt.learning.brain_specs import BrainKind
from mdrlbt.rl.config import BrainSettings

PPO_STEPS_PER_COPY = 128
PPO_BETA = 1.0e-2
PPO_TIME_HORIZON = 64
PPO_MINIBATCHES = 16
SAC_ACTION_REPEAT = 3
SAC_N_STEP = 5
SAC_STEPS_PER_UPDATE = 6.0
PLANNER_DECISIONS_PER_COPY = 4
PLANNER_MINIBATCHES = 4
PLANNER_SAC_STEPS_PER_UPDATE = 0.25
PROGRESS_PER_HALF_EXTENT = 0.75

SAC_ACTION_HYPERPARAMETERS: dict[str, Any] = {
    "learning_rate": 1.0e-3,
    "init_entcoef": 0.01,
    "n_step_return": SAC_N_STEP,
    "steps_per_update": SAC_STEPS_PER_UPDATE,
    "buffer_init_steps": 1000,
}
SAC_OPTION_HYPERPARAMETERS: dict[str, Any] = {
    "batch_size": 64,
    "buffer_size": 20000,
    "buffer_init_steps": 64,
    "init_entcoef": 0.1,
    "steps_per_update": PLANNER_SAC_STEPS_PER_UPDATE,
}


def _hyperparameters(settings: BrainSettings, kind: BrainKind, n_envs: int) -> dict[str, Any]:
    if settings.algorithm == "sac":
        return dict(
            SAC_ACTION_HYPERPARAMETERS if kind is BrainKind.ACTION else SAC_OPTION_HYPERPARAMETERS
        )
    action = kind is BrainKind.ACTION
    per_copy = PPO_STEPS_PER_COPY if action else PLANNER_DECISIONS_PER_COPY
    given = settings.hyperparameters.get("buffer_size")
    buffer_size = given if isinstance(given, int) and given > 0 else per_copy * n_envs
    minibatches = PPO_MINIBATCHES if action else PLANNER_MINIBATCHES
    sizes = {"buffer_size": buffer_size, "batch_size": max(buffer_size // minibatches, 1)}
    return {**sizes, "beta": PPO_BETA} if action else sizes


def with_defaults(settings: BrainSettings, kind: BrainKind, n_envs: int) -> BrainSettings:
    """``settings`` with this module's defaults filled in wherever the tree left a key out."""
    hyperparameters = {**_hyperparameters(settings, kind, n_envs), **settings.hyperparameters}
    update: dict[str, Any] = {"hyperparameters": hyperparameters}
    if "normalize" not in settings.network_settings.model_fields_set:
        update["network_settings"] = settings.network_settings.model_copy(
            update={"normalize": True}
        )
    chosen = settings.model_fields_set
    if settings.algorithm == "sac" and kind is BrainKind.ACTION and "action_repeat" not in chosen:
        update["action_repeat"] = SAC_ACTION_REPEAT
    if settings.algorithm == "ppo" and kind is BrainKind.ACTION and "time_horizon" not in chosen:
        update["time_horizon"] = PPO_TIME_HORIZON
    return settings.model_copy(update=update)
