<?xml version="1.0"?>
<!-- gendyn's shipped quadruped (issue 16): the ODRI Solo-12, a 2.2 kg open-hardware quadruped with
     12 torque-controlled joints (hip abduction HAA about x, hip and knee flexion HFE and KFE about y).
     Written for gendyn from the published numbers of its description (open-dynamic-robot-initiative,
     as distributed in example-robot-data's solo12.urdf): the geometry (HAA at x = +-194.6 mm,
     y = +-87.5 mm; HFE 14 mm out; 160 mm thigh and shank, the knee 37.45 mm and the foot 8 mm out),
     masses, centres of mass and inertias. The joint limits are ours: 2.7 N m (the actuator module's
     peak torque), 30 rad/s, and ranges that keep the legs out of the body. Meshes are left out: no
     kernel reads them. Load it with the floating base and every branch (models/solo12.yaml, or
     the options kinematic-tree and base floating on the command line). -->
<robot name="solo12">
  <link name="base_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.16115091"/>
      <inertia ixx="0.00578574" ixy="0" ixz="0" iyy="0.01938108" iyz="0" izz="0.02476124"/></inertial>
  </link>

  <!-- Front left leg -->
  <joint name="FL_HAA" type="revolute">
    <parent link="base_link"/>
    <child link="FL_SHOULDER"/>
    <origin xyz="0.1946 0.0875 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.7" velocity="30"/>
  </joint>
  <link name="FL_SHOULDER">
    <inertial><origin xyz="-0.078707 0.01 0" rpy="0 0 0"/><mass value="0.14853845"/>
      <inertia ixx="0.00003024" ixy="0.00004671" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/></inertial>
  </link>
  <joint name="FL_HFE" type="revolute">
    <parent link="FL_SHOULDER"/>
    <child link="FL_UPPER_LEG"/>
    <origin xyz="0 0.014 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <link name="FL_UPPER_LEG">
    <inertial><origin xyz="0.00001377 0.01935853 -0.078707" rpy="0 0 0"/><mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="0.00004671" izz="0.00003024"/></inertial>
  </link>
  <joint name="FL_KFE" type="revolute">
    <parent link="FL_UPPER_LEG"/>
    <child link="FL_LOWER_LEG"/>
    <origin xyz="0 0.03745 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <link name="FL_LOWER_LEG">
    <inertial><origin xyz="0 0.00787644 -0.08928215" rpy="0 0 0"/><mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="0.00000305" izz="0.00000216"/></inertial>
  </link>
  <joint name="FL_ANKLE" type="fixed">
    <parent link="FL_LOWER_LEG"/>
    <child link="FL_FOOT"/>
    <origin xyz="0 0.008 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="FL_FOOT">
    <inertial><origin xyz="0 0 0.00035767" rpy="0 0 0"/><mass value="0.00693606"/>
      <inertia ixx="0.00000057" ixy="0" ixz="0" iyy="0.00000084" iyz="0" izz="0.00000053"/></inertial>
  </link>

  <!-- Front right leg -->
  <joint name="FR_HAA" type="revolute">
    <parent link="base_link"/>
    <child link="FR_SHOULDER"/>
    <origin xyz="0.1946 -0.0875 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.7" velocity="30"/>
  </joint>
  <link name="FR_SHOULDER">
    <inertial><origin xyz="-0.078707 -0.01 0" rpy="0 0 0"/><mass value="0.14853845"/>
      <inertia ixx="0.00003024" ixy="-0.00004671" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/></inertial>
  </link>
  <joint name="FR_HFE" type="revolute">
    <parent link="FR_SHOULDER"/>
    <child link="FR_UPPER_LEG"/>
    <origin xyz="0 -0.014 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <link name="FR_UPPER_LEG">
    <inertial><origin xyz="-0.00001377 -0.01935853 -0.078707" rpy="0 0 0"/><mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="-0.00004671" izz="0.00003024"/></inertial>
  </link>
  <joint name="FR_KFE" type="revolute">
    <parent link="FR_UPPER_LEG"/>
    <child link="FR_LOWER_LEG"/>
    <origin xyz="0 -0.03745 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <link name="FR_LOWER_LEG">
    <inertial><origin xyz="0 -0.00787644 -0.08928215" rpy="0 0 0"/><mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="-0.00000305" izz="0.00000216"/></inertial>
  </link>
  <joint name="FR_ANKLE" type="fixed">
    <parent link="FR_LOWER_LEG"/>
    <child link="FR_FOOT"/>
    <origin xyz="0 -0.008 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="FR_FOOT">
    <inertial><origin xyz="0 0 0.00035767" rpy="0 0 0"/><mass value="0.00693606"/>
      <inertia ixx="0.00000057" ixy="0" ixz="0" iyy="0.00000084" iyz="0" izz="0.00000053"/></inertial>
  </link>

  <!-- Hind left leg -->
  <joint name="HL_HAA" type="revolute">
    <parent link="base_link"/>
    <child link="HL_SHOULDER"/>
    <origin xyz="-0.1946 0.0875 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.7" velocity="30"/>
  </joint>
  <link name="HL_SHOULDER">
    <inertial><origin xyz="0.078707 0.01 0" rpy="0 0 0"/><mass value="0.14853845"/>
      <inertia ixx="0.00003024" ixy="0.00004671" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/></inertial>
  </link>
  <joint name="HL_HFE" type="revolute">
    <parent link="HL_SHOULDER"/>
    <child link="HL_UPPER_LEG"/>
    <origin xyz="0 0.014 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <link name="HL_UPPER_LEG">
    <inertial><origin xyz="0.00001377 0.01935853 -0.078707" rpy="0 0 0"/><mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="0.00004671" izz="0.00003024"/></inertial>
  </link>
  <joint name="HL_KFE" type="revolute">
    <parent link="HL_UPPER_LEG"/>
    <child link="HL_LOWER_LEG"/>
    <origin xyz="0 0.03745 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <link name="HL_LOWER_LEG">
    <inertial><origin xyz="0 0.00787644 -0.08928215" rpy="0 0 0"/><mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="0.00000305" izz="0.00000216"/></inertial>
  </link>
  <joint name="HL_ANKLE" type="fixed">
    <parent link="HL_LOWER_LEG"/>
    <child link="HL_FOOT"/>
    <origin xyz="0 0.008 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="HL_FOOT">
    <inertial><origin xyz="0 0 0.00035767" rpy="0 0 0"/><mass value="0.00693606"/>
      <inertia ixx="0.00000057" ixy="0" ixz="0" iyy="0.00000084" iyz="0" izz="0.00000053"/></inertial>
  </link>

  <!-- Hind right leg -->
  <joint name="HR_HAA" type="revolute">
    <parent link="base_link"/>
    <child link="HR_SHOULDER"/>
    <origin xyz="-0.1946 -0.0875 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.7" velocity="30"/>
  </joint>
  <link name="HR_SHOULDER">
    <inertial><origin xyz="0.078707 -0.01 0" rpy="0 0 0"/><mass value="0.14853845"/>
      <inertia ixx="0.00003024" ixy="-0.00004671" ixz="0" iyy="0.00041193" iyz="0" izz="0.00041107"/></inertial>
  </link>
  <joint name="HR_HFE" type="revolute">
    <parent link="HR_SHOULDER"/>
    <child link="HR_UPPER_LEG"/>
    <origin xyz="0 -0.014 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <link name="HR_UPPER_LEG">
    <inertial><origin xyz="-0.00001377 -0.01935853 -0.078707" rpy="0 0 0"/><mass value="0.14853845"/>
      <inertia ixx="0.00041107" ixy="0" ixz="0" iyy="0.00041193" iyz="-0.00004671" izz="0.00003024"/></inertial>
  </link>
  <joint name="HR_KFE" type="revolute">
    <parent link="HR_UPPER_LEG"/>
    <child link="HR_LOWER_LEG"/>
    <origin xyz="0 -0.03745 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <link name="HR_LOWER_LEG">
    <inertial><origin xyz="0 -0.00787644 -0.08928215" rpy="0 0 0"/><mass value="0.03070001"/>
      <inertia ixx="0.00012024" ixy="0" ixz="0" iyy="0.00012029" iyz="-0.00000305" izz="0.00000216"/></inertial>
  </link>
  <joint name="HR_ANKLE" type="fixed">
    <parent link="HR_LOWER_LEG"/>
    <child link="HR_FOOT"/>
    <origin xyz="0 -0.008 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="HR_FOOT">
    <inertial><origin xyz="0 0 0.00035767" rpy="0 0 0"/><mass value="0.00693606"/>
      <inertia ixx="0.00000057" ixy="0" ixz="0" iyy="0.00000084" iyz="0" izz="0.00000053"/></inertial>
  </link>
</robot>
