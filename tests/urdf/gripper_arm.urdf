<?xml version="1.0"?>
<!-- Written for gendyn's tests, feature by feature: a robot name that is not a C++ identifier, a
     60 degree twist, a joint name with '-', a camera fixed to the middle of the chain, an off-chain
     subtree with mass (a sensor on a pan joint, locked), a hand with two mimic fingers, several
     frames fixed to the last link (flange, tool0, a TCP at exactly 90 degrees pitch and a marker
     near it), 11-digit right angles and one angle of 1.5708 written with 5 digits. Masses and
     inertias: solid boxes and cylinders of a 3 kg desktop arm. -->
<robot name="3dof gripper-arm">
  <link name="base_link">
    <inertial><mass value="2.0"/><origin xyz="0 0 0.03"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.006"/></inertial>
  </link>
  <joint name="base_yaw" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="40" velocity="2.0"/>
    <dynamics damping="0.2" friction="0.1"/>
  </joint>
  <link name="link1">
    <inertial><mass value="1.2"/><origin xyz="0 0.01 0.04" rpy="0.1 0 0"/>
      <inertia ixx="0.0021" ixy="0.0001" ixz="0" iyy="0.0019" iyz="0.00005" izz="0.0012"/></inertial>
  </link>
  <joint name="sensor_pan" type="revolute">
    <parent link="link1"/>
    <child link="sensor_mount"/>
    <origin xyz="0.05 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="sensor_mount">
    <inertial><mass value="0.3"/><origin xyz="0.02 0 0.01"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/></inertial>
  </link>
  <joint name="sensor_fixed" type="fixed">
    <parent link="sensor_mount"/>
    <child link="sensor_optical"/>
    <origin xyz="0.03 0 0" rpy="-1.57079632679 0 -1.57079632679"/>
  </joint>
  <link name="sensor_optical"/>
  <joint name="shoulder" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0.04 0.08" rpy="1.0471975512 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="2.0"/>
  </joint>
  <link name="link2">
    <inertial><mass value="1.0"/><origin xyz="0 0 0.15"/>
      <inertia ixx="0.0078" ixy="0" ixz="0.0002" iyy="0.0079" iyz="0" izz="0.0006"/></inertial>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="link2"/>
    <child link="camera_link"/>
    <origin xyz="0.03 0 0.2" rpy="0 1.5708 0.3"/>
  </joint>
  <link name="camera_link">
    <inertial><mass value="0.1"/><origin xyz="0 0 0"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00002"/></inertial>
  </link>
  <joint name="elbow-joint" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.3" rpy="0 -1.57079632679 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3.0"/>
  </joint>
  <link name="link3">
    <inertial><mass value="0.6"/><origin xyz="0.1 0 0"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0024" iyz="0" izz="0.0024"/></inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link3"/>
    <child link="flange"/>
    <origin xyz="0.25 0 0" rpy="0 1.57079632679 0"/>
  </joint>
  <link name="flange"/>
  <joint name="tool0_joint" type="fixed">
    <parent link="flange"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 3.14159265359"/>
  </joint>
  <link name="tool0"/>
  <joint name="hand_joint" type="fixed">
    <parent link="flange"/>
    <child link="hand"/>
    <origin xyz="0 0 0.01" rpy="0 0 -0.785398163397"/>
  </joint>
  <link name="hand">
    <inertial><mass value="0.4"/><origin xyz="0 0 0.03"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/></inertial>
  </link>
  <joint name="tcp_joint" type="fixed">
    <parent link="hand"/>
    <child link="hand_tcp"/>
    <origin xyz="0 0 0.09" rpy="0.4 1.5707963267948966 -0.2"/>
  </joint>
  <link name="hand_tcp"/>
  <joint name="marker_joint" type="fixed">
    <parent link="hand"/>
    <child link="marker"/>
    <origin xyz="0.02 0.01 0.05" rpy="0.3 -1.5707963 0.1"/>
  </joint>
  <link name="marker"/>
  <joint name="finger_joint1" type="prismatic">
    <parent link="hand"/>
    <child link="left_finger"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="left_finger">
    <inertial><mass value="0.05"/><origin xyz="0 0.01 0.02"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000005"/></inertial>
  </link>
  <joint name="finger_joint2" type="prismatic">
    <parent link="hand"/>
    <child link="right_finger"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="finger_joint1"/>
  </joint>
  <link name="right_finger">
    <inertial><mass value="0.05"/><origin xyz="0 -0.01 0.02"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.00001" iyz="0" izz="0.000005"/></inertial>
  </link>
</robot>
