<?xml version="1.0"?>
<!-- A TurtleBot3-sized body with a third free wheel up front: which two drive? -->
<robot name="three_wheels">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="1"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/></inertial>
    <collision><origin xyz="0 0 0.06"/><geometry><box size="0.14 0.14 0.08"/></geometry></collision>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/><child link="wheel_left"/>
    <origin xyz="0 0.08 0.033"/><axis xyz="0 1 0"/><limit effort="1.5" velocity="6.67"/>
  </joint>
  <link name="wheel_left">
    <inertial><mass value="0.03"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="1e-5"/></inertial>
    <collision><geometry><sphere radius="0.033"/></geometry></collision>
  </link>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/><child link="wheel_right"/>
    <origin xyz="0 -0.08 0.033"/><axis xyz="0 1 0"/><limit effort="1.5" velocity="6.67"/>
  </joint>
  <link name="wheel_right">
    <inertial><mass value="0.03"/><inertia ixx="1e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="1e-5"/></inertial>
    <collision><geometry><sphere radius="0.033"/></geometry></collision>
  </link>
  <joint name="wheel_front_joint" type="continuous">
    <parent link="base_link"/><child link="wheel_front"/>
    <origin xyz="0.06 0 0.02"/><axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_front">
    <inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="2e-6" iyz="0" izz="1e-6"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
</robot>
