<?xml version="1.0"?>
<!-- graspmap default arm: KUKA LBR iiwa 14 R820 from its public kinematic parameters
     (d_bs 0.360, d_se 0.420, d_ew 0.400, d_wf 0.126 m; all offsets zero; joint axes z y z y z y z;
     limits +-170 +-120 +-170 +-120 +-170 +-120 +-175 deg; velocity limits as in ROS-Industrial's
     URDF, approximate torque limits; graspmap uses neither). An ideal spherical-shoulder / spherical-wrist (SRS) arm: joints 1-3 meet at the
     shoulder (0, 0, 0.36), joints 5-7 at the wrist, 0.82 m above it at q = 0. The tip link
     "flange" is the tool flange, 0.126 m beyond the wrist centre. Collision geometry: one
     cylinder per link (rough envelope, for coarse checks only). Units: m, rad. -->
<robot name="graspmap_iiwa14">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.0750" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.1500"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <collision>
      <origin xyz="0 0 0.2250" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.1500"/></geometry>
    </collision>
  </link>
  <link name="link_2">
    <collision>
      <origin xyz="0 0 0.0900" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.3000"/></geometry>
    </collision>
  </link>
  <link name="link_3">
    <collision>
      <origin xyz="0 0 0.2300" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.2600"/></geometry>
    </collision>
  </link>
  <link name="link_4">
    <collision>
      <origin xyz="0 0 0.0700" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.2600"/></geometry>
    </collision>
  </link>
  <link name="link_5">
    <collision>
      <origin xyz="0 0 0.2000" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.2800"/></geometry>
    </collision>
  </link>
  <link name="link_6">
    <collision>
      <origin xyz="0 0 0.0100" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.1400"/></geometry>
    </collision>
  </link>
  <link name="link_7">
    <collision>
      <origin xyz="0 0 0.0930" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.0660"/></geometry>
    </collision>
  </link>
  <link name="flange"/>
  <joint name="joint_a1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="320" velocity="1.4834"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.36" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="320" velocity="1.4834"/>
  </joint>
  <joint name="joint_a3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="176" velocity="1.7452"/>
  </joint>
  <joint name="joint_a4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.42" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="176" velocity="1.3089"/>
  </joint>
  <joint name="joint_a5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0.0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="110" velocity="2.2688"/>
  </joint>
  <joint name="joint_a6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="40" velocity="2.356"/>
  </joint>
  <joint name="joint_a7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0 0 0.0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.054326191" upper="3.054326191" effort="40" velocity="2.356"/>
  </joint>
  <joint name="joint_a7-flange" type="fixed">
    <parent link="link_7"/>
    <child link="flange"/>
    <origin xyz="0 0 0.126" rpy="0 0 0"/>
  </joint>
</robot>
