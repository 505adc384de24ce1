<?xml version="1.0" encoding="UTF-8"?>
<!-- Standard BehaviorTree.CPP v4 nodes only: this file loads unchanged in BT.CPP. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Fallback name="try_then_give_up">
      <RetryUntilSuccessful num_attempts="3">
        <Action ID="AlwaysFailure" name="flaky_step"/>
      </RetryUntilSuccessful>
      <Sequence>
        <Script code="gave_up := true"/>
        <Inverter>
          <Condition ID="ScriptCondition" code="gave_up == false"/>
        </Inverter>
      </Sequence>
    </Fallback>
  </BehaviorTree>
</root>
