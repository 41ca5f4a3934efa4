<?xml version="1.0"?>
<!-- A single pendulum: a 1 kg uniform rod, 1 m long, hinged at one end about the y axis.
     At q = 0 it hangs straight down; its centre of mass is l = 0.5 m below the hinge, and its
     inertia about the hinge is m L^2 / 3 = 1/3 kg m^2. No joint friction or damping. The hinge
     is 1.5 m above the ground, so that the viewer shows it swinging above the floor (the
     dynamics of a fixed-base pendulum do not depend on where its base is). -->
<robot name="pendulum">
  <!-- What the viewer draws (docs/viewer.md); the dynamics reads only <inertial>. -->
  <material name="rod"><color rgba="0.25 0.32 0.45 1"/></material>
  <material name="pivot"><color rgba="0.6 0.62 0.66 1"/></material>
  <link name="base">
    <visual>
      <origin xyz="0 0 1.5" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.12"/></geometry>
      <material name="pivot"/>
    </visual>
  </link>
  <link name="rod">
    <inertial>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0833333333333333" ixy="0" ixz="0" iyy="0.0833333333333333" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5"/>
      <geometry><cylinder radius="0.02" length="1.0"/></geometry>
      <material name="rod"/>
    </visual>
    <visual>
      <origin xyz="0 0 -1.0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="rod"/>
    </visual>
  </link>
  <joint name="hinge" type="continuous">
    <parent link="base"/>
    <child link="rod"/>
    <origin xyz="0 0 1.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
</robot>
