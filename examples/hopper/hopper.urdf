<?xml version="1.0"?>
<!-- The hopping monoped of thesis section 7.5.1 (figure 7.2), reconstructed: see README.md.
     Frame: x forward, y left, z up; standing upright, the foot sole is at z = 0 when the body
     origin (the hip) is at z = 0.765 m. -->
<robot name="hopper" xmlns:dyson="urn:dyson:urdf:1">
  <dyson:base type="floating"/>

  <!-- The body: 10 kg (thesis), a 0.3 x 0.3 x 0.4 m box centred on the hip; its top is 0.965 m
       above the ground when the leg is at its nominal length. -->
  <link name="body">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.208333" ixy="0" ixz="0" iyy="0.208333" iyz="0" izz="0.15"/>
    </inertial>
  </link>

  <!-- The hip: a ball-and-socket joint at the body's centre (declared fixed for plain URDF tools,
       made spherical by dyson:joint below). The controller actuates its x and y axes. -->
  <joint name="hip" type="fixed">
    <parent link="body"/>
    <child link="leg"/>
    <origin xyz="0 0 0"/>
  </joint>
  <dyson:joint name="hip" type="spherical"/>

  <!-- The leg's upper, outer tube: 1 kg, 0.5 m long, 0.03 m radius, hanging from the hip. -->
  <link name="leg">
    <inertial>
      <origin xyz="0 0 -0.25"/>
      <mass value="1.0"/>
      <inertia ixx="0.021058" ixy="0" ixz="0" iyy="0.021058" iyz="0" izz="0.00045"/>
    </inertial>
  </link>

  <!-- The telescopic leg: a prismatic joint with a force actuator. q = 0 is the nominal length
       (0.75 m from the hip to the foot's centre); q > 0 extends the leg (the axis points down). -->
  <joint name="leg_length" type="prismatic">
    <parent link="leg"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.75"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.25" upper="0.1" effort="2000" velocity="10"/>
  </joint>
  <dyson:limit joint="leg_length" lower="-0.25" upper="0.1" stiffness="20000" damping="200"/>
  <dyson:friction joint="leg_length" viscous="1.0" coulomb="1.0"/>

  <!-- The foot with its inner rod: 0.5 kg, a 0.16 x 0.16 x 0.03 m plate (the thesis: "the foot has
       a significant width"), origin at its centre. -->
  <link name="foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001104" ixy="0" ixz="0" iyy="0.001104" iyz="0" izz="0.002133"/>
    </inertial>
  </link>

  <!-- Ground contact at the sole's four corners. -->
  <dyson:contact name="foot_front_left" link="foot" xyz="0.08 0.08 -0.015"/>
  <dyson:contact name="foot_front_right" link="foot" xyz="0.08 -0.08 -0.015"/>
  <dyson:contact name="foot_back_left" link="foot" xyz="-0.08 0.08 -0.015"/>
  <dyson:contact name="foot_back_right" link="foot" xyz="-0.08 -0.08 -0.015"/>
</robot>
