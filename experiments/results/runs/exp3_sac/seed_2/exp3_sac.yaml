# Experiment 3 of the MDRL-BT paper, model "other" (Table 1): the flat discrete-SAC baseline on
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
name: exp3-sac
scenario: fire_rescue_3
brains:
  agent:
    algorithm: sac
    observations: [rays, self, tasks, targets, waypoints]
    actions: move4
    hyperparameters:
      batch_size: 256
      buffer_size: 200000
      buffer_init_steps: 4000
      learning_rate: 1.0e-3
      init_entcoef: 0.01
      n_step_return: 5
      steps_per_update: 12        # decisions per gradient step
    network_settings: {hidden_units: 256, num_layers: 2, normalize: true}
    reward_signals: {extrinsic: {gamma: 0.995}}
    action_repeat: 3
root:
  Learn: {name: mission, brain: agent, goal: complete, success_reward: 1.0,
          step_penalty: -0.0005, wall_penalty: -0.05, violation_penalty: -0.1}
