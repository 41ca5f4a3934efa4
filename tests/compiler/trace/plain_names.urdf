<?xml version="1.0"?>
<!-- hostile_names.urdf with plain names: the same pendulum, swinging from 0.5 rad (trace_test.cpp). -->
<robot name="pendulum" xmlns:dyson="urn:dyson:urdf:1">
  <link name="base"/>
  <link name="rod">
    <inertial>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0833333333333333" ixy="0" ixz="0" iyy="0.0833333333333333" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="hinge" type="continuous">
    <parent link="base"/>
    <child link="rod"/>
    <origin xyz="0 0 1.5" rpy="0 0.5 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <dyson:contact name="tip_contact" link="rod" xyz="0 0 -1"/>
  <dyson:probe name="tip" link="rod" xyz="0 0 -1"/>
</robot>
