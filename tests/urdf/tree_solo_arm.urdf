<?xml version="1.0"?>
<!-- Written for gendyn's tree-mode tests (tests/test_urdf_tree.cpp): a fixed-base quadruped torso
     with its two front legs and a small arm with a parallel gripper on its back; 10 moving joints
     on three branches from the base, the gripper branching again at the hand.
     Leg geometry after the ODRI Solo-12 (open_robot_actuator_hardware, quadruped_robot_12dof_v1):
     base to HAA 214.1 mm / 87.5 mm, HAA to HFE 19.5 mm / 14 mm, 160 mm thigh and shank, the
     knee 37.45 mm and the foot 8 mm off the leg plane; base inertia as in its URDF, leg masses and
     inertias approximately its values. The arm is not Solo's: a 2-dof arm with a camera, a hand and
     two prismatic fingers, the right one a mimic of the left.
     For the tests: the arm is written first (file order differs from urdfdom's by-name order),
     fixed joints inside branches (a motor housing with mass, a mount between the FL hip's two
     joints, feet, a hand with mass, a TCP), non-trivial origin rpy and rotated inertial frames,
     11-digit right angles. -->
<robot name="solo_arm">
  <link name="base_link">
    <inertial><mass value="1.16115091"/><origin xyz="0 0 0"/>
      <inertia ixx="0.00578574" ixy="0" ixz="0" iyy="0.01938108" iyz="0" izz="0.02476124"/></inertial>
  </link>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="0.01 0 0.03" rpy="0 0 1.57079632679"/>
  </joint>
  <link name="imu_link"/>

  <!-- The arm -->
  <joint name="arm_yaw" type="revolute">
    <parent link="base_link"/>
    <child link="arm_link1"/>
    <origin xyz="-0.15 0 0.05" rpy="0 0 0.4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="5" velocity="4"/>
  </joint>
  <link name="arm_link1">
    <inertial><mass value="0.3"/><origin xyz="0 0 0.04" rpy="0.1 0 0"/>
      <inertia ixx="0.0004" ixy="0.00001" ixz="0" iyy="0.00038" iyz="0.00002" izz="0.0002"/></inertial>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="arm_link1"/>
    <child link="camera_link"/>
    <origin xyz="0.03 0 0.06" rpy="-1.57079632679 0 -1.57079632679"/>
  </joint>
  <link name="camera_link">
    <inertial><mass value="0.04"/><origin xyz="0.01 0 0"/>
      <inertia ixx="0.000004" ixy="0" ixz="0" iyy="0.000005" iyz="0" izz="0.000005"/></inertial>
  </link>
  <joint name="arm_pitch" type="revolute">
    <parent link="arm_link1"/>
    <child link="arm_link2"/>
    <origin xyz="0 0 0.08" rpy="1.57079632679 0 0.25"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="5" velocity="4"/>
  </joint>
  <link name="arm_link2">
    <inertial><mass value="0.25"/><origin xyz="0.1 0 0" rpy="0 0.3 0"/>
      <inertia ixx="0.00005" ixy="0" ixz="0" iyy="0.0009" iyz="0" izz="0.0009"/></inertial>
  </link>
  <joint name="hand_joint" type="fixed">
    <parent link="arm_link2"/>
    <child link="hand"/>
    <origin xyz="0.2 0 0" rpy="0.1 0.2 0.3"/>
  </joint>
  <link name="hand">
    <inertial><mass value="0.2"/><origin xyz="0.02 0.001 0" rpy="0 0 0.5"/>
      <inertia ixx="0.00008" ixy="0.000002" ixz="0" iyy="0.0001" iyz="0" izz="0.00009"/></inertial>
  </link>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="hand"/>
    <child link="finger_left"/>
    <origin xyz="0.05 0.01 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.03" effort="10" velocity="0.1"/>
  </joint>
  <link name="finger_left">
    <inertial><mass value="0.02"/><origin xyz="0.015 0 0"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000002" iyz="0" izz="0.000002"/></inertial>
  </link>
  <joint name="tcp_joint" type="fixed">
    <parent link="hand"/>
    <child link="tool0"/>
    <origin xyz="0.08 0 0" rpy="0 1.57079632679 0"/>
  </joint>
  <link name="tool0"/>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="hand"/>
    <child link="finger_right"/>
    <origin xyz="0.05 -0.01 0" rpy="0 0 3.14159265359"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.03" effort="10" velocity="0.1"/>
    <mimic joint="finger_left_joint" multiplier="1" offset="0.002"/>
  </joint>
  <link name="finger_right">
    <inertial><mass value="0.02"/><origin xyz="0.015 0 0"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000002" iyz="0" izz="0.000002"/></inertial>
  </link>
  <joint name="finger_right_tip_joint" type="fixed">
    <parent link="finger_right"/>
    <child link="finger_right_tip"/>
    <origin xyz="0.03 0 0"/>
  </joint>
  <link name="finger_right_tip"/>

  <!-- Front left leg -->
  <joint name="FL_HAA" type="revolute">
    <parent link="base_link"/>
    <child link="FL_SHOULDER"/>
    <origin xyz="0.2141 0.0875 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="2.7" velocity="30"/>
  </joint>
  <link name="FL_SHOULDER">
    <inertial><mass value="0.14199"/><origin xyz="-0.0781 0.01 0"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00016" iyz="0" izz="0.00016"/></inertial>
  </link>
  <joint name="FL_motor_joint" type="fixed">
    <parent link="FL_SHOULDER"/>
    <child link="FL_motor"/>
    <origin xyz="-0.05 0.005 0.01" rpy="0.3 -0.2 0.5"/>
  </joint>
  <link name="FL_motor">
    <inertial><mass value="0.05"/><origin xyz="0.002 0 0.001" rpy="0.2 0.1 0"/>
      <inertia ixx="0.000012" ixy="0" ixz="0" iyy="0.000012" iyz="0" izz="0.00002"/></inertial>
  </link>
  <joint name="FL_mount_joint" type="fixed">
    <parent link="FL_SHOULDER"/>
    <child link="FL_hfe_mount"/>
    <origin xyz="-0.0195 0.014 0" rpy="0 0 0.2"/>
  </joint>
  <link name="FL_hfe_mount">
    <inertial><mass value="0.01"/><origin xyz="0 0.005 0"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000001"/></inertial>
  </link>
  <joint name="FL_HFE" type="revolute">
    <parent link="FL_hfe_mount"/>
    <child link="FL_UPPER_LEG"/>
    <origin xyz="0 0 0" rpy="0.1 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="2.7" velocity="30"/>
  </joint>
  <link name="FL_UPPER_LEG">
    <inertial><mass value="0.14853845"/><origin xyz="0.00001377 0.01935853 -0.078707"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0.00000001" iyy="0.00041193" iyz="0.00004671" izz="0.00003024"/></inertial>
  </link>
  <joint name="FL_KFE" type="revolute">
    <parent link="FL_UPPER_LEG"/>
    <child link="FL_LOWER_LEG"/>
    <origin xyz="0 0.03745 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="2.7" velocity="30"/>
  </joint>
  <link name="FL_LOWER_LEG">
    <inertial><mass value="0.03070001"/><origin xyz="0 0.00787644 -0.08928215"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="0.00000305" izz="0.00000216"/></inertial>
  </link>
  <joint name="FL_ANKLE" type="fixed">
    <parent link="FL_LOWER_LEG"/>
    <child link="FL_FOOT"/>
    <origin xyz="0 0.008 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="FL_FOOT">
    <inertial><mass value="0.00693606"/><origin xyz="0 0 0.00035767"/>
      <inertia ixx="0.00000034" ixy="0" ixz="0" iyy="0.00000034" iyz="0" izz="0.00000033"/></inertial>
  </link>

  <!-- Front right leg (mirrored, no mount) -->
  <joint name="FR_HAA" type="revolute">
    <parent link="base_link"/>
    <child link="FR_SHOULDER"/>
    <origin xyz="0.2141 -0.0875 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="1.2" effort="2.7" velocity="30"/>
  </joint>
  <link name="FR_SHOULDER">
    <inertial><mass value="0.14199"/><origin xyz="-0.0781 -0.01 0"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00016" iyz="0" izz="0.00016"/></inertial>
  </link>
  <joint name="FR_HFE" type="revolute">
    <parent link="FR_SHOULDER"/>
    <child link="FR_UPPER_LEG"/>
    <origin xyz="-0.0195 -0.014 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="2.7" velocity="30"/>
  </joint>
  <link name="FR_UPPER_LEG">
    <inertial><mass value="0.14853845"/><origin xyz="-0.00001377 -0.01935853 -0.078707"/>
      <inertia ixx="0.00041107" ixy="0" ixz="-0.00000001" iyy="0.00041193" iyz="-0.00004671" izz="0.00003024"/></inertial>
  </link>
  <joint name="FR_KFE" type="revolute">
    <parent link="FR_UPPER_LEG"/>
    <child link="FR_LOWER_LEG"/>
    <origin xyz="0 -0.03745 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="2.7" velocity="30"/>
  </joint>
  <link name="FR_LOWER_LEG">
    <inertial><mass value="0.03070001"/><origin xyz="0 -0.00787644 -0.08928215"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="-0.00000305" izz="0.00000216"/></inertial>
  </link>
  <joint name="FR_ANKLE" type="fixed">
    <parent link="FR_LOWER_LEG"/>
    <child link="FR_FOOT"/>
    <origin xyz="0 -0.008 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="FR_FOOT">
    <inertial><mass value="0.00693606"/><origin xyz="0 0 0.00035767"/>
      <inertia ixx="0.00000034" ixy="0" ixz="0" iyy="0.00000034" iyz="0" izz="0.00000033"/></inertial>
  </link>
</robot>
