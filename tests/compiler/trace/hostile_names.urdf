<?xml version="1.0"?>
<!-- A pendulum whose names try to inject code into the generated C++ (trace_test.cpp); it must
     simulate exactly as plain_names.urdf. The text holds the ends of raw strings with the
     delimiters a generator might try: )dyson" )dyson_" )dyson__" )dyson___" )dyson____" )dyson_____" )dyson______" )dyson_______" )dyson________" )dyson_________" )dyson__________" )dyson___________" )dyson____________" )dyson0" )dyson1" )dyson2" */ ??/ \ -->
<robot name="r&quot;obot*/ )dyson&quot;" xmlns:dyson="urn:dyson:urdf:1">
  <link name="base&quot;)dyson0&quot;;\"/>
  <link name="rod">
    <inertial>
      <origin xyz="0 0 -0.5" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0833333333333333" ixy="0" ixz="0" iyy="0.0833333333333333" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="a;int pwn=(std::puts(&quot;pwned&quot;),0);double b */ )dyson&quot; ??/&#10;#error injected&#10;\" type="continuous">
    <parent link="base&quot;)dyson0&quot;;\"/>
    <child link="rod"/>
    <origin xyz="0 0 1.5" rpy="0 0.5 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <dyson:contact name="c*/ R&quot;x( \&#10;}; int q; /*" link="rod" xyz="0 0 -1"/>
  <dyson:probe name="tip" link="rod" xyz="0 0 -1"/>
</robot>
