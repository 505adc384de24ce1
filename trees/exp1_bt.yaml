# The MDRL-BT paper's hand-written BT for experiment 1 (Table 1, row "BT"): visit the victim,
# the fire and the criminal in a fixed order with scripted navigation (MoveTo plans around
# the walls, as Unity's NavMeshAgent did for the paper). A task already done is skipped.
mdrlbt: 1
name: exp1-bt
scenario: fire_rescue_1
root:
  Sequence:
    children:
      - Fallback:
          name: save_victim
          children:
            - TaskDone: {task: save_victim}
            - MoveTo: {object: victim}
      - Fallback:
          name: put_out_fire
          children:
            - TaskDone: {task: put_out_fire}
            - MoveTo: {object: fire}
      - Fallback:
          name: catch_criminal
          children:
            - TaskDone: {task: catch_criminal}
            - MoveTo: {object: criminal}
