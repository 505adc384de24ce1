# Experiment 1 of the MDRL-BT paper, model SAC (Table 1): the flat off-policy baseline, one
# learning action node over the whole task (save the victim, put out the fire, catch the
# criminal in any order) trained with discrete SAC. Its goal `complete` holds when every task
# of the episode is done.
mdrlbt: 1
name: exp1-sac
scenario: fire_rescue_1
brains:
  agent:
    algorithm: sac                # discrete SAC over move4
    observations: [rays, self, tasks, targets]
    actions: move4
    hyperparameters:
      batch_size: 128
      buffer_size: 100000
      buffer_init_steps: 2000
      steps_per_update: 8         # one gradient step per 8 control steps (16 copies)
      learning_rate: 3.0e-4
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    reward_signals: {extrinsic: {gamma: 0.99}}
    max_steps: 10000000
root:
  Learn: {name: rescue, brain: agent, goal: complete, success_reward: 1.0,
          step_penalty: -0.001, wall_penalty: -0.05}
