# Hand-written BT for experiment 2: the tasks come in stages (victim, then fire, then
# criminal) and the fire needs the extinguisher. The loop goes to the nearest object worth
# visiting now: SetNearest passes over tasks whose stage has not come and the fire while the
# extinguisher is not held, so the extinguisher is fetched on the way whenever it is nearer
# than the victim. MoveTo keeps out of the fire's hazard zone while the agent holds no
# extinguisher, and away from objects whose stage has not come.
mdrlbt: 1
name: exp2-bt
scenario: fire_rescue_2
root:
  ForceSuccess:
    child:
      Repeat:
        name: visit_nearest
        num_cycles: -1
        child:
          Sequence:
            children:
              - SetNearest: {objects: "victim, extinguisher, fire, criminal", output_key: "{next}"}
              - MoveTo: {object: "{next}"}
