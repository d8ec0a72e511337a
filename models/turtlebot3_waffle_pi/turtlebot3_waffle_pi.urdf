<?xml version="1.0"?>
<!-- TurtleBot3 Waffle Pi (ROBOTIS): written by tools/make_robot_models.py from the published specification (models/README.md). -->
<robot name="turtlebot3_waffle_pi">
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.064 0 0.05"/>
      <mass value="1.62"/>
      <inertia ixx="0.01074492" ixy="0" ixz="0" iyy="0.01074492" iyz="0" izz="0.01910412"/>
    </inertial>
    <collision>
      <origin xyz="-0.064 0 0.057"/>
      <geometry><box size="0.266 0.266 0.094"/></geometry>
    </collision>
    <visual>
      <geometry><mesh filename="meshes/turtlebot3_waffle_pi_base.obj"/></geometry>
    </visual>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.1435 0.033" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="3" velocity="7.87878787879"/>
  </joint>
  <link name="wheel_left_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.0285"/>
      <inertia ixx="8.528625e-06" ixy="0" ixz="0" iyy="8.528625e-06" iyz="0" izz="1.551825e-05"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.033" length="0.018"/></geometry>
    </collision>
    <visual>
      <geometry><mesh filename="meshes/turtlebot3_waffle_pi_wheel.obj"/></geometry>
    </visual>
  </link>
  <gazebo reference="wheel_left_link">
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.1435 0.033" rpy="-1.5707963267949 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="3" velocity="7.87878787879"/>
  </joint>
  <link name="wheel_right_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.0285"/>
      <inertia ixx="8.528625e-06" ixy="0" ixz="0" iyy="8.528625e-06" iyz="0" izz="1.551825e-05"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.033" length="0.018"/></geometry>
    </collision>
    <visual>
      <geometry><mesh filename="meshes/turtlebot3_waffle_pi_wheel.obj"/></geometry>
    </visual>
  </link>
  <gazebo reference="wheel_right_link">
    <mu1>0.9</mu1>
    <mu2>0.9</mu2>
  </gazebo>
  <joint name="caster_0_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_0_link"/>
    <origin xyz="-0.177 0.064 0.005"/>
  </joint>
  <link name="caster_0_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="5e-08" ixy="0" ixz="0" iyy="5e-08" iyz="0" izz="5e-08"/>
    </inertial>
    <collision>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <visual>
      <geometry><sphere radius="0.005"/></geometry>
    </visual>
  </link>
  <joint name="caster_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_1_link"/>
    <origin xyz="-0.177 -0.064 0.005"/>
  </joint>
  <link name="caster_1_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="5e-08" ixy="0" ixz="0" iyy="5e-08" iyz="0" izz="5e-08"/>
    </inertial>
    <collision>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <visual>
      <geometry><sphere radius="0.005"/></geometry>
    </visual>
  </link>
  <joint name="lidar_link_joint" type="fixed">
    <parent link="base_link"/>
    <child link="lidar_link"/>
    <origin xyz="-0.064 0 0.122"/>
  </joint>
  <link name="lidar_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.114"/>
      <inertia ixx="4.7918e-05" ixy="0" ixz="0" iyy="4.7918e-05" iyz="0" izz="6.9825e-05"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.035" length="0.037"/></geometry>
    </collision>
  </link>
</robot>
