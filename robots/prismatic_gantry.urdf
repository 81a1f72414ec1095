<?xml version="1.0"?>
<!-- A gantry with prismatic joints (the tests of prismatic and continuous joints and
     fixed ones folded in): x rail, continuous turret, a z slide downwards, a tilted wrist.
     Written by this project. -->
<robot name="prismatic_gantry">
  <link name="world"/> <link name="rail"/> <link name="carriage"/> <link name="turret"/>
  <link name="slide"/> <link name="wrist"/> <link name="tip"/>
  <joint name="mount" type="fixed">
    <parent link="world"/> <child link="rail"/>
    <origin xyz="0.5 -0.2 1.2" rpy="0 0 0.3"/>
  </joint>
  <joint name="x" type="prismatic">
    <parent link="rail"/> <child link="carriage"/>
    <origin xyz="0 0 0" rpy="0 0 0"/> <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="100" velocity="0.5"/>
  </joint>
  <joint name="turn" type="continuous">
    <parent link="carriage"/> <child link="turret"/>
    <origin xyz="0 0.05 -0.1" rpy="0 0 0"/> <axis xyz="0 0 1"/>
  </joint>
  <joint name="z" type="prismatic">
    <parent link="turret"/> <child link="slide"/>
    <origin xyz="0.1 0 0" rpy="0.05 0 0"/> <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.6" effort="100" velocity="0.4"/>
  </joint>
  <joint name="tilt" type="revolute">
    <parent link="slide"/> <child link="wrist"/>
    <origin xyz="0 0 -0.2" rpy="0.3 0.2 -0.1"/> <axis xyz="1 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="wrist"/> <child link="tip"/>
    <origin xyz="0 0 -0.12" rpy="3.141592653589793 0 0"/>
  </joint>
</robot>
