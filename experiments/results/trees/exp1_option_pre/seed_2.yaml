# Experiment 1 of the MDRL-BT paper, model Option_pre (Table 1): Option_sac whose action nodes
# start from the trained navigator of the BT_ppo run and stay frozen, so only the core option
# (discrete SAC) learns. `init_from` is relative to this file: the BT_ppo run of
# `mdrlbt experiment experiments/table1.yaml` (which points it at its own run when --out
# differs). The navigator's observations and network must match exp1_bt_ppo's.
mdrlbt: 1
name: exp1-option-pre
scenario: fire_rescue_1
brains:
  navigator:
    algorithm: ppo
    observations: [rays, target, self]
    actions: move4
    rewards: {progress_reward: 0.0}   # as in Table 1: flat agents have no target to progress to
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    action_repeat: 3              # each decision held 3 control steps (0.3 s), as BT_ppo trained
    init_from: /work/main/experiments/results/runs/exp1_bt_ppo/seed_2
    frozen: true                  # pre-trained: acts, never updates
  planner:                        # the core option: sees the task state and every object
    algorithm: sac
    observations: [tasks, targets, self]
    hyperparameters:
      batch_size: 64
      buffer_size: 20000
      buffer_init_steps: 64       # counted in decisions: a few per episode
      steps_per_update: 0.25      # four gradient steps per decision
      init_entcoef: 0.1
      learning_rate: 3.0e-4
    network_settings: {hidden_units: 64, num_layers: 2}
    reward_signals: {extrinsic: {gamma: 0.99}}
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
    - Learn: {name: catch_criminal, brain: navigator, goal: reach, target: 
          criminal, success_reward: 1.0, step_penalty: -0.001, wall_penalty: 
          -0.05}
