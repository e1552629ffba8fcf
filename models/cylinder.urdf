<?xml version="1.0"?>
<!-- A solid cylinder, radius 0.05 m, length 0.2 m, axis along z, of 0.5 kg with its inertial
     (uniform density): ixx = iyy = m (3 r^2 + l^2) / 12, izz = m r^2 / 2.
     Written by models/generate.py. -->
<robot name="cylinder">
  <link name="cylinder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001979166666666667" ixy="0" ixz="0" iyy="0.001979166666666667" iyz="0" izz="0.0006250000000000001"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.2"/></geometry>
    </collision>
  </link>
</robot>
