# Experiment 1 of the MDRL-BT paper, model BT_sac (Table 1): a fixed Sequence of three
# learning action nodes sharing one discrete-SAC navigator brain (section 5.1, Figure 6a
# without the option node; the SAC twin of exp1_bt_ppo).
mdrlbt: 1
name: exp1-bt-sac
scenario: fire_rescue_1
brains:
  navigator:                      # one policy for the three sub-tasks: steps are pooled
    algorithm: sac
    observations: [rays, target, self]
    actions: move4
    hyperparameters:
      batch_size: 128
      buffer_size: 100000
      buffer_init_steps: 2000
      steps_per_update: 8
      learning_rate: 3.0e-4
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
