# Experiment 2 of the MDRL-BT paper, model SAC (Table 1): the flat discrete-SAC baseline on
# fire_rescue_2, one learning action node over the whole task. Goal `complete`.
# On the way the node earns the task file's shaped reward (`reward: task_completed` per
# task, `item_picked` per item), as a flat agent of the gym env does: the paper's flat
# baselines learned from such rewards, not from the final success alone.
mdrlbt: 1
name: exp2-sac
scenario: fire_rescue_2
brains:
  agent:
    algorithm: sac
    observations: [rays, self, tasks, targets]
    actions: move4
    hyperparameters:              # measured on fire_rescue_1: see the README's SAC runs
      batch_size: 128
      buffer_size: 100000
      buffer_init_steps: 1000
      learning_rate: 1.0e-3
      init_entcoef: 0.01
      n_step_return: 5            # carries the sparse success reward back 5 decisions a step
      steps_per_update: 12        # decisions per gradient step
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    reward_signals: {extrinsic: {gamma: 0.99}}
    action_repeat: 3               # each decision held 3 control steps (0.3 s)
root:
  Learn: {name: rescue, brain: agent, goal: complete, success_reward: 1.0,
          step_penalty: -0.001, wall_penalty: -0.05, violation_penalty: -0.1}
