<?xml version="1.0" encoding="UTF-8"?>
<!-- A tree split over files: <include> paths are relative to this file. `mdrlbt convert
     main.xml to yaml` writes one YAML file with the included trees under `subtrees:`. -->
<root BTCPP_format="4" main_tree_to_execute="Mission" name="example-multi-file"
      scenario="fire_rescue_1">
  <include path="subtrees/rescue.xml"/>
  <Brains>
    <Brain ID="navigator" algorithm="ppo" observations="rays, target, self" actions="move4">
      <hyperparameters batch_size="256" learning_rate="0.0003"/>
    </Brain>
  </Brains>
  <BehaviorTree ID="Mission">
    <Sequence>
      <SubTree ID="Rescue" who="victim"/>
      <Learn name="put_out_fire" brain="navigator" goal="reach" target="fire"/>
    </Sequence>
  </BehaviorTree>
</root>
