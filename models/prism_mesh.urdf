<?xml version="1.0"?>
<!-- A link whose collision geometry is the hexagonal-prism STL beside this file, scaled by 0.5;
     no inertial: give a mass or density with it. -->
<robot name="hex">
  <link name="base"/>
  <link name="hex">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="hexagonal_prism.stl" scale="0.5 0.5 0.5"/></geometry>
    </collision>
  </link>
</robot>
