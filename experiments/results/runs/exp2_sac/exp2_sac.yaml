# Experiment 2 of the MDRL-BT paper, model SAC (Table 1): the flat discrete-SAC baseline on
# fire_rescue_2, one learning action node over the whole task. Goal `complete`.
mdrlbt: 1
name: exp2-sac
scenario: fire_rescue_2
brains:
  agent:
    algorithm: sac
    observations: [rays, self, tasks, targets]
    actions: move4
    hyperparameters:
      batch_size: 128
      buffer_size: 100000
      buffer_init_steps: 2000
      steps_per_update: 8
      learning_rate: 3.0e-4
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    reward_signals: {extrinsic: {gamma: 0.99}}
    max_steps: 30000000
root:
  Learn: {name: rescue, brain: agent, goal: complete, success_reward: 1.0,
          step_penalty: -0.001, wall_penalty: -0.05, violation_penalty: -0.1}
