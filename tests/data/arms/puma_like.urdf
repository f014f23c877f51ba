<?xml version="1.0"?>
<!-- A PUMA 560 in Craig's modified DH convention (a2 0.4318, d3 0.15005 shoulder offset, a3
     0.0203, d4 0.4318; frame i's origin at (a_{i-1}, -d_i sin alpha_{i-1}, d_i cos alpha_{i-1})
     turned by alpha_{i-1} about x), with a turned and shifted mount, joint 3 about -z, a
     continuous joint 6 and a tool frame off the flange. Test data for the spherical-wrist IK
     solver (tests/kinematics). -->
<robot name="puma_like">
  <link name="world"/><link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <link name="l4"/><link name="l5"/><link name="l6"/><link name="tool"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0.1 -0.2 0.6" rpy="0.2 -0.1 0.4"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.9" upper="0.8" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.4318 0 0.15005"/><axis xyz="0 0 -1"/>
    <limit lower="-0.9" upper="3.9" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.0203 0.4318 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.9" upper="2.9" effort="1" velocity="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.7" upper="1.7" effort="1" velocity="1"/></joint>
  <joint name="j6" type="continuous"><parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="tool_mount" type="fixed"><parent link="l6"/><child link="tool"/>
    <origin xyz="0.01 0.02 0.0562" rpy="0.3 0.1 -0.2"/></joint>
</robot>
