# The MDRL-BT paper's 2D experiment (section 5.2, "2D", Figure 8f), model BT_ppo with
# curiosity: coins_bt_ppo plus an intrinsic curiosity reward (the ICM of Pathak et al. 2017;
# the paper cites Burda et al. 2018). A Sequence of four learning action nodes sharing one
# PPO brain collects the coins in the corners of coins_2d (sparse reward: 1 per coin).
mdrlbt: 1
name: coins-bt-ppo-curiosity
scenario: coins_2d
brains:
  collector:
    algorithm: ppo
    observations: [rays, target, self]
    actions: move4
    rewards: {progress_reward: 0.0}   # as in Table 1: flat agents have no target to progress to
    hyperparameters:
      batch_size: 256
      buffer_size: 4096
      learning_rate: 3.0e-4
      beta: 5.0e-3                # pinned: the settings this tree was tuned with
      num_epoch: 3
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    time_horizon: null            # pinned: no cut inside the rollout buffer, as tuned
    reward_signals:
      extrinsic: {gamma: 0.99}
      curiosity: {strength: 0.02, gamma: 0.99, encoding_size: 64}
root:
  Sequence:
    children:
      - Learn: {name: collect_ne, brain: collector, goal: reach, target: coin_ne}
      - Learn: {name: collect_nw, brain: collector, goal: reach, target: coin_nw}
      - Learn: {name: collect_sw, brain: collector, goal: reach, target: coin_sw}
      - Learn: {name: collect_se, brain: collector, goal: reach, target: coin_se}
