# Hand-written BT for experiment 3. Stage 0: save every victim present and put out every
# fire that can be put out (each with an extinguisher that fits it: extinguisher1 or 3 for
# fire1, extinguisher2 or 3 for fire2); stage 1: catch the criminal; stage 2: enter the door.
# A task the episode does not require (its object absent) is skipped. MoveTo keeps away from
# fires while holding nothing that fits them, and from objects whose stage has not come.
mdrlbt: 1
name: exp3-bt
scenario: fire_rescue_3
root:
  Sequence:
    children:
      - SubTree: {ID: SaveVictim, task: save_victim1, victim: victim1}
      - SubTree: {ID: SaveVictim, task: save_victim2, victim: victim2}
      - SubTree: {ID: SaveVictim, task: save_victim3, victim: victim3}
      - Fallback:
          name: put_out_fire1
          children:
            - TaskDone: {task: put_out_fire1}
            - Inverter:
                child:
                  TaskRequired: {task: put_out_fire1}
            - Sequence:
                children:
                  - Fallback:
                      name: fetch_for_fire1
                      children:
                        - Holding: {item: extinguisher1}
                        - Holding: {item: extinguisher3}
                        - MoveTo: {object: extinguisher1}
                        - MoveTo: {object: extinguisher3}
                  - MoveTo: {object: fire1}
      - Fallback:
          name: put_out_fire2
          children:
            - TaskDone: {task: put_out_fire2}
            - Inverter:
                child:
                  TaskRequired: {task: put_out_fire2}
            - Sequence:
                children:
                  - Fallback:
                      name: fetch_for_fire2
                      children:
                        - Holding: {item: extinguisher2}
                        - Holding: {item: extinguisher3}
                        - MoveTo: {object: extinguisher2}
                        - MoveTo: {object: extinguisher3}
                  - MoveTo: {object: fire2}
      - Fallback:
          name: catch_criminal
          children:
            - TaskDone: {task: catch_criminal}
            - MoveTo: {object: criminal}
      - Fallback:
          name: enter_door
          children:
            - TaskDone: {task: enter_door}
            - MoveTo: {object: door}
subtrees:
  SaveVictim:
    Fallback:
      children:
        - TaskDone: {task: "{task}"}
        - Inverter:
            child:
              TaskRequired: {task: "{task}"}
        - MoveTo: {object: "{victim}"}
