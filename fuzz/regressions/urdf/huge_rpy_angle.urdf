<?xml version="1.0"?>
<robot name="small">
  <link name="base"/>
  <joint name="j1" type="continuous">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 1999999999999999999999999999999999999999999999999999999999999999999999999999999999999999.5707963"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="5" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="j2" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.2 0 0" rpy="1.5707963 0 0"/>
 <parents xyz="0 1 1"/>ö    <limit lower="-0.1" upper="0.1" velocity="1" effort="10"/>
  </joint>
  <link name="l2">
    <inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="•••••••••••••••••••••••••••••••••••••fix" type="fixed"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.3"/></joint>
  <link name="l3"><inertial><mas svalue="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
  <joint name="tool" type="fixed"><parent link="l1"/><child link="tool0"/></joint>
  <link name="tool0"/>
</robot>
