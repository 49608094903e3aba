<!-- Clearpath Dingo-D (differential drive) for the person-following testbed.
     Every number and its source: README.md next to this file.
     base_link carries the free joint; its origin is 0.0145 m above the ground
     (wheel radius 0.049 - wheel centre height 0.0345).
     sim/robot.py sets the camera_link pose and the riser length from RobotConfig. -->
<mujoco model="dingo_d">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="visual">
      <geom group="2" contype="0" conaffinity="0" mass="0"/>
    </default>
    <default class="collision">
      <geom group="3" contype="1" conaffinity="3"/>
      <default class="wheel">
        <geom type="cylinder" size="0.049 0.01015" quat="0.70710678 0.70710678 0 0"
              friction="1.0 0.005 0.0001" condim="3"/>
      </default>
      <default class="caster">
        <!-- priority makes this frictionless contact win over the floor's friction -->
        <geom type="sphere" size="0.01" condim="1" priority="1" friction="0 0 0"/>
      </default>
    </default>
    <default class="wheel_joint">
      <joint type="hinge" axis="0 1 0" armature="0.001"/>
    </default>
    <default class="wheel_drive">
      <velocity kv="1.0" forcerange="-1.5 1.5"/>
    </default>
  </default>

  <worldbody>
    <body name="base_link">
      <freejoint name="root"/>
      <inertial pos="0 0 0.0705" mass="10.0" diaginertia="0.2216 0.2458 0.4474"/>

      <geom name="chassis" class="collision" type="box" size="0.276 0.26 0.0505" pos="0 0 0.0705"/>
      <geom name="caster" class="caster" pos="-0.244 0 -0.0045"/>
      <geom name="riser" class="collision" type="box" size="0.02 0.02 0.375" pos="0 0 0.496"/>

      <geom name="chassis_visual" class="visual" type="box" size="0.276 0.26 0.0505"
            pos="0 0 0.0705" rgba="0.15 0.15 0.15 1"/>
      <geom name="top_plate_visual" class="visual" type="box" size="0.25 0.2 0.003"
            pos="0 0 0.124" rgba="0.95 0.75 0.05 1"/>
      <geom name="caster_visual" class="visual" type="sphere" size="0.01"
            pos="-0.244 0 -0.0045" rgba="0.6 0.6 0.6 1"/>
      <geom name="riser_visual" class="visual" type="box" size="0.02 0.02 0.375"
            pos="0 0 0.496" rgba="0.55 0.55 0.58 1"/>

      <body name="left_wheel" pos="0.099 0.2262 0.0345">
        <inertial pos="0 0 0" mass="0.111" diaginertia="7.04e-5 1.3326e-4 7.04e-5"/>
        <joint name="left_wheel_joint" class="wheel_joint"/>
        <geom name="left_wheel" class="wheel"/>
        <geom name="left_wheel_visual" class="visual" type="cylinder" size="0.049 0.01015"
              quat="0.70710678 0.70710678 0 0" rgba="0.05 0.05 0.05 1"/>
        <geom name="left_hub_visual" class="visual" type="box" size="0.03 0.0105 0.008"
              rgba="0.8 0.8 0.8 1"/>
      </body>
      <body name="right_wheel" pos="0.099 -0.2262 0.0345">
        <inertial pos="0 0 0" mass="0.111" diaginertia="7.04e-5 1.3326e-4 7.04e-5"/>
        <joint name="right_wheel_joint" class="wheel_joint"/>
        <geom name="right_wheel" class="wheel"/>
        <geom name="right_wheel_visual" class="visual" type="cylinder" size="0.049 0.01015"
              quat="0.70710678 0.70710678 0 0" rgba="0.05 0.05 0.05 1"/>
        <geom name="right_hub_visual" class="visual" type="box" size="0.03 0.0105 0.008"
              rgba="0.8 0.8 0.8 1"/>
      </body>

      <body name="camera_link" pos="0 0 0.88"/>
    </body>
  </worldbody>

  <actuator>
    <velocity name="left_wheel_drive" class="wheel_drive" joint="left_wheel_joint"/>
    <velocity name="right_wheel_drive" class="wheel_drive" joint="right_wheel_joint"/>
  </actuator>
</mujoco>
