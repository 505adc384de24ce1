# Experiment 3 of the MDRL-BT paper, model "other" (Table 1): the flat PPO baseline on
# fire_rescue_3, one learning action node over the whole task (victims and fires, then the
# criminal, then the door; absent objects, extinguisher compatibility and rule penalties
# included). Goal `complete`. The paper reports no score: it never scored positive.
# On the way the node earns the task file's shaped reward (`reward: task_completed` per
# task, `item_picked` per item), as a flat agent of the gym env does: the paper's flat
# baselines learned from such rewards, not from the final success alone.
#
# Observations: as the mixed model's navigator sees the path planner's `waypoint` toward the
# target its tree chose, this agent sees `waypoints`, the same toward every object (beside
# `targets`, their straight-line offsets): the same path information around the walls, with
# the choice of object left to the agent, as the flat model leaves it. Not a waypoint toward
# "the nearest required object": that would hand the flat agent a planner's choice (and a
# wrong one under the stage order and extinguisher rules).
mdrlbt: 1
name: exp3-ppo
scenario: fire_rescue_3
brains:
  agent:
    algorithm: ppo
    observations: [rays, self, tasks, targets, waypoints]
    actions: move4
    hyperparameters:
      batch_size: 1024
      buffer_size: 16384
      learning_rate: 3.0e-4
      beta: 5.0e-3                # pinned: the settings this tree was tuned with
      num_epoch: 3
    network_settings: {hidden_units: 256, num_layers: 2, normalize: true}
    time_horizon: null            # pinned: no cut inside the rollout buffer, as tuned
    reward_signals: {extrinsic: {gamma: 0.995}}
root:
  Learn: {name: mission, brain: agent, goal: complete, success_reward: 1.0,
          step_penalty: -0.0005, wall_penalty: -0.05, violation_penalty: -0.1}
