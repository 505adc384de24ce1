# Experiment 3 of the MDRL-BT paper, model BT_ppo (one of Table 1's "other" rows: "a simple
# model of BT_ppo is incapable of achieving good performance", section 5.3): the mixed tree
# (trees/exp3_mixed.yaml) with its three SAC learning options replaced by the normal
# composites they learn to reorder, so that the tasks run in the order written: victims 1-3,
# fire1, fire2 (Sequence), and for each fire its first fitting extinguisher, the other one if
# that one is absent (Fallback). Everything else is the mixed model's: the twelve PPO action
# nodes with one shared navigator (the same settings, observations and rewards), the guards
# for absent objects and the MoveTo to the door. So this row and the mixed row differ only in
# the learned order of the tasks. The navigator observes `waypoint` (the grid planner's next
# hop toward the target) as the mixed model's does.
mdrlbt: 1
name: exp3-bt-ppo
scenario: fire_rescue_3
brains:
  navigator:                      # shared by all twelve learning action nodes, as in mixed
    algorithm: ppo
    observations: [rays, waypoint, target, self]
    actions: move4
    rewards: {progress_reward: 0.0}   # as in Table 1: flat agents have no target to progress to
    hyperparameters:
      batch_size: 1024
      buffer_size: 16384
      learning_rate: 3.0e-4
      beta: 5.0e-3                # the mixed model's settings, pinned as there
      num_epoch: 3
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    time_horizon: null            # no cut inside the rollout buffer, as in mixed
    reward_signals: {extrinsic: {gamma: 0.99}}
root:
  Sequence:
    name: mission
    children:
      - Sequence:
          name: stage0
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
                  - Fallback:
                      name: fire1_tools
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
                  - Fallback:
                      name: fire2_tools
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
