# Experiment 1 of the MDRL-BT paper, model PPO (Table 1): the flat baseline, one learning
# action node over the whole task (save the victim, put out the fire, catch the criminal in
# any order). Its goal `complete` holds when every task of the episode is done.
# On the way the node earns the task file's shaped reward (`reward: task_completed` per
# task, `item_picked` per item), as a flat agent of the gym env does: the paper's flat
# baselines learned from such rewards, not from the final success alone.
# PPO: ML-Agents' sizes and entropy bonus with no time_horizon, not the tool's navigator
# defaults (4096-step buffers, beta 0.01, time_horizon 64): on this flat task those settled
# at 50.44 after 10^6 steps (seed 0, greedy), these reached 89.72. With 3 epochs and a
# decision every control step the Table 1 run gave 87.24, 64.37 and 61.32 (seeds 0-2); with
# 8 epochs and each decision held 3 control steps, as the BT_ppo navigator now has, seeds
# 10-12 reached 82.34, 90.38 and 99.10 (greedy, 500 episodes).
mdrlbt: 1
name: exp1-ppo
scenario: fire_rescue_1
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
      num_epoch: 8
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    time_horizon: null            # no cut inside the rollout buffer
    action_repeat: 3              # each decision held 3 control steps (0.3 s), as the SAC rows
root:
  Learn: {name: rescue, brain: agent, goal: complete, success_reward: 1.0,
          step_penalty: -0.001, wall_penalty: -0.05}
