# The paper's experiment 1 shape: a learning sequence (the core option, trained with discrete
# SAC) orders three learning action nodes that share one PPO navigator brain.
mdrlbt: 1
name: example-option-sac
scenario: fire_rescue_1
brains:
  navigator:                      # one policy shared by the three learning action nodes
    algorithm: ppo
    observations: [rays, target, self]
    actions: move4                # forward, backward, turn left, turn right
    hyperparameters: {batch_size: 256, buffer_size: 4096, learning_rate: 3.0e-4}
  planner:
    algorithm: sac                # discrete SAC over the children of the sequence
    observations: [tasks, targets]
    hyperparameters: {batch_size: 64}
root:
  LearningSequence:
    brain: planner
    children:
      - Learn: {name: save_victim, brain: navigator, goal: reach, target: victim}
      - Learn: {name: put_out_fire, brain: navigator, goal: reach, target: fire}
      - Learn: {name: catch_criminal, brain: navigator, goal: reach, target: criminal}
