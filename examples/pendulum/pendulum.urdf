<?xml version="1.0"?>
<!-- A single pendulum: a 1 kg uniform rod, 1 m long, hinged at one end about the y axis.
     At q = 0 it hangs straight down; its centre of mass is l = 0.5 m below the hinge, and its
     inertia about the hinge is m L^2 / 3 = 1/3 kg m^2. No joint friction or damping. -->
<robot name="pendulum">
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
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0" friction="0"/>
  </joint>
</robot>
