<?xml version="1.0" encoding="utf-8"?>
<!--
  gendyn's shipped dual-arm torso (issue 16): two UR3-class arms on a torso that turns about a
  vertical waist joint on a fixed pedestal, a kinematic tree of 13 joints whose two arms branch at
  the torso. Each arm is models/ur3.urdf (the UR3 numbers of seed 004 and Universal Robots'
  published tables; that file says where each comes from), its names prefixed left_ and right_.
  The torso is ours, for the example: a 12 kg box 0.25 x 0.40 x 0.50 m, centre of mass 0.25 m above
  the waist; the arms' bases 0.40 m above the waist and 0.20 m to each side, each turned 90 degrees
  about the torso's x axis so the arm's first axis points sideways (as on a dual-arm torso), and the
  pedestal 0.8 m high. Load it with the tree kept (models/dual_ur3.yaml).
-->
<robot name="dual_ur3">
  <link name="pedestal"/>
  <joint name="waist" type="revolute">
    <parent link="pedestal"/>
    <child link="torso"/>
    <origin xyz="0 0 0.8" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="150" velocity="1.5"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="12"/>
      <inertia ixx="0.41" ixy="0" ixz="0" iyy="0.3125" iyz="0" izz="0.2225"/>
    </inertial>
  </link>
  <joint name="left_shoulder_pan" type="revolute">
    <parent link="torso"/>
    <child link="left_shoulder"/>
    <origin xyz="0 0.2 0.4" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="330" velocity="2.11"/>
  </joint>
  <link name="left_shoulder">
    <inertial>
      <origin xyz="0 0 0.1319" rpy="1.5707963267948966 0 0"/>
      <mass value="1.98"/>
      <inertia ixx="0.2837" ixy="0" ixz="0" iyy="0.2837" iyz="0" izz="0.5569"/>
    </inertial>
  </link>
  <joint name="left_shoulder_lift" type="revolute">
    <parent link="left_shoulder"/>
    <child link="left_upper_arm"/>
    <origin xyz="0 0 0.1519" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.141592653589793"/>
  </joint>
  <link name="left_upper_arm">
    <inertial>
      <origin xyz="-0.1136 0 0.1157" rpy="0 0 0"/>
      <mass value="3.4445"/>
      <inertia ixx="0.5015" ixy="0" ixz="0" iyy="0.5015" iyz="0" izz="0.9689"/>
    </inertial>
  </link>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper_arm"/>
    <child link="left_forearm"/>
    <origin xyz="-0.2436 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <link name="left_forearm">
    <inertial>
      <origin xyz="-0.1632 0 0.0238" rpy="0 0 0"/>
      <mass value="1.437"/>
      <inertia ixx="0.2075" ixy="0" ixz="0" iyy="0.2075" iyz="0" izz="0.2075"/>
    </inertial>
  </link>
  <joint name="left_wrist_1" type="revolute">
    <parent link="left_forearm"/>
    <child link="left_wrist_1"/>
    <origin xyz="-0.2132 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
  </joint>
  <link name="left_wrist_1">
    <inertial>
      <origin xyz="0 -0.01 0.11235" rpy="1.5707963267948966 0 0"/>
      <mass value="0.871"/>
      <inertia ixx="0.1235" ixy="0" ixz="0" iyy="0.1235" iyz="0" izz="0.1235"/>
    </inertial>
  </link>
  <joint name="left_wrist_2" type="revolute">
    <parent link="left_wrist_1"/>
    <child link="left_wrist_2"/>
    <origin xyz="0 0 0.11235" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
  </joint>
  <link name="left_wrist_2">
    <inertial>
      <origin xyz="0 0.01 0.08535" rpy="-1.5707963267948966 0 0"/>
      <mass value="0.805"/>
      <inertia ixx="0.1145" ixy="0" ixz="0" iyy="0.1145" iyz="0" izz="0.1142"/>
    </inertial>
  </link>
  <joint name="left_wrist_3" type="revolute">
    <parent link="left_wrist_2"/>
    <child link="left_wrist_3"/>
    <origin xyz="0 0 0.08535" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
  </joint>
  <link name="left_wrist_3">
    <inertial>
      <origin xyz="0 0 0.0619" rpy="0 0 0"/>
      <mass value="0.261"/>
      <inertia ixx="0.0067" ixy="0" ixz="0" iyy="0.0067" iyz="0" izz="0.0067"/>
    </inertial>
  </link>
  <joint name="left_tool0_fixed_joint" type="fixed">
    <parent link="left_wrist_3"/>
    <child link="left_tool0"/>
    <origin xyz="0 0 0.0819" rpy="0 0 0"/>
  </joint>
  <link name="left_tool0"/>
  <joint name="right_shoulder_pan" type="revolute">
    <parent link="torso"/>
    <child link="right_shoulder"/>
    <origin xyz="0 -0.2 0.4" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="330" velocity="2.11"/>
  </joint>
  <link name="right_shoulder">
    <inertial>
      <origin xyz="0 0 0.1319" rpy="1.5707963267948966 0 0"/>
      <mass value="1.98"/>
      <inertia ixx="0.2837" ixy="0" ixz="0" iyy="0.2837" iyz="0" izz="0.5569"/>
    </inertial>
  </link>
  <joint name="right_shoulder_lift" type="revolute">
    <parent link="right_shoulder"/>
    <child link="right_upper_arm"/>
    <origin xyz="0 0 0.1519" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.141592653589793"/>
  </joint>
  <link name="right_upper_arm">
    <inertial>
      <origin xyz="-0.1136 0 0.1157" rpy="0 0 0"/>
      <mass value="3.4445"/>
      <inertia ixx="0.5015" ixy="0" ixz="0" iyy="0.5015" iyz="0" izz="0.9689"/>
    </inertial>
  </link>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper_arm"/>
    <child link="right_forearm"/>
    <origin xyz="-0.2436 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <link name="right_forearm">
    <inertial>
      <origin xyz="-0.1632 0 0.0238" rpy="0 0 0"/>
      <mass value="1.437"/>
      <inertia ixx="0.2075" ixy="0" ixz="0" iyy="0.2075" iyz="0" izz="0.2075"/>
    </inertial>
  </link>
  <joint name="right_wrist_1" type="revolute">
    <parent link="right_forearm"/>
    <child link="right_wrist_1"/>
    <origin xyz="-0.2132 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
  </joint>
  <link name="right_wrist_1">
    <inertial>
      <origin xyz="0 -0.01 0.11235" rpy="1.5707963267948966 0 0"/>
      <mass value="0.871"/>
      <inertia ixx="0.1235" ixy="0" ixz="0" iyy="0.1235" iyz="0" izz="0.1235"/>
    </inertial>
  </link>
  <joint name="right_wrist_2" type="revolute">
    <parent link="right_wrist_1"/>
    <child link="right_wrist_2"/>
    <origin xyz="0 0 0.11235" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
  </joint>
  <link name="right_wrist_2">
    <inertial>
      <origin xyz="0 0.01 0.08535" rpy="-1.5707963267948966 0 0"/>
      <mass value="0.805"/>
      <inertia ixx="0.1145" ixy="0" ixz="0" iyy="0.1145" iyz="0" izz="0.1142"/>
    </inertial>
  </link>
  <joint name="right_wrist_3" type="revolute">
    <parent link="right_wrist_2"/>
    <child link="right_wrist_3"/>
    <origin xyz="0 0 0.08535" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="12" velocity="6.283185307179586"/>
  </joint>
  <link name="right_wrist_3">
    <inertial>
      <origin xyz="0 0 0.0619" rpy="0 0 0"/>
      <mass value="0.261"/>
      <inertia ixx="0.0067" ixy="0" ixz="0" iyy="0.0067" iyz="0" izz="0.0067"/>
    </inertial>
  </link>
  <joint name="right_tool0_fixed_joint" type="fixed">
    <parent link="right_wrist_3"/>
    <child link="right_tool0"/>
    <origin xyz="0 0 0.0819" rpy="0 0 0"/>
  </joint>
  <link name="right_tool0"/>
</robot>
