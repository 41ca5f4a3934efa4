<?xml version="1.0"?>
<!-- The walking biped of thesis figure 7.7 and table 7.2, reconstructed: see README.md.
     Frame (the thesis' axes): x to the robot's right, y forward, z up. Standing straight with
     every joint at 0, the body origin (the pelvis, between the hip joints) is 0.92 m above the
     soles and the top of the head 1.75 m. -->
<robot name="biped" xmlns:dyson="urn:dyson:urdf:1">
  <!-- What the viewer draws (docs/viewer.md); the dynamics reads only <inertial>. -->
  <material name="torso"><color rgba="0.25 0.32 0.45 1"/></material>
  <material name="limb"><color rgba="0.78 0.80 0.83 1"/></material>
  <material name="joint"><color rgba="0.35 0.38 0.42 1"/></material>
  <material name="foot"><color rgba="0.93 0.55 0.18 1"/></material>
  <material name="head"><color rgba="0.85 0.72 0.60 1"/></material>
  <dyson:base type="floating"/>

  <!-- Table 7.2: body (torso, pelvis and head, rigid: the thesis' biped has no lower back flexibility). -->
  <link name="body">
    <inertial>
      <origin xyz="0 0 0.30"/>
      <mass value="30.0"/>
      <inertia ixx="0.9125" ixy="0" ixz="0" iyy="1.15625" iyz="0" izz="0.1696"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.30"/>
      <geometry><box size="0.34 0.18 0.56"/></geometry>
      <material name="torso"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.72"/>
      <geometry><sphere radius="0.1"/></geometry>
      <material name="head"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.05" length="0.26"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <!-- ===== right leg: hip main (x), hip side (y), hip twist (z), knee, ankle, ankle side ===== -->
  <!-- Hip ball-and-socket as three revolutes (main, side, twist), positive main = flexion (leg forward). -->
  <joint name="right_hip_main" type="revolute">
    <parent link="body"/>
    <child link="right_hip_main_link"/>
    <origin xyz="0.09 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="2.0" effort="300" velocity="20"/>
  </joint>
  <dyson:limit joint="right_hip_main" lower="-0.5" upper="2.0" stiffness="1000" damping="20"/>
  <dyson:friction joint="right_hip_main" viscous="0.1" coulomb="0.1"/>
  <!-- Massless in the thesis; 1 g keeps every joint's inertia regular. -->
  <link name="right_hip_main_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="joint"/>
    </visual>
  </link>
  <joint name="right_hip_side" type="revolute">
    <parent link="right_hip_main_link"/>
    <child link="right_hip_side_link"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.5" effort="300" velocity="20"/>
  </joint>
  <dyson:limit joint="right_hip_side" lower="-0.8" upper="0.5" stiffness="1000" damping="20"/>
  <dyson:friction joint="right_hip_side" viscous="0.1" coulomb="0.1"/>
  <link name="right_hip_side_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="right_hip_twist" type="revolute">
    <parent link="right_hip_side_link"/>
    <child link="right_upper_leg"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.7" effort="150" velocity="20"/>
  </joint>
  <dyson:limit joint="right_hip_twist" lower="-0.8" upper="0.7" stiffness="1000" damping="20"/>
  <dyson:friction joint="right_hip_twist" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: upper leg, 0.43 m hip to knee. -->
  <link name="right_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.20"/>
      <mass value="4.0"/>
      <inertia ixx="0.2208" ixy="0" ixz="0" iyy="0.2181" iyz="0" izz="0.0123"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.215"/>
      <geometry><cylinder radius="0.05" length="0.40"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <!-- Knee: flexion is negative (the shin swings back). -->
  <joint name="right_knee" type="revolute">
    <parent link="right_upper_leg"/>
    <child link="right_lower_leg"/>
    <origin xyz="0 0 -0.43"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.4" upper="0.0" effort="300" velocity="20"/>
  </joint>
  <dyson:limit joint="right_knee" lower="-2.4" upper="0.0" stiffness="1000" damping="20"/>
  <dyson:friction joint="right_knee" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: lower leg, 0.42 m knee to ankle; the table's x (long) axis is this link's z, see README.md. -->
  <link name="right_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.19"/>
      <mass value="2.5"/>
      <inertia ixx="0.1051" ixy="0" ixz="0" iyy="0.1038" iyz="0" izz="0.0047"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="joint"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.21"/>
      <geometry><cylinder radius="0.04" length="0.40"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <!-- Ankle: positive lifts the toes (dorsiflexion). -->
  <joint name="right_ankle" type="revolute">
    <parent link="right_lower_leg"/>
    <child link="right_ankle_link"/>
    <origin xyz="0 0 -0.42"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.35" effort="150" velocity="20"/>
  </joint>
  <dyson:limit joint="right_ankle" lower="-0.8" upper="0.35" stiffness="1000" damping="20"/>
  <dyson:friction joint="right_ankle" viscous="0.1" coulomb="0.1"/>
  <link name="right_ankle_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="joint"/>
    </visual>
  </link>
  <joint name="right_ankle_side" type="revolute">
    <parent link="right_ankle_link"/>
    <child link="right_foot"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.35" upper="0.35" effort="100" velocity="20"/>
  </joint>
  <dyson:limit joint="right_ankle_side" lower="-0.35" upper="0.35" stiffness="1000" damping="20"/>
  <dyson:friction joint="right_ankle_side" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: foot, 0.25 m long (heel 0.06 m behind the ankle), 0.08 m wide, sole 0.07 m below the ankle. -->
  <link name="right_foot">
    <inertial>
      <origin xyz="0 0.05 -0.04"/>
      <mass value="0.5"/>
      <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.065"/>
    </inertial>
    <visual>
      <origin xyz="0 0.065 -0.05"/>
      <geometry><box size="0.11 0.29 0.04"/></geometry>
      <material name="foot"/>
    </visual>
  </link>
  <dyson:contact name="right_heel_outer" link="right_foot" xyz="0.04 -0.06 -0.07"/>
  <dyson:contact name="right_heel_inner" link="right_foot" xyz="-0.04 -0.06 -0.07"/>
  <dyson:contact name="right_toe_outer" link="right_foot" xyz="0.04 0.19 -0.07"/>
  <dyson:contact name="right_toe_inner" link="right_foot" xyz="-0.04 0.19 -0.07"/>

  <!-- ===== left leg: hip main (x), hip side (y), hip twist (z), knee, ankle, ankle side ===== -->
  <!-- Hip ball-and-socket as three revolutes (main, side, twist), positive main = flexion (leg forward). -->
  <joint name="left_hip_main" type="revolute">
    <parent link="body"/>
    <child link="left_hip_main_link"/>
    <origin xyz="-0.09 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="2.0" effort="300" velocity="20"/>
  </joint>
  <dyson:limit joint="left_hip_main" lower="-0.5" upper="2.0" stiffness="1000" damping="20"/>
  <dyson:friction joint="left_hip_main" viscous="0.1" coulomb="0.1"/>
  <!-- Massless in the thesis; 1 g keeps every joint's inertia regular. -->
  <link name="left_hip_main_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="joint"/>
    </visual>
  </link>
  <joint name="left_hip_side" type="revolute">
    <parent link="left_hip_main_link"/>
    <child link="left_hip_side_link"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.8" effort="300" velocity="20"/>
  </joint>
  <dyson:limit joint="left_hip_side" lower="-0.5" upper="0.8" stiffness="1000" damping="20"/>
  <dyson:friction joint="left_hip_side" viscous="0.1" coulomb="0.1"/>
  <link name="left_hip_side_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <joint name="left_hip_twist" type="revolute">
    <parent link="left_hip_side_link"/>
    <child link="left_upper_leg"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7" upper="0.8" effort="150" velocity="20"/>
  </joint>
  <dyson:limit joint="left_hip_twist" lower="-0.7" upper="0.8" stiffness="1000" damping="20"/>
  <dyson:friction joint="left_hip_twist" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: upper leg, 0.43 m hip to knee. -->
  <link name="left_upper_leg">
    <inertial>
      <origin xyz="0 0 -0.20"/>
      <mass value="4.0"/>
      <inertia ixx="0.2208" ixy="0" ixz="0" iyy="0.2181" iyz="0" izz="0.0123"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.215"/>
      <geometry><cylinder radius="0.05" length="0.40"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <!-- Knee: flexion is negative (the shin swings back). -->
  <joint name="left_knee" type="revolute">
    <parent link="left_upper_leg"/>
    <child link="left_lower_leg"/>
    <origin xyz="0 0 -0.43"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.4" upper="0.0" effort="300" velocity="20"/>
  </joint>
  <dyson:limit joint="left_knee" lower="-2.4" upper="0.0" stiffness="1000" damping="20"/>
  <dyson:friction joint="left_knee" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: lower leg, 0.42 m knee to ankle; the table's x (long) axis is this link's z, see README.md. -->
  <link name="left_lower_leg">
    <inertial>
      <origin xyz="0 0 -0.19"/>
      <mass value="2.5"/>
      <inertia ixx="0.1051" ixy="0" ixz="0" iyy="0.1038" iyz="0" izz="0.0047"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="joint"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.21"/>
      <geometry><cylinder radius="0.04" length="0.40"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <!-- Ankle: positive lifts the toes (dorsiflexion). -->
  <joint name="left_ankle" type="revolute">
    <parent link="left_lower_leg"/>
    <child link="left_ankle_link"/>
    <origin xyz="0 0 -0.42"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.35" effort="150" velocity="20"/>
  </joint>
  <dyson:limit joint="left_ankle" lower="-0.8" upper="0.35" stiffness="1000" damping="20"/>
  <dyson:friction joint="left_ankle" viscous="0.1" coulomb="0.1"/>
  <link name="left_ankle_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="joint"/>
    </visual>
  </link>
  <joint name="left_ankle_side" type="revolute">
    <parent link="left_ankle_link"/>
    <child link="left_foot"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.35" upper="0.35" effort="100" velocity="20"/>
  </joint>
  <dyson:limit joint="left_ankle_side" lower="-0.35" upper="0.35" stiffness="1000" damping="20"/>
  <dyson:friction joint="left_ankle_side" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: foot, 0.25 m long (heel 0.06 m behind the ankle), 0.08 m wide, sole 0.07 m below the ankle. -->
  <link name="left_foot">
    <inertial>
      <origin xyz="0 0.05 -0.04"/>
      <mass value="0.5"/>
      <inertia ixx="0.08" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.065"/>
    </inertial>
    <visual>
      <origin xyz="0 0.065 -0.05"/>
      <geometry><box size="0.11 0.29 0.04"/></geometry>
      <material name="foot"/>
    </visual>
  </link>
  <dyson:contact name="left_heel_outer" link="left_foot" xyz="-0.04 -0.06 -0.07"/>
  <dyson:contact name="left_heel_inner" link="left_foot" xyz="0.04 -0.06 -0.07"/>
  <dyson:contact name="left_toe_outer" link="left_foot" xyz="-0.04 0.19 -0.07"/>
  <dyson:contact name="left_toe_inner" link="left_foot" xyz="0.04 0.19 -0.07"/>

  <!-- ===== right arm: shoulder A (x), shoulder B (y), elbow (x) ===== -->
  <!-- Shoulder A: swing, positive = arm forward. Shoulder height 1.44 m. -->
  <joint name="right_shoulder_a" type="revolute">
    <parent link="body"/>
    <child link="right_shoulder_link"/>
    <origin xyz="0.19 0 0.52"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.9" upper="3.0" effort="100" velocity="20"/>
  </joint>
  <dyson:limit joint="right_shoulder_a" lower="-0.9" upper="3.0" stiffness="500" damping="10"/>
  <dyson:friction joint="right_shoulder_a" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: shoulder link. -->
  <link name="right_shoulder_link">
    <inertial>
      <origin xyz="0.02 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.014" ixy="0" ixz="0" iyy="0.0017" iyz="0" izz="0.014"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="joint"/>
    </visual>
  </link>
  <!-- Shoulder B: raises the arm sideways (abduction is negative on the right). -->
  <joint name="right_shoulder_b" type="revolute">
    <parent link="right_shoulder_link"/>
    <child link="right_upper_arm"/>
    <origin xyz="0.04 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.0" upper="0.5" effort="100" velocity="20"/>
  </joint>
  <dyson:limit joint="right_shoulder_b" lower="-3.0" upper="0.5" stiffness="500" damping="10"/>
  <dyson:friction joint="right_shoulder_b" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: upper arm, 0.30 m shoulder to elbow; the table's x (long) axis is this link's z. -->
  <link name="right_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.14"/>
      <mass value="2.0"/>
      <inertia ixx="0.083" ixy="0" ixz="0" iyy="0.083" iyz="0" izz="0.0014"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15"/>
      <geometry><cylinder radius="0.035" length="0.28"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <!-- Elbow: flexion is positive (the forearm swings forward). -->
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper_arm"/>
    <child link="right_lower_arm"/>
    <origin xyz="0 0 -0.30"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.0" upper="2.6" effort="50" velocity="20"/>
  </joint>
  <dyson:limit joint="right_elbow" lower="0.0" upper="2.6" stiffness="500" damping="10"/>
  <dyson:friction joint="right_elbow" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: lower arm with hand, 0.35 m; the table's x (long) axis is this link's z. -->
  <link name="right_lower_arm">
    <inertial>
      <origin xyz="0 0 -0.15"/>
      <mass value="1.5"/>
      <inertia ixx="0.0617" ixy="0" ixz="0" iyy="0.0617" iyz="0" izz="0.0009"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="joint"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.15"/>
      <geometry><cylinder radius="0.03" length="0.28"/></geometry>
      <material name="limb"/>
    </visual>
  </link>

  <!-- ===== left arm: shoulder A (x), shoulder B (y), elbow (x) ===== -->
  <!-- Shoulder A: swing, positive = arm forward. Shoulder height 1.44 m. -->
  <joint name="left_shoulder_a" type="revolute">
    <parent link="body"/>
    <child link="left_shoulder_link"/>
    <origin xyz="-0.19 0 0.52"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.9" upper="3.0" effort="100" velocity="20"/>
  </joint>
  <dyson:limit joint="left_shoulder_a" lower="-0.9" upper="3.0" stiffness="500" damping="10"/>
  <dyson:friction joint="left_shoulder_a" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: shoulder link. -->
  <link name="left_shoulder_link">
    <inertial>
      <origin xyz="-0.02 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.014" ixy="0" ixz="0" iyy="0.0017" iyz="0" izz="0.014"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="joint"/>
    </visual>
  </link>
  <!-- Shoulder B: raises the arm sideways (abduction is negative on the right). -->
  <joint name="left_shoulder_b" type="revolute">
    <parent link="left_shoulder_link"/>
    <child link="left_upper_arm"/>
    <origin xyz="-0.04 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="3.0" effort="100" velocity="20"/>
  </joint>
  <dyson:limit joint="left_shoulder_b" lower="-0.5" upper="3.0" stiffness="500" damping="10"/>
  <dyson:friction joint="left_shoulder_b" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: upper arm, 0.30 m shoulder to elbow; the table's x (long) axis is this link's z. -->
  <link name="left_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.14"/>
      <mass value="2.0"/>
      <inertia ixx="0.083" ixy="0" ixz="0" iyy="0.083" iyz="0" izz="0.0014"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.15"/>
      <geometry><cylinder radius="0.035" length="0.28"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
  <!-- Elbow: flexion is positive (the forearm swings forward). -->
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper_arm"/>
    <child link="left_lower_arm"/>
    <origin xyz="0 0 -0.30"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.0" upper="2.6" effort="50" velocity="20"/>
  </joint>
  <dyson:limit joint="left_elbow" lower="0.0" upper="2.6" stiffness="500" damping="10"/>
  <dyson:friction joint="left_elbow" viscous="0.1" coulomb="0.1"/>
  <!-- Table 7.2: lower arm with hand, 0.35 m; the table's x (long) axis is this link's z. -->
  <link name="left_lower_arm">
    <inertial>
      <origin xyz="0 0 -0.15"/>
      <mass value="1.5"/>
      <inertia ixx="0.0617" ixy="0" ixz="0" iyy="0.0617" iyz="0" izz="0.0009"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="joint"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.15"/>
      <geometry><cylinder radius="0.03" length="0.28"/></geometry>
      <material name="limb"/>
    </visual>
  </link>
</robot>
