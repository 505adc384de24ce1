# A logic-only tree for `mdrlbt tick`: counts to three on the blackboard, then succeeds.
mdrlbt: 1
name: example-counter
root:
  Sequence:
    children:
      - Script: {code: "count := 0"}
      - SubTree: {ID: CountToThree, _autoremap: true}
      - ScriptCondition: {code: "count == 3"}
subtrees:
  CountToThree:
    Repeat:
      num_cycles: 3
      child:
        Script: {code: "count += 1"}
