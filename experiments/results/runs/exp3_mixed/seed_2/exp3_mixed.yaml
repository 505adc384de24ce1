# Experiment 3 of the MDRL-BT paper, model "mixed" (Table 1, Figure 7): twelve PPO learning
# action nodes sharing one navigator brain, three SAC learning option nodes with different
# configurations, and normal nodes for absent objects, extinguisher compatibility and the
# door at the end.
#
#   PPO action nodes (12): save_victim1..3; for each fire, per fitting extinguisher, fetch it
#     (goal `hold`) and put the fire out (4 + 4); catch_criminal.
#   SAC options (3): `stage0` orders the victims and fires (step mode, 5 children);
#     `fire1_tools` / `fire2_tools` choose which fitting extinguisher to use (fire1: an
#     order chosen at the start, small network; fire2: step by step, larger network).
#   Normal nodes: ForceSuccess over each victim (an absent victim is skipped, not a failure
#     of the stage), a TaskRequired guard per fire (no fire, or no fitting extinguisher
#     present), and MoveTo the door at the end.
#
# Fetching is a Learn node with the goal `hold`: it succeeds once the extinguisher is held
# (at once if it is held already) and fails if it is absent.
#
# The navigator observes `waypoint` besides `target`: the straight-line offset of a target
# behind an interior wall points into the wall; the waypoint is where the grid path planner
# (MoveTo's) would head next, and how far the way around is.
mdrlbt: 1
name: exp3-mixed
scenario: fire_rescue_3
brains:
  navigator:                      # shared by all twelve learning action nodes
    algorithm: ppo
    observations: [rays, waypoint, target, self]
    actions: move4
    rewards: {progress_reward: 0.0}   # as in Table 1: flat agents have no target to progress to
    hyperparameters:
      batch_size: 1024
      buffer_size: 16384
      learning_rate: 3.0e-4
      beta: 5.0e-3                # pinned: the settings this tree was tuned with
      num_epoch: 3
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    time_horizon: null            # pinned: no cut inside the rollout buffer, as tuned
    reward_signals: {extrinsic: {gamma: 0.99}}
  stage_planner:                  # option 1: which victim or fire next
    algorithm: sac
    observations: [tasks, targets, self]
    hyperparameters:
      batch_size: 64
      buffer_size: 20000
      buffer_init_steps: 64       # counted in decisions: a few per episode
      steps_per_update: 0.25      # four gradient steps per decision
      init_entcoef: 0.1
      learning_rate: 3.0e-4
    network_settings: {hidden_units: 128, num_layers: 2}
    reward_signals: {extrinsic: {gamma: 0.99}}
  fire1_planner:                  # option 2: extinguisher1 or extinguisher3 for fire1
    algorithm: sac
    observations: [targets, self]
    hyperparameters:
      batch_size: 32
      buffer_size: 20000
      buffer_init_steps: 64
      steps_per_update: 0.25
      init_entcoef: 0.1
      learning_rate: 1.0e-3
    network_settings: {hidden_units: 32, num_layers: 1}
    reward_signals: {extrinsic: {gamma: 0.95}}
  fire2_planner:                  # option 3: extinguisher2 or extinguisher3 for fire2
    algorithm: sac
    observations: [targets, self]
    hyperparameters:
      batch_size: 64
      buffer_size: 20000
      buffer_init_steps: 64
      steps_per_update: 0.25
      init_entcoef: 0.1
      learning_rate: 3.0e-4
    network_settings: {hidden_units: 64, num_layers: 2}
    reward_signals: {extrinsic: {gamma: 0.99}}
root:
  Sequence:
    name: mission
    children:
      - LearningSequence:
          name: stage0
          brain: stage_planner
          time_reward: -0.05
          children:
            - ForceSuccess:
                child:
                  Learn: {name: save_victim1, brain: navigator, goal: reach, target: victim1,
                          failure_reward: 0.0, step_penalty: -0.0005, wall_penalty: -0.05,
                          violation_penalty: -0.1}
            - ForceSuccess:
                child:
                  Learn: {name: save_victim2, brain: navigator, goal: reach, target: victim2,
                          failure_reward: 0.0, step_penalty: -0.0005, wall_penalty: -0.05,
                          violation_penalty: -0.1}
            - ForceSuccess:
                child:
                  Learn: {name: save_victim3, brain: navigator, goal: reach, target: victim3,
                          failure_reward: 0.0, step_penalty: -0.0005, wall_penalty: -0.05,
                          violation_penalty: -0.1}
            - Fallback:
                name: fire1
                children:
                  - Inverter:
                      child:
                        TaskRequired: {task: put_out_fire1}
                  - LearningFallback:
                      name: fire1_tools
                      brain: fire1_planner
                      mode: order
                      time_reward: -0.05
                      children:
                        - Sequence:
                            children:
                              - Learn: {name: fetch_1_for_fire1, brain: navigator,
                                        goal: hold, target: extinguisher1, max_steps: 400,
                                        step_penalty: -0.0005, wall_penalty: -0.05,
                                        violation_penalty: -0.1}
                              - Learn: {name: put_out_fire1_with_1, brain: navigator,
                                        goal: reach, target: fire1, step_penalty: -0.0005,
                                        wall_penalty: -0.05, violation_penalty: -0.1}
                        - Sequence:
                            children:
                              - Learn: {name: fetch_3_for_fire1, brain: navigator,
                                        goal: hold, target: extinguisher3, max_steps: 400,
                                        step_penalty: -0.0005, wall_penalty: -0.05,
                                        violation_penalty: -0.1}
                              - Learn: {name: put_out_fire1_with_3, brain: navigator,
                                        goal: reach, target: fire1, step_penalty: -0.0005,
                                        wall_penalty: -0.05, violation_penalty: -0.1}
            - Fallback:
                name: fire2
                children:
                  - Inverter:
                      child:
                        TaskRequired: {task: put_out_fire2}
                  - LearningFallback:
                      name: fire2_tools
                      brain: fire2_planner
                      time_reward: -0.02
                      children:
                        - Sequence:
                            children:
                              - Learn: {name: fetch_2_for_fire2, brain: navigator,
                                        goal: hold, target: extinguisher2, max_steps: 400,
                                        step_penalty: -0.0005, wall_penalty: -0.05,
                                        violation_penalty: -0.1}
                              - Learn: {name: put_out_fire2_with_2, brain: navigator,
                                        goal: reach, target: fire2, step_penalty: -0.0005,
                                        wall_penalty: -0.05, violation_penalty: -0.1}
                        - Sequence:
                            children:
                              - Learn: {name: fetch_3_for_fire2, brain: navigator,
                                        goal: hold, target: extinguisher3, max_steps: 400,
                                        step_penalty: -0.0005, wall_penalty: -0.05,
                                        violation_penalty: -0.1}
                              - Learn: {name: put_out_fire2_with_3, brain: navigator,
                                        goal: reach, target: fire2, step_penalty: -0.0005,
                                        wall_penalty: -0.05, violation_penalty: -0.1}
      - Learn: {name: catch_criminal, brain: navigator, goal: reach, target: criminal,
                step_penalty: -0.0005, wall_penalty: -0.05, violation_penalty: -0.1}
      - MoveTo: {object: door}
