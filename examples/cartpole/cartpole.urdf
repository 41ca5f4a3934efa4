<?xml version="1.0"?>
<!-- What the viewer draws of the cart-pole (docs/viewer.md). The cart-pole's plant is Barto's
     equations in cartpole.dnd, not this model: train.sh records with `--record-model
     cartpole.urdf --record-joint cart=x --record-joint pole=theta`, which poses these joints from
     the DND signals x (m, along the track) and theta (rad, from upright, positive towards +x).
     Sizes follow cartpole.dnd: a 2.4 m half-track, a pole of half-length 0.5 m. The inertias are
     only there to make a loadable model. -->
<robot name="cartpole">
  <material name="track"><color rgba="0.55 0.58 0.62 1"/></material>
  <material name="stop"><color rgba="0.85 0.3 0.25 1"/></material>
  <material name="cart"><color rgba="0.25 0.32 0.45 1"/></material>
  <material name="pole"><color rgba="0.93 0.55 0.18 1"/></material>

  <link name="track">
    <visual>
      <origin xyz="0 0 0.02"/>
      <geometry><box size="4.8 0.08 0.04"/></geometry>
      <material name="track"/>
    </visual>
    <visual>
      <origin xyz="2.42 0 0.1"/>
      <geometry><box size="0.04 0.3 0.2"/></geometry>
      <material name="stop"/>
    </visual>
    <visual>
      <origin xyz="-2.42 0 0.1"/>
      <geometry><box size="0.04 0.3 0.2"/></geometry>
      <material name="stop"/>
    </visual>
  </link>

  <joint name="cart" type="prismatic">
    <parent link="track"/>
    <child link="cart"/>
    <origin xyz="0 0 0.14"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.4" upper="2.4" effort="10" velocity="10"/>
  </joint>
  <link name="cart">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <geometry><box size="0.4 0.25 0.16"/></geometry>
      <material name="cart"/>
    </visual>
  </link>

  <joint name="pole" type="continuous">
    <parent link="cart"/>
    <child link="pole"/>
    <origin xyz="0 0 0.08"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="pole">
    <inertial>
      <origin xyz="0 0 0.5"/>
      <mass value="0.1"/>
      <inertia ixx="0.0083" ixy="0" ixz="0" iyy="0.0083" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.5"/>
      <geometry><cylinder radius="0.02" length="1.0"/></geometry>
      <material name="pole"/>
    </visual>
  </link>
</robot>
