# Experiment 2 of the MDRL-BT paper, model PPO (Table 1): the flat baseline on fire_rescue_2,
# one learning action node over the whole task: fetch the extinguisher, then save the victim,
# put out the fire and catch the criminal in the scenario's stage order. Goal `complete`.
# On the way the node earns the task file's shaped reward (`reward: task_completed` per
# task, `item_picked` per item), as a flat agent of the gym env does: the paper's flat
# baselines learned from such rewards, not from the final success alone.
# PPO: ML-Agents' sizes and entropy bonus with no time_horizon, not the tool's navigator
# defaults (4096-step buffers, beta 0.01, time_horizon 64): on experiment 1's flat task
# those settled at 50.44 after 10^6 steps (seed 0, greedy), these reached 89.72.
mdrlbt: 1
name: exp2-ppo
scenario: fire_rescue_2
brains:
  agent:
    algorithm: ppo
    observations: [rays, self, tasks, targets]
    actions: move4
    hyperparameters:
      batch_size: 512
      buffer_size: 8192
      learning_rate: 3.0e-4
      beta: 5.0e-3
      num_epoch: 3
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    time_horizon: null            # no cut inside the rollout buffer
root:
  Learn: {name: rescue, brain: agent, goal: complete, success_reward: 1.0,
          step_penalty: -0.001, wall_penalty: -0.05, violation_penalty: -0.1}
