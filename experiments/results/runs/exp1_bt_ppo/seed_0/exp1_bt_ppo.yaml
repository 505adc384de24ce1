# Experiment 1 of the MDRL-BT paper, model BT_ppo (Table 1): a fixed Sequence of three
# learning action nodes sharing one PPO navigator brain (section 5.1, Figure 6a without the
# option node). The default tree of `mdrlbt train`.
#
# Why these settings (fire_rescue_1, 32 copies, `mdrlbt train` defaults):
# - one brain for the three nodes: they face the same problem (reach the object the
#   `target` observation points at), so their steps are pooled into one policy;
# - observations: `target` (body-frame offset and distance of the node's object) makes each
#   sub-task a homing problem; `rays` see the walls; `self` gives velocity and heading, which
#   matter on the frictionless floor (the agent drifts after thrusting);
# - reward: +1 on reaching the object; a small cost per step (-0.001) prefers short routes
#   and a wall cost (-0.05) weighs a contact (1 point of score) a little above its share of
#   a task's +1 (33 points), so the policy keeps off the walls;
# - PPO: the tool's navigator defaults (4096-decision buffers of 32 copies, 256-sample
#   batches, entropy bonus 0.01, twice ML-Agents'), with 8 epochs instead of 3 and each
#   decision held 3 control steps (`action_repeat`, as the SAC rows). Trained for 300k steps
#   (the Option_sac row's budget), the defaults reached 41, 79, 46, 42, 26 and 45 on seeds
#   10-15 (greedy, 500 episodes): most seeds settle into rocking back and forth when the
#   object is behind. These settings reached 94, 99, 67, 95, 98 and 99 (measured before
#   the scenes' frictionless contacts were fixed: an agent backing into a corner could be
#   launched out of the arena; since, 97, 99, 99, 93, 94 and 98);
# - learning rate, entropy and clipping decay linearly to 0 over max_steps, so the policy
#   settles by the end of the budget;
# - max_steps is also the run's default budget (`mdrlbt train` trains until it).
mdrlbt: 1
name: exp1-bt-ppo
scenario: fire_rescue_1
brains:
  navigator:                      # one policy for the three sub-tasks: steps are pooled
    algorithm: ppo
    observations: [rays, target, self]
    actions: move4                # forward, backward, turn left, turn right
    rewards: {progress_reward: 0.0}   # as in Table 1: flat agents have no target to progress to
    hyperparameters:
      batch_size: 256
      buffer_size: 4096
      learning_rate: 3.0e-4
      beta: 1.0e-2
      num_epoch: 8
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    time_horizon: 64              # cut and bootstrap every 64 decisions (ML-Agents' default)
    action_repeat: 3              # each decision held 3 control steps (0.3 s), as the SAC rows
    reward_signals: {extrinsic: {gamma: 0.99}}
    max_steps: 1000000
root:
  Sequence:
    children:
      - Learn: {name: save_victim, brain: navigator, goal: reach, target: victim,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
      - Learn: {name: put_out_fire, brain: navigator, goal: reach, target: fire,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
      - Learn: {name: catch_criminal, brain: navigator, goal: reach, target: criminal,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05}
