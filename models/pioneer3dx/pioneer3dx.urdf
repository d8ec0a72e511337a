<?xml version="1.0"?>
<!-- Pioneer 3-DX (Adept MobileRobots): written by tools/make_robot_models.py from the published specification (models/README.md). -->
<robot name="pioneer3dx">
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.02 0 0.12"/>
      <mass value="7.8"/>
      <inertia ixx="0.05408" ixy="0" ixz="0" iyy="0.14248" iyz="0" izz="0.16328"/>
    </inertial>
    <collision>
      <origin xyz="0.0075 0 0.1375"/>
      <geometry><box size="0.44 0.24 0.155"/></geometry>
    </collision>
    <visual>
      <geometry><mesh filename="meshes/pioneer3dx_base.obj"/></geometry>
    </visual>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.165 0.0975" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="2.5" velocity="12.3076923077"/>
  </joint>
  <link name="wheel_left_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00128032292" ixy="0" ixz="0" iyy="0.00128032292" iyz="0" izz="0.0023765625"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.0975" length="0.047"/></geometry>
    </collision>
    <visual>
      <geometry><mesh filename="meshes/pioneer3dx_wheel.obj"/></geometry>
    </visual>
  </link>
  <gazebo reference="wheel_left_link">
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.165 0.0975" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="2.5" velocity="12.3076923077"/>
  </joint>
  <link name="wheel_right_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00128032292" ixy="0" ixz="0" iyy="0.00128032292" iyz="0" izz="0.0023765625"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.0975" length="0.047"/></geometry>
    </collision>
    <visual>
      <geometry><mesh filename="meshes/pioneer3dx_wheel.obj"/></geometry>
    </visual>
  </link>
  <gazebo reference="wheel_right_link">
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <joint name="caster_0_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_0_link"/>
    <origin xyz="-0.19 0 0.0375"/>
  </joint>
  <link name="caster_0_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001125" ixy="0" ixz="0" iyy="0.0001125" iyz="0" izz="0.0001125"/>
    </inertial>
    <collision>
      <geometry><sphere radius="0.0375"/></geometry>
    </collision>
    <visual>
      <geometry><sphere radius="0.0375"/></geometry>
    </visual>
  </link>
</robot>
