<?xml version="1.0"?>
<!-- A 6-joint arm with the ABB IRB 120's geometry (shoulder 0.29 m up, upper arm 0.27, elbow
     offset 0.07 up and 0.302 forward to the wrist, flange 0.072 beyond it), written the way ABB's
     URDFs are: joint frames not turned, axes z, y, y, x, y, x; axes 4-6 meet in the wrist point;
     the flange frame's z along axis 6, as ROS-Industrial's tool0 (the capability map rolls the
     tip about its z-axis).
     Test data for the spherical-wrist IK solver (tests/kinematics, tests/cli). -->
<robot name="irb_like">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="l4"/>
  <link name="l5"/><link name="l6"/><link name="flange"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.29"/><axis xyz="0 0 1"/>
    <limit lower="-2.87" upper="2.87" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.92" upper="1.92" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.27"/><axis xyz="0 1 0"/>
    <limit lower="-1.92" upper="1.22" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.07"/><axis xyz="1 0 0"/>
    <limit lower="-2.79" upper="2.79" effort="1" velocity="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0.302 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.09" upper="2.09" effort="1" velocity="1"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-6.98" upper="6.98" effort="1" velocity="1"/></joint>
  <joint name="jf" type="fixed"><parent link="l6"/><child link="flange"/>
    <origin xyz="0.072 0 0" rpy="0 1.5707963267948966 0"/></joint>
</robot>
