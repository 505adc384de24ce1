# Experiment 1, a scripted reference for Option_pre (not in the paper's Table 1): the three
# learning action nodes of BT_ppo, visited nearest task first instead of in a fixed order.
# SetNearest writes the nearest object still worth visiting (by path around the walls) into
# {next}; Switch3 runs the Learn node that reaches it; the loop ends when none is left.
#
# The navigator is BT_ppo's trained one, frozen (`mdrlbt experiment` points `init_from` at
# the same seed's BT_ppo run, as for Option_pre), not the scripted MoveTo: then BT_ppo,
# Option_pre and this row differ only in the order of the tasks, so the time each saves
# over BT_ppo on the same placements is the gain of its planner alone, and "Option_pre gains
# at least the nearest-first gain" is a comparison of two planners over one navigator.
# With MoveTo the difference would mix the planner's gain with the gap between scripted and
# learned steering. The navigator's observations and network must match exp1_bt_ppo's.
mdrlbt: 1
name: exp1-bt-nearest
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
root:
  ForceSuccess:
    child:
      Repeat:
        name: visit_nearest
        num_cycles: -1
        child:
          Sequence:
            children:
            - SetNearest: {objects: 'victim, fire, criminal', output_key: '{next}'}
            - Switch3:
                variable: '{next}'
                case_1: victim
                case_2: fire
                case_3: criminal
                children:
                - Learn: {name: save_victim, brain: navigator, goal: reach, 
                      target: victim, success_reward: 1.0, step_penalty: -0.001, 
                      wall_penalty: -0.05}
                - Learn: {name: put_out_fire, brain: navigator, goal: reach, 
                      target: fire, success_reward: 1.0, step_penalty: -0.001, 
                      wall_penalty: -0.05}
                - Learn: {name: catch_criminal, brain: navigator, goal: reach, 
                      target: criminal, success_reward: 1.0, step_penalty: 
                      -0.001, wall_penalty: -0.05}
                - AlwaysFailure: {}
