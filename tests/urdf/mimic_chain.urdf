<?xml version="1.0"?>
<!-- Written for gendyn's tests: a planar three-link finger whose distal joint is coupled to the
     middle one (a tendon, q3 = 0.8 q2 + 0.1), as underactuated fingers are; masses of a 40 g
     phalanx set. Two independent coordinates, three link frames. -->
<robot name="coupled_finger">
  <link name="palm">
    <inertial><mass value="0.2"/><origin xyz="0 0 0"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="mcp" type="revolute">
    <parent link="palm"/>
    <child link="proximal"/>
    <origin xyz="0 0 0.02" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="1.6" effort="2" velocity="4"/>
  </joint>
  <link name="proximal">
    <inertial><mass value="0.02"/><origin xyz="0.025 0 0"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000005" iyz="0" izz="0.000005"/></inertial>
  </link>
  <joint name="pip" type="revolute">
    <parent link="proximal"/>
    <child link="middle"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.8" effort="1" velocity="4"/>
  </joint>
  <link name="middle">
    <inertial><mass value="0.012"/><origin xyz="0.015 0.002 0"/>
      <inertia ixx="0.0000006" ixy="0" ixz="0" iyy="0.000002" iyz="0" izz="0.000002"/></inertial>
  </link>
  <joint name="dip" type="revolute">
    <parent link="middle"/>
    <child link="distal"/>
    <origin xyz="0.03 0 0" rpy="0 0.2 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5" effort="1" velocity="4"/>
    <mimic joint="pip" multiplier="0.8" offset="0.1"/>
  </joint>
  <link name="distal">
    <inertial><mass value="0.008"/><origin xyz="0.01 0 0"/>
      <inertia ixx="0.0000003" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000001"/></inertial>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="distal"/>
    <child link="fingertip"/>
    <origin xyz="0.022 0 0"/>
  </joint>
  <link name="fingertip"/>
</robot>
