<?xml version="1.0"?>
<!-- A 7-joint redundant arm for Parallax's tests and examples: an anthropomorphic
     layout (shoulder z-y-z, elbow -y, wrist z-y and a tilted last axis), 1.1 m reach, written
     by this project. Not a real product. The tip is tool0, 5 cm beyond the last joint. -->
<robot name="seven_dof_arm">
  <link name="base_link"/>
  <link name="l1"/> <link name="l2"/> <link name="l3"/> <link name="l4"/>
  <link name="l5"/> <link name="l6"/> <link name="l7"/> <link name="tool0"/>
  <joint name="a1" type="revolute">
    <parent link="base_link"/> <child link="l1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" effort="100" velocity="1.7"/>
  </joint>
  <joint name="a2" type="revolute">
    <parent link="l1"/> <child link="l2"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/> <axis xyz="0 1 0"/>
    <limit lower="-2.094" upper="2.094" effort="100" velocity="1.7"/>
  </joint>
  <joint name="a3" type="revolute">
    <parent link="l2"/> <child link="l3"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" effort="100" velocity="1.7"/>
  </joint>
  <joint name="a4" type="revolute">
    <parent link="l3"/> <child link="l4"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/> <axis xyz="0 -1 0"/>
    <limit lower="-2.094" upper="2.094" effort="100" velocity="2.2"/>
  </joint>
  <joint name="a5" type="revolute">
    <parent link="l4"/> <child link="l5"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/> <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" effort="50" velocity="2.5"/>
  </joint>
  <joint name="a6" type="revolute">
    <parent link="l5"/> <child link="l6"/>
    <origin xyz="0.002 -0.001 0.19" rpy="0.1 -0.05 0.2"/> <axis xyz="0 1 0"/>
    <limit lower="-2.094" upper="2.094" effort="50" velocity="3.1"/>
  </joint>
  <joint name="a7" type="revolute">
    <parent link="l6"/> <child link="l7"/>
    <origin xyz="0 0 0.081" rpy="0 0 0"/> <axis xyz="0 0.6 0.8"/>
    <limit lower="-3.054" upper="3.054" effort="20" velocity="3.1"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="l7"/> <child link="tool0"/>
    <origin xyz="0 0 0.05" rpy="0 0 0.7853981633974483"/>
  </joint>
</robot>
