# Hand-written BT for experiment 2: the tasks in their stage order (victim, fire, criminal),
# with the extinguisher fetched before the fire. MoveTo keeps out of the fire's hazard zone
# while the agent holds no extinguisher, and away from objects whose stage has not come.
mdrlbt: 1
name: exp2-bt
scenario: fire_rescue_2
root:
  Sequence:
    children:
      - Fallback:
          name: save_victim
          children:
            - TaskDone: {task: save_victim}
            - MoveTo: {object: victim}
      - Fallback:
          name: fetch_extinguisher
          children:
            - Holding: {item: extinguisher}
            - TaskDone: {task: put_out_fire}
            - MoveTo: {object: extinguisher}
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
