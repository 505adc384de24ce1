"""Tiny trained runs of every brain kind, and observations recorded from their evaluation.

Three trees on fire_rescue_1, trained a few hundred steps each (enough for the observation
normalizers and the networks to move away from their start):

- ``discrete``: a PPO navigator (move4) under a discrete-SAC planner (an option brain,
  with masks);
- ``sac``: a discrete-SAC navigator under a PPO planner;
- ``continuous``: a SAC and a PPO navigator with continuous actions (thrust_turn).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mdrlbt.evaluation import load_run
from mdrlbt.training import train

NET = "network_settings: {hidden_units: 32, num_layers: 2, normalize: true}"
TREES = {
    "discrete": f"""\
mdrlbt: 1
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [rays, target, self]
    actions: move4
    hyperparameters: {{batch_size: 32, buffer_size: 128, num_epoch: 1}}
    {NET}
  planner:
    algorithm: sac
    observations: [tasks, targets]
    hyperparameters: {{batch_size: 8, buffer_size: 500, buffer_init_steps: 4}}
    {NET}
root:
  LearningSequence:
    brain: planner
    children:
      - Learn: {{name: save_victim, brain: navigator, goal: reach, target: victim, max_steps: 60}}
      - Learn: {{name: put_out_fire, brain: navigator, goal: reach, target: fire, max_steps: 60}}
      - Learn: {{name: catch_criminal, brain: navigator, goal: reach, target: criminal,
                max_steps: 60}}
""",
    "sac": f"""\
mdrlbt: 1
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: sac
    observations: [target, self]
    actions: move4
    hyperparameters: {{batch_size: 32, buffer_size: 2000, buffer_init_steps: 64}}
    {NET}
  planner:
    algorithm: ppo
    observations: [tasks]
    hyperparameters: {{batch_size: 4, buffer_size: 8, num_epoch: 1}}
    {NET}
root:
  LearningFallback:
    brain: planner
    children:
      - Learn: {{brain: navigator, goal: reach, target: victim, max_steps: 40}}
      - Learn: {{brain: navigator, goal: reach, target: fire, max_steps: 40}}
""",
    "continuous": f"""\
mdrlbt: 1
scenario: fire_rescue_1
brains:
  squashed:
    algorithm: sac
    observations: [target, self]
    actions: thrust_turn
    hyperparameters: {{batch_size: 32, buffer_size: 2000, buffer_init_steps: 64}}
    {NET}
  gaussian:
    algorithm: ppo
    observations: [rays, target]
    actions: thrust_turn
    hyperparameters: {{batch_size: 32, buffer_size: 128, num_epoch: 1}}
    {NET}
root:
  Sequence:
    children:
      - Learn: {{brain: squashed, goal: reach, target: victim, max_steps: 50}}
      - Learn: {{brain: gaussian, goal: reach, target: fire, max_steps: 50}}
""",
}
STEPS = 600
RECORDED = 10_000


@dataclass
class Recorder:
    """Stands in for a learner and keeps every batch of observations (and masks) it is
    asked about."""

    learner: object
    obs: list[np.ndarray]
    masks: list[np.ndarray | None]

    def act(self, obs, mask=None, deterministic=False, noise=None):  # noqa: ANN001, ANN201
        self.obs.append(np.array(obs))
        self.masks.append(None if mask is None else np.array(mask))
        return self.learner.act(obs, mask, deterministic, noise)


def train_runs(root: Path) -> dict[str, Path]:
    runs = {}
    for name, text in TREES.items():
        tree = root / f"{name}.yaml"
        tree.write_text(text, encoding="utf-8")
        runs[name] = root / "runs" / name
        train(tree, STEPS, runs[name], seed=3, n_envs=4, log_every=STEPS)
    return runs


def recorded_observations(
    run_dir: Path, rows: int = RECORDED, seed: int = 7
) -> tuple[dict[str, tuple[np.ndarray, np.ndarray | None]], dict[str, object]]:
    """``rows`` observations per brain (and masks of option brains), recorded while the run
    plays greedy episodes; brains that decide rarely (planners) are topped up with recorded
    rows under small noise and every mask that allows a child. Also the run's brains, as
    the checkpoint restored them."""
    prepared = load_run(run_dir).prepare(32, seed)
    recorders = {}
    for name, brain in prepared.brains.items():
        recorders[name] = Recorder(brain.learner, [], [])
        brain.learner = recorders[name]
    loop = prepared.loop
    episodes = 32
    while True:
        loop.run(episodes)
        counts = [sum(len(o) for o in r.obs) for r in recorders.values()]
        if min(counts) >= 64 or episodes > 256:
            break
        episodes *= 2
    rng = np.random.default_rng(seed)
    found = {}
    for name, recorder in recorders.items():
        brain = prepared.brains[name]
        brain.learner = recorder.learner
        obs = np.concatenate(recorder.obs)
        masks = None
        if recorder.masks[0] is not None:
            masks = np.concatenate(recorder.masks)
        if len(obs) < rows:
            pick = rng.integers(0, len(obs), rows - len(obs))
            extra = obs[pick] + rng.normal(0.0, 0.05, (len(pick), obs.shape[1])).astype(np.float32)
            obs = np.concatenate([obs, extra])
            if masks is not None:
                choices = masks.shape[1]
                every = (np.arange(1, 2**choices)[:, None] >> np.arange(choices)) & 1
                masks = np.concatenate([masks, every[rng.integers(0, len(every), len(pick))] > 0])
        found[name] = (obs[:rows].astype(np.float32), None if masks is None else masks[:rows])
    return found, prepared.brains
