<?xml version="1.0"?>
<!-- The humanoid of bench_floating (issue 16): PAL Robotics' TALOS, a 1.75 m, ~90 kg biped, with its
     30 moving joints on a free-flying pelvis (base_link): two legs of 6 (hip yaw, roll, pitch; knee;
     ankle pitch, roll), a torso of 2 (yaw, pitch), a head of 2 (pitch, yaw) and two arms of 7.
     Written for gendyn from the published numbers of TALOS's description as distributed in
     Gepetto/example-robot-data (robots/talos_data/robots/talos_reduced.urdf): joint origins, axes,
     limits (position, effort, velocity), link masses, centres of mass and inertias.
     Simplified: each gripper is locked and is one rigid body with its base's mass and inertia (the
     fingers and the actuated gripper joint, 0.57 kg a side, are left out); the wrist force/torque
     sensors, the IMU and the head camera links (0.45 kg together, the
     sensors' given without inertia) are left out, so the robot is 88.7 kg of the published 90.3;
     the soles are massless frames 107 mm below the ankles. No meshes: no kernel reads them. Load
     it with every branch and the floating base (bench/humanoid/humanoid.yaml). -->
<robot name="humanoid">
  <link name="base_link">
    <inertial><origin xyz="-0.08222 0.00838 -0.07261" rpy="0 0 0"/><mass value="13.5381"/>
      <inertia ixx="0.06989" ixy="-0.000117" ixz="0.00023" iyy="0.039982" iyz="-0.001325" izz="0.082345"/></inertial>
  </link>

  <!-- left leg: hip yaw, roll, pitch; knee; ankle pitch, roll -->
  <joint name="leg_left_1_joint" type="revolute">
    <parent link="base_link"/>
    <child link="leg_left_1_link"/>
    <origin xyz="-0.02 0.085 -0.27105" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.349065850399" upper="1.57079632679" effort="100" velocity="3.87"/>
  </joint>
  <link name="leg_left_1_link">
    <inertial><origin xyz="0.0232 -0.00009 0.04949" rpy="0 0 0"/><mass value="1.88569"/>
      <inertia ixx="0.003848" ixy="0.000032" ixz="-0.000826" iyy="0.005994" iyz="0.000078" izz="0.003222"/></inertial>
  </link>
  <joint name="leg_left_2_joint" type="revolute">
    <parent link="leg_left_1_link"/>
    <child link="leg_left_2_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5236" upper="0.5236" effort="160" velocity="5.8"/>
  </joint>
  <link name="leg_left_2_link">
    <inertial><origin xyz="0.01583 -0.00021 0.00619" rpy="0 0 0"/><mass value="2.37607"/>
      <inertia ixx="0.003421" ixy="-0.000113" ixz="-0.000225" iyy="0.004024" iyz="-0.000031" izz="0.004164"/></inertial>
  </link>
  <joint name="leg_left_3_joint" type="revolute">
    <parent link="leg_left_2_link"/>
    <child link="leg_left_3_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.095" upper="0.7" effort="160" velocity="5.8"/>
  </joint>
  <link name="leg_left_3_link">
    <inertial><origin xyz="0.00658 0.06563 -0.17278" rpy="0 0 0"/><mass value="6.82734"/>
      <inertia ixx="0.123906" ixy="-0.000412" ixz="-0.002059" iyy="0.108447" iyz="0.016725" izz="0.027812"/></inertial>
  </link>
  <joint name="leg_left_4_joint" type="revolute">
    <parent link="leg_left_3_link"/>
    <child link="leg_left_4_link"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.618" effort="300" velocity="7"/>
  </joint>
  <link name="leg_left_4_link">
    <inertial><origin xyz="0.0152 0.02331 -0.12063" rpy="0 0 0"/><mass value="3.63668"/>
      <inertia ixx="0.035315" ixy="0.000029" ixz="-0.000166" iyy="0.029336" iyz="-0.001305" izz="0.01174"/></inertial>
  </link>
  <joint name="leg_left_5_joint" type="revolute">
    <parent link="leg_left_4_link"/>
    <child link="leg_left_5_link"/>
    <origin xyz="0 0 -0.325" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.309" upper="0.768" effort="160" velocity="5.8"/>
  </joint>
  <link name="leg_left_5_link">
    <inertial><origin xyz="-0.01106 0.04708 0.05271" rpy="0 0 0"/><mass value="1.24433"/>
      <inertia ixx="0.011487" ixy="-0.000686" ixz="-0.000526" iyy="0.009526" iyz="0.002633" izz="0.003908"/></inertial>
  </link>
  <joint name="leg_left_6_joint" type="revolute">
    <parent link="leg_left_5_link"/>
    <child link="leg_left_6_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5236" upper="0.5236" effort="100" velocity="4.8"/>
  </joint>
  <link name="leg_left_6_link">
    <inertial><origin xyz="-0.02087 -0.00019 -0.06059" rpy="0 0 0"/><mass value="1.59457"/>
      <inertia ixx="0.003838" ixy="0.000016" ixz="-0.001041" iyy="0.006572" iyz="-0.000017" izz="0.005044"/></inertial>
  </link>
  <joint name="leg_left_sole_joint" type="fixed">
    <parent link="leg_left_6_link"/>
    <child link="left_sole_link"/>
    <origin xyz="0 0 -0.107" rpy="0 0 0"/>
  </joint>
  <link name="left_sole_link"/>

  <!-- right leg: hip yaw, roll, pitch; knee; ankle pitch, roll -->
  <joint name="leg_right_1_joint" type="revolute">
    <parent link="base_link"/>
    <child link="leg_right_1_link"/>
    <origin xyz="-0.02 -0.085 -0.27105" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="0.349065850399" effort="100" velocity="3.87"/>
  </joint>
  <link name="leg_right_1_link">
    <inertial><origin xyz="0.0232 -0.00009 0.04949" rpy="0 0 0"/><mass value="1.88569"/>
      <inertia ixx="0.003848" ixy="0.000032" ixz="-0.000826" iyy="0.005994" iyz="0.000078" izz="0.003222"/></inertial>
  </link>
  <joint name="leg_right_2_joint" type="revolute">
    <parent link="leg_right_1_link"/>
    <child link="leg_right_2_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5236" upper="0.5236" effort="160" velocity="5.8"/>
  </joint>
  <link name="leg_right_2_link">
    <inertial><origin xyz="0.01583 -0.00021 0.00619" rpy="0 0 0"/><mass value="2.37607"/>
      <inertia ixx="0.003421" ixy="-0.000113" ixz="-0.000225" iyy="0.004024" iyz="-0.000031" izz="0.004164"/></inertial>
  </link>
  <joint name="leg_right_3_joint" type="revolute">
    <parent link="leg_right_2_link"/>
    <child link="leg_right_3_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.095" upper="0.7" effort="160" velocity="5.8"/>
  </joint>
  <link name="leg_right_3_link">
    <inertial><origin xyz="0.00658 -0.06563 -0.17278" rpy="0 0 0"/><mass value="6.82734"/>
      <inertia ixx="0.123906" ixy="0.000412" ixz="-0.002059" iyy="0.108447" iyz="-0.016725" izz="0.027812"/></inertial>
  </link>
  <joint name="leg_right_4_joint" type="revolute">
    <parent link="leg_right_3_link"/>
    <child link="leg_right_4_link"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.618" effort="300" velocity="7"/>
  </joint>
  <link name="leg_right_4_link">
    <inertial><origin xyz="0.0152 -0.02331 -0.12063" rpy="0 0 0"/><mass value="3.63668"/>
      <inertia ixx="0.035315" ixy="-0.000029" ixz="-0.000166" iyy="0.029336" iyz="0.001305" izz="0.01174"/></inertial>
  </link>
  <joint name="leg_right_5_joint" type="revolute">
    <parent link="leg_right_4_link"/>
    <child link="leg_right_5_link"/>
    <origin xyz="0 0 -0.325" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.309" upper="0.768" effort="160" velocity="5.8"/>
  </joint>
  <link name="leg_right_5_link">
    <inertial><origin xyz="-0.01106 -0.04708 0.05271" rpy="0 0 0"/><mass value="1.24433"/>
      <inertia ixx="0.011487" ixy="0.000686" ixz="-0.000526" iyy="0.009526" iyz="-0.002633" izz="0.003908"/></inertial>
  </link>
  <joint name="leg_right_6_joint" type="revolute">
    <parent link="leg_right_5_link"/>
    <child link="leg_right_6_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5236" upper="0.5236" effort="100" velocity="4.8"/>
  </joint>
  <link name="leg_right_6_link">
    <inertial><origin xyz="-0.02087 -0.00019 -0.06059" rpy="0 0 0"/><mass value="1.59457"/>
      <inertia ixx="0.003838" ixy="0.000016" ixz="-0.001041" iyy="0.006572" iyz="-0.000017" izz="0.005044"/></inertial>
  </link>
  <joint name="leg_right_sole_joint" type="fixed">
    <parent link="leg_right_6_link"/>
    <child link="right_sole_link"/>
    <origin xyz="0 0 -0.107" rpy="0 0 0"/>
  </joint>
  <link name="right_sole_link"/>

  <!-- torso: yaw, then pitch -->
  <joint name="torso_1_joint" type="revolute">
    <parent link="base_link"/>
    <child link="torso_1_link"/>
    <origin xyz="0 0 0.0722" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.308996939" upper="1.308996939" effort="78" velocity="5.4"/>
  </joint>
  <link name="torso_1_link">
    <inertial><origin xyz="0.00013 -0.00001 -0.01306" rpy="0 0 0"/><mass value="3.02433"/>
      <inertia ixx="0.007594" ixy="0.000001" ixz="-0.000048" iyy="0.004292" iyz="-0.000001" izz="0.007497"/></inertial>
  </link>
  <joint name="torso_2_joint" type="revolute">
    <parent link="torso_1_link"/>
    <child link="torso_2_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.261799387799" upper="0.785398163397" effort="78" velocity="5.4"/>
  </joint>
  <link name="torso_2_link">
    <inertial><origin xyz="-0.04551 -0.00053 0.16386" rpy="0 0 0"/><mass value="17.55011"/>
      <inertia ixx="0.373769" ixy="0.000639" ixz="0.012196" iyy="0.247902" iyz="0.000007" izz="0.281404"/></inertial>
  </link>

  <!-- head: pitch, then yaw -->
  <joint name="head_1_joint" type="revolute">
    <parent link="torso_2_link"/>
    <child link="head_1_link"/>
    <origin xyz="0 0 0.316" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.261799387799" upper="0.785398163397" effort="8" velocity="1"/>
  </joint>
  <link name="head_1_link">
    <inertial><origin xyz="0.0012 0.00145 0.02165" rpy="0 0 0"/><mass value="0.65988"/>
      <inertia ixx="0.001221" ixy="-0.000004" ixz="0.00007" iyy="0.000924" iyz="-0.000041" izz="0.001033"/></inertial>
  </link>
  <joint name="head_2_joint" type="revolute">
    <parent link="head_1_link"/>
    <child link="head_2_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.308996939" upper="1.308996939" effort="4" velocity="1"/>
  </joint>
  <link name="head_2_link">
    <inertial><origin xyz="-0.01036 -0.00037 0.13778" rpy="0 0 0"/><mass value="1.40353"/>
      <inertia ixx="0.007225" ixy="-0.000025" ixz="0.000329" iyy="0.006873" iyz="0.000044" izz="0.004373"/></inertial>
  </link>

  <!-- left arm: shoulder yaw, roll, arm yaw; elbow; wrist yaw, roll, pitch; the gripper locked -->
  <joint name="arm_left_1_joint" type="revolute">
    <parent link="torso_2_link"/>
    <child link="arm_left_1_link"/>
    <origin xyz="0 0.1575 0.232" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="0.523598775598" effort="44.64" velocity="2.7"/>
  </joint>
  <link name="arm_left_1_link">
    <inertial><origin xyz="-0.01346 0.0913 0.04812" rpy="0 0 0"/><mass value="1.42896"/>
      <inertia ixx="0.005551" ixy="-0.000731" ixz="0.000008" iyy="0.001673" iyz="-0.00006" izz="0.005822"/></inertial>
  </link>
  <joint name="arm_left_2_joint" type="revolute">
    <parent link="arm_left_1_link"/>
    <child link="arm_left_2_link"/>
    <origin xyz="0.00493 0.1365 0.04673" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2.87979326579" effort="22.32" velocity="3.66"/>
  </joint>
  <link name="arm_left_2_link">
    <inertial><origin xyz="0.02607 0.00049 -0.05209" rpy="0 0 0"/><mass value="1.67729"/>
      <inertia ixx="0.007087" ixy="-0.000014" ixz="0.002142" iyy="0.007936" iyz="0.00003" izz="0.003788"/></inertial>
  </link>
  <joint name="arm_left_3_joint" type="revolute">
    <parent link="arm_left_2_link"/>
    <child link="arm_left_3_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.44346095279" upper="2.44346095279" effort="17.86" velocity="4.58"/>
  </joint>
  <link name="arm_left_3_link">
    <inertial><origin xyz="0.00841 0.01428 -0.22291" rpy="0 0 0"/><mass value="1.47029"/>
      <inertia ixx="0.004332" ixy="0.000153" ixz="-0.000496" iyy="0.00434" iyz="-0.000609" izz="0.002543"/></inertial>
  </link>
  <joint name="arm_left_4_joint" type="revolute">
    <parent link="arm_left_3_link"/>
    <child link="arm_left_4_link"/>
    <origin xyz="0.02 0 -0.273" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.35619449019" upper="0" effort="17.86" velocity="4.58"/>
  </joint>
  <link name="arm_left_4_link">
    <inertial><origin xyz="-0.00655 -0.02107 -0.02612" rpy="0 0 0"/><mass value="1.10216"/>
      <inertia ixx="0.002217" ixy="-0.000101" ixz="0.000288" iyy="0.002418" iyz="-0.000393" izz="0.001115"/></inertial>
  </link>
  <joint name="arm_left_5_joint" type="revolute">
    <parent link="arm_left_4_link"/>
    <child link="arm_left_5_link"/>
    <origin xyz="-0.02 0 -0.2643" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.53072741539" upper="2.53072741539" effort="3" velocity="1.95"/>
  </joint>
  <link name="arm_left_5_link">
    <inertial><origin xyz="-0.00006 0.00326 0.07963" rpy="0 0 0"/><mass value="1.77792"/>
      <inertia ixx="0.003495" ixy="-0.000013" ixz="-0.00001" iyy="0.004368" iyz="0.000097" izz="0.002283"/></inertial>
  </link>
  <joint name="arm_left_6_joint" type="revolute">
    <parent link="arm_left_5_link"/>
    <child link="arm_left_6_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.3962634016" upper="1.3962634016" effort="6.6" velocity="1.76"/>
  </joint>
  <link name="arm_left_6_link">
    <inertial><origin xyz="0.00002 -0.00197 -0.00059" rpy="0 0 0"/><mass value="0.30931"/>
      <inertia ixx="0.000107" ixy="0" ixz="0" iyy="0.000141" iyz="0" izz="0.000154"/></inertial>
  </link>
  <joint name="arm_left_7_joint" type="revolute">
    <parent link="arm_left_6_link"/>
    <child link="arm_left_7_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.698131700798" upper="0.698131700798" effort="6.6" velocity="1.76"/>
  </joint>
  <link name="arm_left_7_link">
    <inertial><origin xyz="0.007525 0.001378 -0.02463" rpy="0 0 0"/><mass value="0.308441"/>
      <inertia ixx="0.000309" ixy="0.000002" ixz="-0.000002" iyy="0.000219" iyz="0.000012" izz="0.000176"/></inertial>
  </link>
  <joint name="arm_left_gripper_joint" type="fixed">
    <parent link="arm_left_7_link"/>
    <child link="gripper_left_base_link"/>
    <origin xyz="0 0 -0.092475" rpy="0 0 0"/>
  </joint>
  <link name="gripper_left_base_link">
    <inertial><origin xyz="-0.00534 0.00362 -0.02357" rpy="0 0 0"/><mass value="0.61585"/>
      <inertia ixx="0.000472" ixy="-0.000008" ixz="0.000035" iyy="0.000521" iyz="0" izz="0.00069"/></inertial>
  </link>

  <!-- right arm: shoulder yaw, roll, arm yaw; elbow; wrist yaw, roll, pitch; the gripper locked -->
  <joint name="arm_right_1_joint" type="revolute">
    <parent link="torso_2_link"/>
    <child link="arm_right_1_link"/>
    <origin xyz="0 -0.1575 0.232" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.523598775598" upper="1.57079632679" effort="44.64" velocity="2.7"/>
  </joint>
  <link name="arm_right_1_link">
    <inertial><origin xyz="-0.01346 -0.0913 0.04812" rpy="0 0 0"/><mass value="1.42896"/>
      <inertia ixx="0.005551" ixy="-0.000731" ixz="0.000008" iyy="0.001673" iyz="-0.00006" izz="0.005822"/></inertial>
  </link>
  <joint name="arm_right_2_joint" type="revolute">
    <parent link="arm_right_1_link"/>
    <child link="arm_right_2_link"/>
    <origin xyz="0.00493 -0.1365 0.04673" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.87979326579" upper="0" effort="22.32" velocity="3.66"/>
  </joint>
  <link name="arm_right_2_link">
    <inertial><origin xyz="0.02607 0.00049 -0.05209" rpy="0 0 0"/><mass value="1.67729"/>
      <inertia ixx="0.007087" ixy="-0.000014" ixz="0.002142" iyy="0.007936" iyz="0.00003" izz="0.003788"/></inertial>
  </link>
  <joint name="arm_right_3_joint" type="revolute">
    <parent link="arm_right_2_link"/>
    <child link="arm_right_3_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.44346095279" upper="2.44346095279" effort="17.86" velocity="4.58"/>
  </joint>
  <link name="arm_right_3_link">
    <inertial><origin xyz="0.00841 0.01428 -0.22291" rpy="0 0 0"/><mass value="1.47029"/>
      <inertia ixx="0.004332" ixy="0.000153" ixz="-0.000496" iyy="0.00434" iyz="-0.000609" izz="0.002543"/></inertial>
  </link>
  <joint name="arm_right_4_joint" type="revolute">
    <parent link="arm_right_3_link"/>
    <child link="arm_right_4_link"/>
    <origin xyz="0.02 0 -0.273" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.35619449019" upper="0" effort="17.86" velocity="4.58"/>
  </joint>
  <link name="arm_right_4_link">
    <inertial><origin xyz="-0.00655 -0.02107 -0.02612" rpy="0 0 0"/><mass value="1.10216"/>
      <inertia ixx="0.002217" ixy="-0.000101" ixz="0.000288" iyy="0.002418" iyz="-0.000393" izz="0.001115"/></inertial>
  </link>
  <joint name="arm_right_5_joint" type="revolute">
    <parent link="arm_right_4_link"/>
    <child link="arm_right_5_link"/>
    <origin xyz="-0.02 0 -0.2643" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.53072741539" upper="2.53072741539" effort="3" velocity="1.95"/>
  </joint>
  <link name="arm_right_5_link">
    <inertial><origin xyz="-0.00006 0.00326 0.07963" rpy="0 0 0"/><mass value="1.77792"/>
      <inertia ixx="0.003495" ixy="-0.000013" ixz="-0.00001" iyy="0.004368" iyz="0.000097" izz="0.002283"/></inertial>
  </link>
  <joint name="arm_right_6_joint" type="revolute">
    <parent link="arm_right_5_link"/>
    <child link="arm_right_6_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.3962634016" upper="1.3962634016" effort="6.6" velocity="1.76"/>
  </joint>
  <link name="arm_right_6_link">
    <inertial><origin xyz="0.00002 -0.00197 -0.00059" rpy="0 0 0"/><mass value="0.30931"/>
      <inertia ixx="0.000107" ixy="0" ixz="0" iyy="0.000141" iyz="0" izz="0.000154"/></inertial>
  </link>
  <joint name="arm_right_7_joint" type="revolute">
    <parent link="arm_right_6_link"/>
    <child link="arm_right_7_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.698131700798" upper="0.698131700798" effort="6.6" velocity="1.76"/>
  </joint>
  <link name="arm_right_7_link">
    <inertial><origin xyz="0.007525 0.001378 -0.02463" rpy="0 0 0"/><mass value="0.308441"/>
      <inertia ixx="0.000309" ixy="0.000002" ixz="-0.000002" iyy="0.000219" iyz="0.000012" izz="0.000176"/></inertial>
  </link>
  <joint name="arm_right_gripper_joint" type="fixed">
    <parent link="arm_right_7_link"/>
    <child link="gripper_right_base_link"/>
    <origin xyz="0 0 -0.092475" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="gripper_right_base_link">
    <inertial><origin xyz="-0.00534 0.00362 -0.02357" rpy="0 0 0"/><mass value="0.61585"/>
      <inertia ixx="0.000472" ixy="-0.000008" ixz="0.000035" iyy="0.000521" iyz="0" izz="0.00069"/></inertial>
  </link>
</robot>
