# Experiment 2 of the MDRL-BT paper, model BT_ppo (Table 1, Figure 6b): a Sequence of learning
# action nodes sharing one PPO navigator: get the extinguisher, save the victim, put out the
# fire, catch the criminal. Getting the extinguisher is a Learn node with the goal `hold`: it
# succeeds (with its success reward) once the item is held, and fails if it is absent.
mdrlbt: 1
name: exp2-bt-ppo
scenario: fire_rescue_2
brains:
  navigator:
    algorithm: ppo
    observations: [rays, target, self]
    actions: move4
    rewards: {progress_reward: 0.0}   # as in Table 1: flat agents have no target to progress to
    hyperparameters:
      batch_size: 256
      buffer_size: 4096
      learning_rate: 3.0e-4
      beta: 1.0e-2
      num_epoch: 3
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    time_horizon: 64              # cut and bootstrap every 64 decisions (ML-Agents' default)
    reward_signals: {extrinsic: {gamma: 0.99}}
root:
  Sequence:
    children:
      - Learn: {name: fetch, brain: navigator, goal: hold, target: extinguisher, max_steps: 300,
                step_penalty: -0.001, wall_penalty: -0.05, violation_penalty: -0.1}
      - Learn: {name: save_victim, brain: navigator, goal: reach, target: victim,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05,
                violation_penalty: -0.1}
      - Learn: {name: put_out_fire, brain: navigator, goal: reach, target: fire,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05,
                violation_penalty: -0.1}
      - Learn: {name: catch_criminal, brain: navigator, goal: reach, target: criminal,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05,
                violation_penalty: -0.1}
