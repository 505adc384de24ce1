# Experiment 1 of the MDRL-BT paper, model Option_ppo (Table 1, Figure 6a): the core option, a
# learning sequence trained with PPO, orders three learning action nodes that share one PPO
# navigator brain (the action nodes are the same as in Option_sac). Its reward per child is
# equation (11): time_reward per second the child ran plus the child's learned reward.
mdrlbt: 1
name: exp1-option-ppo
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [rays, target, self]
    actions: move4
    rewards: {progress_reward: 0.0}   # as in Table 1: flat agents have no target to progress to
    hyperparameters:
      batch_size: 256
      buffer_size: 4096
      beta: 1.0e-2
      learning_rate: 3.0e-4
      num_epoch: 8
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    time_horizon: 64              # cut and bootstrap every 64 decisions (ML-Agents' default)
    action_repeat: 3              # each decision held 3 control steps (0.3 s), as the SAC rows
  planner:                        # the core option: one decision per child, few per episode
    algorithm: ppo
    observations: [tasks, targets, self]
    hyperparameters:
      batch_size: 32
      buffer_size: 128            # decisions: an update every ~4 per copy (32 copies)
      learning_rate: 3.0e-4
      num_epoch: 3
    network_settings: {hidden_units: 64, num_layers: 2}
    reward_signals: {extrinsic: {gamma: 0.99}}
    max_steps: 500000             # its schedules count its own decisions, far fewer than steps
root:
  LearningSequence:
    name: core_option
    brain: planner
    time_reward: -0.05
    children:
      - Learn: {name: save_victim, brain: navigator, goal: reach, target: victim,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
      - Learn: {name: put_out_fire, brain: navigator, goal: reach, target: fire,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
      - Learn: {name: catch_criminal, brain: navigator, goal: reach, target: criminal,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
