<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4">
  <BehaviorTree ID="Rescue">
    <Learn name="save" brain="navigator" goal="reach" target="{who}"/>
  </BehaviorTree>
</root>
