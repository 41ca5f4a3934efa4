<?xml version="1.0"?>
<!-- The hopping monoped of thesis section 7.5.1 (figure 7.2), reconstructed: see README.md.
     Frame: x forward, y left, z up; standing upright, the foot sole is at z = 0 when the body
     origin (the hip) is at z = 0.765 m. -->
<robot name="hopper" xmlns:dyson="urn:dyson:urdf:1">
  <!-- What the viewer draws (docs/viewer.md); the dynamics reads only <inertial>. -->
  <material name="frame"><color rgba="0.25 0.32 0.45 1"/></material>
  <material name="tube"><color rgba="0.78 0.80 0.83 1"/></material>
  <material name="foot"><color rgba="0.93 0.55 0.18 1"/></material>
  <dyson:base type="floating"/>

  <!-- The body: 10 kg (thesis) centred on the hip, its mass spread out in a frame about 1 m
       across (as Raibert's hoppers carry theirs), so that its pitch and roll inertia (1 kg m^2)
       is several times the leg's about the hip: swinging the leg in flight then tilts the body
       little. -->
  <link name="body">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="1.0" ixy="0" ixz="0" iyy="1.0" iyz="0" izz="0.5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.24 0.24 0.12"/></geometry>
      <material name="frame"/>
    </visual>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><box size="1.0 0.04 0.04"/></geometry>
      <material name="frame"/>
    </visual>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.04 1.0 0.04"/></geometry>
      <material name="frame"/>
    </visual>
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
    <visual>
      <origin xyz="0 0 -0.25"/>
      <geometry><cylinder radius="0.03" length="0.5"/></geometry>
      <material name="tube"/>
    </visual>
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

  <!-- The foot with its inner rod: 0.3 kg, a 0.1 x 0.1 x 0.03 m plate (the thesis: "the foot has
       a significant width"), origin at its centre. -->
  <link name="foot">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000273" ixy="0" ixz="0" iyy="0.000273" iyz="0" izz="0.0005"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><box size="0.1 0.1 0.03"/></geometry>
      <material name="foot"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.26"/>
      <geometry><cylinder radius="0.015" length="0.5"/></geometry>
      <material name="foot"/>
    </visual>
  </link>

  <!-- Ground contact at the sole's four corners. -->
  <dyson:contact name="foot_front_left" link="foot" xyz="0.05 0.05 -0.015"/>
  <dyson:contact name="foot_front_right" link="foot" xyz="0.05 -0.05 -0.015"/>
  <dyson:contact name="foot_back_left" link="foot" xyz="-0.05 0.05 -0.015"/>
  <dyson:contact name="foot_back_right" link="foot" xyz="-0.05 -0.05 -0.015"/>
</robot>
