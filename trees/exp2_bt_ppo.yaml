# Experiment 2 of the MDRL-BT paper, model BT_ppo (Table 1, Figure 6b): a Sequence of learning
# action nodes sharing one PPO navigator: get the extinguisher, save the victim, put out the
# fire, catch the criminal.
#
# Getting the extinguisher: a Learn node has no "hold an item" goal, so the Fetch subtree
# aims the `target` observation at the item and lets the navigator drive a goal-less Learn
# node until the reactive Holding guard sees the item held (it then halts the node: a
# truncated option, no success reward).
mdrlbt: 1
name: exp2-bt-ppo
scenario: fire_rescue_2
brains:
  navigator:
    algorithm: ppo
    observations: [rays, target, self]
    actions: move4
    hyperparameters:
      batch_size: 512
      buffer_size: 8192
      learning_rate: 3.0e-4
      beta: 5.0e-3
      num_epoch: 3
    network_settings: {hidden_units: 128, num_layers: 2, normalize: true}
    reward_signals: {extrinsic: {gamma: 0.99}}
    max_steps: 30000000
root:
  Sequence:
    children:
      - SubTree: {ID: Fetch, item: extinguisher}
      - Learn: {name: save_victim, brain: navigator, goal: reach, target: victim,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05,
                violation_penalty: -0.1}
      - Learn: {name: put_out_fire, brain: navigator, goal: reach, target: fire,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05,
                violation_penalty: -0.1}
      - Learn: {name: catch_criminal, brain: navigator, goal: reach, target: criminal,
                success_reward: 1.0, step_penalty: -0.001, wall_penalty: -0.05,
                violation_penalty: -0.1}
subtrees:
  Fetch:                          # pick up {item} unless it is held already
    Fallback:
      children:
        - Holding: {item: "{item}"}
        - Sequence:
            children:
              - ObjectVisible: {object: "{item}"}
              - SetTarget: {object: "{item}"}
              - ReactiveFallback:
                  children:
                    - Holding: {item: "{item}"}
                    - Learn: {name: fetch, brain: navigator, max_steps: 300,
                              step_penalty: -0.001, wall_penalty: -0.05,
                              violation_penalty: -0.1}
