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
    rewards: {progress_reward: 0.0}   # as in Table 1: flat agents have no target to progress to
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
  Sequence:
    children:
      - Learn: {name: save_victim, brain: navigator, goal: reach, target: victim,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
      - Learn: {name: put_out_fire, brain: navigator, goal: reach, target: fire,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
      - Learn: {name: catch_criminal, brain: navigator, goal: reach, target: criminal,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
