<?xml version="1.0"?>
<!-- graspmap's default hand: a four-finger hand after the public facts of the DLR Hand II
     (Butterfass et al., ICRA 2001): four identical fingers with four joints and three degrees of
     freedom each (2-DOF knuckle: abduction +-30 deg, flexion -5..90 deg; middle joint 0..100 deg;
     distal joint coupled 1:1 to the middle one), a thumb mounted opposite the other three, finger
     length 55 + 30 + 20 mm to the fingertip sphere centre plus its 9 mm radius (about 11 cm).
     Collision geometry of boxes, cylinders and spheres only.
     Palm frame: origin at the wrist (the mounting face), z along the fingers, x out of the palm's
     front face (the side the fingers flex to), y towards the thumb. -->
<robot name="graspmap_default_hand">
  <link name="palm">
    <collision><origin xyz="-0.015 0 0.052"/><geometry><box size="0.030 0.095 0.104"/></geometry></collision>
  </link>
  <!-- index, middle, ring: abduction and flexion meet in one knuckle (a 2-DOF base joint, as in
       the DLR Hand II); the distal joint is coupled 1:1 to the middle joint (mimic). -->
  <link name="index_knuckle">
    <collision><geometry><sphere radius="0.010"/></geometry></collision>
  </link>
  <joint name="index_abduction" type="revolute">
    <parent link="palm"/><child link="index_knuckle"/>
    <origin xyz="-0.012 0.032 0.104" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.524" upper="0.524" effort="5" velocity="2"/>
  </joint>
  <link name="index_proximal">
    <collision><origin xyz="0 0 0.0275"/><geometry><cylinder radius="0.009" length="0.055"/></geometry></collision>
  </link>
  <joint name="index_flexion" type="revolute">
    <parent link="index_knuckle"/><child link="index_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.087" upper="1.571" effort="5" velocity="2"/>
  </joint>
  <link name="index_middle">
    <collision><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.0085" length="0.030"/></geometry></collision>
  </link>
  <joint name="index_middle_flexion" type="revolute">
    <parent link="index_proximal"/><child link="index_middle"/>
    <origin xyz="0 0 0.055"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.745" effort="3" velocity="2"/>
  </joint>
  <link name="index_distal">
    <collision><origin xyz="0 0 0.010"/><geometry><cylinder radius="0.008" length="0.020"/></geometry></collision>
    <collision><origin xyz="0 0 0.020"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <joint name="index_distal_flexion" type="revolute">
    <parent link="index_middle"/><child link="index_distal"/>
    <origin xyz="0 0 0.030"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.745" effort="3" velocity="2"/>
    <mimic joint="index_middle_flexion" multiplier="1.0" offset="0.0"/>
  </joint>

  <link name="middle_knuckle">
    <collision><geometry><sphere radius="0.010"/></geometry></collision>
  </link>
  <joint name="middle_abduction" type="revolute">
    <parent link="palm"/><child link="middle_knuckle"/>
    <origin xyz="-0.012 0.0 0.104" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.524" upper="0.524" effort="5" velocity="2"/>
  </joint>
  <link name="middle_proximal">
    <collision><origin xyz="0 0 0.0275"/><geometry><cylinder radius="0.009" length="0.055"/></geometry></collision>
  </link>
  <joint name="middle_flexion" type="revolute">
    <parent link="middle_knuckle"/><child link="middle_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.087" upper="1.571" effort="5" velocity="2"/>
  </joint>
  <link name="middle_middle">
    <collision><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.0085" length="0.030"/></geometry></collision>
  </link>
  <joint name="middle_middle_flexion" type="revolute">
    <parent link="middle_proximal"/><child link="middle_middle"/>
    <origin xyz="0 0 0.055"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.745" effort="3" velocity="2"/>
  </joint>
  <link name="middle_distal">
    <collision><origin xyz="0 0 0.010"/><geometry><cylinder radius="0.008" length="0.020"/></geometry></collision>
    <collision><origin xyz="0 0 0.020"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <joint name="middle_distal_flexion" type="revolute">
    <parent link="middle_middle"/><child link="middle_distal"/>
    <origin xyz="0 0 0.030"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.745" effort="3" velocity="2"/>
    <mimic joint="middle_middle_flexion" multiplier="1.0" offset="0.0"/>
  </joint>

  <link name="ring_knuckle">
    <collision><geometry><sphere radius="0.010"/></geometry></collision>
  </link>
  <joint name="ring_abduction" type="revolute">
    <parent link="palm"/><child link="ring_knuckle"/>
    <origin xyz="-0.012 -0.032 0.104" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.524" upper="0.524" effort="5" velocity="2"/>
  </joint>
  <link name="ring_proximal">
    <collision><origin xyz="0 0 0.0275"/><geometry><cylinder radius="0.009" length="0.055"/></geometry></collision>
  </link>
  <joint name="ring_flexion" type="revolute">
    <parent link="ring_knuckle"/><child link="ring_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.087" upper="1.571" effort="5" velocity="2"/>
  </joint>
  <link name="ring_middle">
    <collision><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.0085" length="0.030"/></geometry></collision>
  </link>
  <joint name="ring_middle_flexion" type="revolute">
    <parent link="ring_proximal"/><child link="ring_middle"/>
    <origin xyz="0 0 0.055"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.745" effort="3" velocity="2"/>
  </joint>
  <link name="ring_distal">
    <collision><origin xyz="0 0 0.010"/><geometry><cylinder radius="0.008" length="0.020"/></geometry></collision>
    <collision><origin xyz="0 0 0.020"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <joint name="ring_distal_flexion" type="revolute">
    <parent link="ring_middle"/><child link="ring_distal"/>
    <origin xyz="0 0 0.030"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.745" effort="3" velocity="2"/>
    <mimic joint="ring_middle_flexion" multiplier="1.0" offset="0.0"/>
  </joint>

  <!-- thumb: the same finger module on the palm's front face near its thumb-side edge, pointing
       out of the palm and a little up (frame z = (0.9, -0.1, 0.3) normalised), its pad facing up
       towards the flexed fingers; abduction +-46 deg stands in for the DLR Hand II's extra palm
       joint that swings the thumb into opposition. -->
  <link name="thumb_knuckle">
    <collision><geometry><sphere radius="0.010"/></geometry></collision>
  </link>
  <joint name="thumb_abduction" type="revolute">
    <parent link="palm"/><child link="thumb_knuckle"/>
    <origin xyz="0.010 0.045 0.045" rpy="0.000000 -1.250882 3.030935"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.800" upper="0.800" effort="5" velocity="2"/>
  </joint>
  <link name="thumb_proximal">
    <collision><origin xyz="0 0 0.0275"/><geometry><cylinder radius="0.009" length="0.055"/></geometry></collision>
  </link>
  <joint name="thumb_flexion" type="revolute">
    <parent link="thumb_knuckle"/><child link="thumb_proximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.087" upper="1.309" effort="5" velocity="2"/>
  </joint>
  <link name="thumb_middle">
    <collision><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.0085" length="0.030"/></geometry></collision>
  </link>
  <joint name="thumb_middle_flexion" type="revolute">
    <parent link="thumb_proximal"/><child link="thumb_middle"/>
    <origin xyz="0 0 0.055"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.745" effort="3" velocity="2"/>
  </joint>
  <link name="thumb_distal">
    <collision><origin xyz="0 0 0.010"/><geometry><cylinder radius="0.008" length="0.020"/></geometry></collision>
    <collision><origin xyz="0 0 0.020"/><geometry><sphere radius="0.009"/></geometry></collision>
  </link>
  <joint name="thumb_distal_flexion" type="revolute">
    <parent link="thumb_middle"/><child link="thumb_distal"/>
    <origin xyz="0 0 0.030"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="1.745" effort="3" velocity="2"/>
    <mimic joint="thumb_middle_flexion" multiplier="1.0" offset="0.0"/>
  </joint>
</robot>
