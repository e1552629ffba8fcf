<?xml version="1.0"?>
<!-- A 0.4 x 0.3 x 0.2 m box of 2 kg with its inertial (uniform density). -->
<robot name="box">
  <link name="box">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.021666666666666667" ixy="0" ixz="0" iyy="0.03333333333333333" iyz="0" izz="0.041666666666666664"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.3 0.2"/></geometry>
    </collision>
  </link>
</robot>
