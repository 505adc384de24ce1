<!-- Experiment 1 of the MDRL-BT paper (Figure 5a): a walled 16 m x 16 m arena with a
     frictionless floor, one planar agent, a victim, a fire and a criminal.
     Geom groups give ray tags: 1 = wall, 2 = task objects (tag from task.yaml by body),
     3 = the agent. Group 0 (the floor) is never cast against. -->
<mujoco model="fire_rescue_1">
  <option timestep="0.02" integrator="implicitfast" gravity="0 0 -9.81"/>
  <default>
    <!-- condim 1: frictionless contacts carry the normal force only. With the default
         condim 3 MuJoCo builds a friction pyramid, which is degenerate at friction 0:
         an agent pressed into a corner was launched at thousands of m/s. -->
    <geom contype="0" conaffinity="0" friction="0 0 0" condim="1"/>
    <default class="wall">
      <geom type="box" group="1" contype="1" conaffinity="1" rgba="0.55 0.55 0.6 1"/>
    </default>
    <default class="object">
      <geom type="cylinder" size="0.4 0.3" group="2"/>
    </default>
  </default>
  <worldbody>
    <light pos="0 0 20" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="8.5 8.5 0.1" group="0" rgba="0.8 0.8 0.75 1"/>
    <geom name="wall_north" class="wall" pos="0 8.125 0.5" size="8.25 0.125 0.5"/>
    <geom name="wall_south" class="wall" pos="0 -8.125 0.5" size="8.25 0.125 0.5"/>
    <geom name="wall_east" class="wall" pos="8.125 0 0.5" size="0.125 8.0 0.5"/>
    <geom name="wall_west" class="wall" pos="-8.125 0 0.5" size="0.125 8.0 0.5"/>

    <!-- Planar agent: slide x, slide y, hinge z; joint damping is the drag that makes it
         controllable but slippery (time constants ~1 s in translation, ~0.3 s in turning). -->
    <body name="agent" pos="0 0 0.3">
      <joint name="agent_x" type="slide" axis="1 0 0" damping="1.0"/>
      <joint name="agent_y" type="slide" axis="0 1 0" damping="1.0"/>
      <joint name="agent_yaw" type="hinge" axis="0 0 1" damping="0.15"/>
      <geom name="agent" type="cylinder" size="0.35 0.25" mass="1" group="3"
            contype="1" conaffinity="1" rgba="0.2 0.4 0.9 1"/>
      <geom name="agent_nose" type="box" pos="0.3 0 0.1" size="0.12 0.05 0.05" mass="0.01"
            group="3" rgba="0.1 0.1 0.1 1"/>
      <site name="thruster" pos="0 0 0"/>
    </body>

    <body name="victim" mocap="true" pos="-4 4 0.3">
      <geom class="object" rgba="0.95 0.8 0.2 1"/>
    </body>
    <body name="fire" mocap="true" pos="4 4 0.3">
      <geom class="object" rgba="0.95 0.25 0.1 1"/>
    </body>
    <body name="criminal" mocap="true" pos="4 -4 0.3">
      <geom class="object" rgba="0.15 0.15 0.15 1"/>
    </body>
  </worldbody>
  <actuator>
    <!-- Thrust acts along the agent's heading (site frame x), turning about z. -->
    <motor name="thrust" site="thruster" gear="3 0 0 0 0 0" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="turn" joint="agent_yaw" gear="0.45" ctrlrange="-1 1" ctrllimited="true"/>
  </actuator>
</mujoco>
