# Hand-written BT for experiment 3. Stage 0: save every victim present and put out every
# fire that can be put out (each with an extinguisher that fits it: extinguisher1 or 3 for
# fire1, extinguisher2 or 3 for fire2); stage 1: catch the criminal; stage 2: enter the door.
# The loop goes to the nearest object (by path around the walls) worth visiting now:
# SetNearest passes over objects absent or used up, tasks whose stage has not come, fires
# while no fitting extinguisher is held, and extinguishers no pending fire needs. It ends
# when nothing is left to visit. MoveTo keeps away from fires while holding nothing that
# fits them, and from objects whose stage has not come.
mdrlbt: 1
name: exp3-bt
scenario: fire_rescue_3
root:
  ForceSuccess:
    child:
      Repeat:
        name: visit_nearest
        num_cycles: -1
        child:
          Sequence:
            children:
              - SetNearest:
                  objects: >-
                    victim1, victim2, victim3, fire1, fire2,
                    extinguisher1, extinguisher2, extinguisher3, criminal, door
                  output_key: "{next}"
              - MoveTo: {object: "{next}"}
