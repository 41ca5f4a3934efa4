<?xml version="1.0"?>
<!-- The tutorial's double pendulum (docs/tutorial.md, step 2): two uniform rods of 0.5 kg and
     0.5 m, hinged end to end about the y axis, the shoulder 1.5 m above the ground. At q = 0
     both hang straight down; both hinges are driven. -->
<robot name="double_pendulum">
  <material name="rod"><color rgba="0.25 0.32 0.45 1"/></material>
  <material name="pivot"><color rgba="0.6 0.62 0.66 1"/></material>
  <link name="base">
    <visual>
      <origin xyz="0 0 1.5" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.12"/></geometry>
      <material name="pivot"/>
    </visual>
  </link>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 -0.25"/>
      <mass value="0.5"/>
      <inertia ixx="0.0104166666666667" ixy="0" ixz="0" iyy="0.0104166666666667" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.25"/>
      <geometry><cylinder radius="0.02" length="0.5"/></geometry>
      <material name="rod"/>
    </visual>
  </link>
  <link name="lower">
    <inertial>
      <origin xyz="0 0 -0.25"/>
      <mass value="0.5"/>
      <inertia ixx="0.0104166666666667" ixy="0" ixz="0" iyy="0.0104166666666667" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.25"/>
      <geometry><cylinder radius="0.02" length="0.5"/></geometry>
      <material name="rod"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="rod"/>
    </visual>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 1.5"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/>
    <child link="lower"/>
    <origin xyz="0 0 -0.5"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
</robot>
