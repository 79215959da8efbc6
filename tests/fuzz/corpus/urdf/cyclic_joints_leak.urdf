<?xml version="1.0"?>
<!-- UR5E: hand-expanded (no xacro needed) from urdf/ur.urdf.xacro + urdf/ur_macro.xacro + config/ur5e/*.yaml
     source: github.com/UniversalRobots/Universal_Robots_ROS2_Description, branch rolling, commit 2221ec0f720fb1af99339eb891639b499b62f1da
     defaults used: tf_prefix="", safety_limits=false, parent=world, origin 0. Kinematics = nominal default_kinematics.yaml
     (hash calib_12788084448423163542); a real robot has a factory calibration that differs slightly.
     license: BSD-3-Clause (see LICENSE). Collision meshes only (visual .dae omitted), paths relative to this file. -->
<robot name="ur5e">
  <link name="world"/>
  <link name="base_link">
  </link>
  <link name="base_link_inertia">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
      <geometry><mesh filename="meshes/collision/base.stl"/></geometry>
    </collision>
    <inertial>
      <mass value="4.0"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <inertia ixx="0.00443333156" ixy="0.0" ixz="0.0" iyy="0.00443333156" iyz="0.0" izz="0.0072"/>
    </inertial>
  </link>
  <link name="shoulder_link">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
      <geometry><mesh filename="meshes/collision/shoulder.stl"/></geometry>
    </collision>
    <inertial>
      <mass value="3.761"/>
      <origin xyz="0.0 -0.00193 -0.02561" rpy="0.0 0.0 0.0"/>
      <inertia ixx="0.010267499999999999" ixy="0.0" ixz="0.0" iyy="0.010267499999999999" iyz="0.0" izz="0.00666"/>
    </inertial>
  </link>
  <link name="upper_arm_link">
    <collision>
      <origin xyz="0 0 0.138" rpy="1.5707963267948966 0 -1.5707963267948966"/>
      <geometry><mesh filename="meshes/collision/upperarm.stl"/></geometry>
    </collision>
    <inertial>
      <mass value="8.058"/>
      <origin xyz="-0.2125 0.0 0.11336" rpy="0.0 1.570796326794897 0.0"/>
      <inertia ixx="0.13388583541666665" ixy="0.0" ixz="0.0" iyy="0.13388583541666665" iyz="0.0" izz="0.0151074"/>
    </inertial>
  </link>
  <link name="forearm_link">
    <collision>
      <origin xyz="0 0 0.007" rpy="1.5707963267948966 0 -1.5707963267948966"/>
      <geometry><mesh filename="meshes/collision/forearm.stl"/></geometry>
    </collision>
    <inertial>
      <mass value="2.846"/>
      <origin xyz="-0.2422 0.0 0.0265" rpy="0.0 1.570796326794897 0.0"/>
      <inertia ixx="0.03120936758333333" ixy="0.0" ixz="0.0" iyy="0.03120936758333333" iyz="0.0" izz="0.004095"/>
    </inertial>
  </link>
  <link name="wrist_1_link">
    <collision>
      <origin xyz="0 0 -0.127" rpy="1.5707963267948966 0 0"/>
      <geometry><mesh filename="meshes/collision/wrist1.stl"/></geometry>
    </collision>
    <inertial>
      <mass value="1.37"/>
      <origin xyz="0.0 -0.01634 -0.0018" rpy="0.0 0.0 0.0"/>
      <inertia ixx="0.0025599" ixy="0.0" ixz="0.0" iyy="0.0025599" iyz="0.0" izz="0.0021942"/>
    </inertial>
  </link>
  <link name="wrist_2_link">
    <collision>
      <origin xyz="0 0 -0.0997" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/collision/wrist2.stl"/></geometry>
    </collision>
    <inertial>
      <mass value="1.3"/>
      <origin xyz="0.0 0.01634 -0.0018" rpy="0.0 0.0 0.0"/>
      <inertia ixx="0.0025599" ixy="0.0" ixz="0.0" iyy="0.0025599" iyz="0.0" izz="0.0021942"/>
    </inertial>
  </link>
  <link name="wrist_3_link">
    <collision>
      <origin xyz="0 0 -0.0989" rpy="1.5707963267948966 0 0"/>
      <geometry><mesh filename="meshes/collision/wrist3.stl"/></geometry>
    </collision>
    <inertial>
      <mass value="0.365"/>
      <origin xyz="0.0 0.0 -0.001159" rpy="0.0 0.0 0.0"/>
      <inertia ixx="9.890414008333333e-05" ixy="0.0" ixz="0.0" iyy="9.890414008333333e-05" iyz="0.0" izz="0.0001321171875"/>
    </inertial>
  </link>
  <link name="ft_frame"/>
  <link name="base"/>
  <link name="flange"/>
  <link name="tool0"/>
  <joint name="base_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="ba(se_link-base_link_inertia" type="fixed">
    <parent link="base_link"/>
    <child link="base_link_inertia"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link_inertia"/>
    <child link="shoulder_link"/>
    <origin xyz="0.0 0.0 0.1625" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="1.570796327 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.3922 0.0 0.1333" rpy="0.0 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0.0 -0.0997 -2.044881182297852e-11" rpy="1.570796327 0.0 0.0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_3_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0.0 0.0996 -2.042830148012698e-11" rpy="1.570796326589793 3.141592653589793 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28.0" velocity="3.141592653589793"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_3_link-ft_frame" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="ft_frame"/>
    <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
  </joint>
  <joint name="base_link-base_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>
  <joint name="wrist_3-flange" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 -1.5707963267948966"/>
  </joint>
  <joint name="flange-tool0" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
  </joint>
</robot>
