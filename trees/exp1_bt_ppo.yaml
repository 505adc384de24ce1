# Experiment 1 of the MDRL-BT paper, model BT_ppo (Table 1): a fixed Sequence of three
# learning action nodes sharing one PPO navigator brain (section 5.1, Figure 6a without the
# option node). The default tree of `mdrlbt train`.
mdrlbt: 1
name: exp1-bt-ppo
scenario: fire_rescue_1
brains:
  navigator:                      # one policy for the three sub-tasks: steps are pooled
    algorithm: ppo
    observations: [rays, target, self]
    actions: move4                # forward, backward, turn left, turn right
    hyperparameters:
      batch_size: 512
      buffer_size: 8192
      learning_rate: 3.0e-4
      beta: 5.0e-3
      num_epoch: 3
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    reward_signals: {extrinsic: {gamma: 0.99}}
    max_steps: 10000000
root:
  Sequence:
    children:
      - Learn: {name: save_victim, brain: navigator, goal: reach, target: victim,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
      - Learn: {name: put_out_fire, brain: navigator, goal: reach, target: fire,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
      - Learn: {name: catch_criminal, brain: navigator, goal: reach, target: criminal,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
