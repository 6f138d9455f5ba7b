<?xml version="1.0" encoding="utf-8"?>
<!--
  gendyn's shipped mobile manipulator (issue 16): a UR3-class arm (models/ur3.urdf, the numbers of
  seed 004 and Universal Robots' published tables) on an omnidirectional mobile base that moves in
  the plane. The base is ours, for the example: a 60 kg box 0.70 x 0.50 x 0.30 m, its centre of
  mass 0.15 m up, the arm mounted 0.20 m ahead of the centre on the top plate (0.30 m). A URDF does
  not say how its root moves: models/mobile_ur3.yaml loads it with base: planar (the joints
  base_x, base_y and base_yaw before the arm's), the mobile base's three coordinates.
-->
<robot name="mobile_ur3">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="60"/>
      <inertia ixx="1.7" ixy="0" ixz="0" iyy="2.9" iyz="0" izz="3.7"/>
    </inertial>
  </link>
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder"/>
    <origin xyz="0.2 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="330" velocity="2.11"/>
  </joint>
  <link name="shoulder">
    <inertial>
      <origin xyz="0 0 0.1319" rpy="1.5707963267948966 0 0"/>
      <mass value="1.98"/>
      <inertia ixx="0.2837" ixy="0" ixz="0" iyy="0.2837" iyz="0" izz="0.5569"/>
    </inertial>
  </link>
  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.1519" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.141592653589793"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="-0.1136 0 0.1157" rpy="0 0 0"/>
      <mass value="3.4445"/>
      <inertia ixx="0.5015" ixy="0" ixz="0" iyy="0.5015" iyz="0" izz="0.9689"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="-0.2436 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="-0.1632 0 0.0238" rpy="0 0 0"/>
      <mass value="1.437"/>
      <inertia ixx="0.2075" ixy="0" ixz="0" iyy="0.2075" iyz="0" izz="0.2075"/>
    </inertial>
  </link>
  <joint name="wrist_1" type="revolute">
    <parent link="forearm"/>
    <child link="wrist_1"/>
    <origin xyz="-0.2132 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
  </joint>
  <link name="wrist_1">
    <inertial>
      <origin xyz="0 -0.01 0.11235" rpy="1.5707963267948966 0 0"/>
      <mass value="0.871"/>
      <inertia ixx="0.1235" ixy="0" ixz="0" iyy="0.1235" iyz="0" izz="0.1235"/>
    </inertial>
  </link>
  <joint name="wrist_2" type="revolute">
    <parent link="wrist_1"/>
    <child link="wrist_2"/>
    <origin xyz="0 0 0.11235" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
  </joint>
  <link name="wrist_2">
    <inertial>
      <origin xyz="0 0.01 0.08535" rpy="-1.5707963267948966 0 0"/>
      <mass value="0.805"/>
      <inertia ixx="0.1145" ixy="0" ixz="0" iyy="0.1145" iyz="0" izz="0.1142"/>
    </inertial>
  </link>
  <joint name="wrist_3" type="revolute">
    <parent link="wrist_2"/>
    <child link="wrist_3"/>
    <origin xyz="0 0 0.08535" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
  </joint>
  <link name="wrist_3">
    <inertial>
      <origin xyz="0 0 0.0619" rpy="0 0 0"/>
      <mass value="0.261"/>
      <inertia ixx="0.0067" ixy="0" ixz="0" iyy="0.0067" iyz="0" izz="0.0067"/>
    </inertial>
  </link>
  <joint name="tool0_fixed_joint" type="fixed">
    <parent link="wrist_3"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0819" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
