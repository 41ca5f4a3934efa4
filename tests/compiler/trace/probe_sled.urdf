<?xml version="1.0"?>
<!-- A free body with a terrain probe 0.5 m ahead of it along its x axis (trace_test.cpp). -->
<robot name="sled" xmlns:dyson="urn:dyson:urdf:1">
  <dyson:base type="floating"/>
  <link name="body">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <dyson:probe name="ahead" link="body" xyz="0.5 0 0"/>
</robot>
