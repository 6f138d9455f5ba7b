<?xml version="1.0" encoding="utf-8"?>
<!--
  UR3-class 6-DOF arm of the can-picking simulation (seed 004), as URDF: the same numbers as
  models/ur3.yaml (see that file for where each number comes from), written for `gendyn ur3.urdf`.

  Kinematics: the seed's standard DH table (a, alpha, d per joint):
    shoulder_pan  0        90deg   0.1519
    shoulder_lift -0.2436  0       0
    elbow         -0.2132  0       0
    wrist_1       0        90deg   0.11235
    wrist_2       0        -90deg  0.08535
    wrist_3       0        0       0.0819
  URDF puts each joint axis (z here) through its child link's origin, so the URDF link frame i is
  DH frame i-1 turned by q_i (the way Universal Robots' own description does it): joint i's origin
  is Tz(d_{i-1}) Tx(a_{i-1}) Rx(alpha_{i-1}) (identity for the first), and the tool link tool0 sits
  at Tz(d_6) Tx(a_6) Rx(alpha_6), i.e. at DH frame 6 (the YAML model's tool frame).
  Inertials: mass and principal moments from the seed's inertial table, centres of mass from the
  UR3e table (in DH frame i); here the inertial origin is the COM in the URDF link frame,
  Tz(d_i) Tx(a_i) Rx(alpha_i) * com_i, with rpy = (alpha_i, 0, 0) so the inertia axes are DH
  frame i's axes, exactly as in the YAML.
  Limits: +-2 pi for every joint; velocity/effort as in ur3.yaml (2.11 rad/s and 330 N m for the
  pan joint, pi rad/s and 56 / 28 N m shoulder lift / elbow, 2 pi rad/s and 12 N m wrists).
  URDF has no gravity: gendyn uses [0, 0, -9.81], as in ur3.yaml. No friction (none in the seed).
-->
<robot name="ur3">
  <link name="base_link"/>
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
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
