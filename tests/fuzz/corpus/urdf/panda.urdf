<?xml version="1.0"?>
<!-- franka emika panda, authored by the pushtamp project from the published kinematic facts in
     ../shared/reference/panda.md. joint origins follow the modified dh table:
     xyz = (a, -sin(alpha) d, cos(alpha) d), rpy = (alpha, 0, 0), axis z.
     collision geometry: cylinders, spheres and boxes (urdfdom 3.0 has no capsules).
     visual geometry: the same primitives, coloured. -->
<robot name="panda">
  <material name="white"><color rgba="0.92 0.92 0.92 1"/></material>
  <material name="dark"><color rgba="0.25 0.25 0.28 1"/></material>

  <link name="panda_link0">
    <visual><origin xyz="0 0 0.095"/><geometry><cylinder radius="0.075" length="0.19"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.095"/><geometry><cylinder radius="0.075" length="0.19"/></geometry></collision>
  </link>

  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/><child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>
  <link name="panda_link1">
    <visual><origin xyz="0 0 -0.08"/><geometry><cylinder radius="0.06" length="0.20"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.08"/><geometry><cylinder radius="0.06" length="0.20"/></geometry></collision>
  </link>

  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/><child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.1750" effort="87"/>
  </joint>
  <link name="panda_link2">
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0 -0.1 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.20"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
    <collision><origin xyz="0 -0.1 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.06" length="0.20"/></geometry></collision>
  </link>

  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/><child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>
  <link name="panda_link3">
    <visual><origin xyz="0 0 -0.07"/><geometry><cylinder radius="0.06" length="0.14"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.055" length="0.11"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.07"/><geometry><cylinder radius="0.06" length="0.14"/></geometry></collision>
    <collision><origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.055" length="0.11"/></geometry></collision>
  </link>

  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/><child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.1750" effort="87"/>
  </joint>
  <link name="panda_link4">
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.055" length="0.11"/></geometry><material name="white"/></visual>
    <visual><origin xyz="-0.04 0.07 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.14"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.055" length="0.11"/></geometry></collision>
    <collision><origin xyz="-0.04 0.07 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.14"/></geometry></collision>
  </link>

  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/><child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>
  <link name="panda_link5">
    <visual><origin xyz="0 0 -0.13"/><geometry><cylinder radius="0.055" length="0.26"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.13"/><geometry><cylinder radius="0.055" length="0.26"/></geometry></collision>
  </link>

  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.6100" effort="12"/>
  </joint>
  <link name="panda_link6">
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.05" length="0.10"/></geometry><material name="white"/></visual>
    <visual><origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0"/><geometry><cylinder radius="0.05" length="0.10"/></geometry></collision>
    <collision><origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry></collision>
  </link>

  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/><child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>
  <link name="panda_link7">
    <visual><origin xyz="0 0 0.045"/><geometry><cylinder radius="0.045" length="0.11"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.045"/><geometry><cylinder radius="0.045" length="0.11"/></geometry></collision>
  </link>

  <!-- flange: 0.107 along link7 z -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/><child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="panda_link8"/>

  <!-- hand: rotated -pi/4 about the flange z; fingers travel along hand y -->
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/><child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <link name="panda_hand">
    <!-- body 0.06 deep (x), 0.2 long (y); its underside 0.058 above the tool centre -->
    <visual><origin xyz="0 0 0.018"/><geometry><box size="0.06 0.20 0.055"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.018"/><geometry><box size="0.06 0.20 0.055"/></geometry></collision>
  </link>

  <!-- tool centre point between the finger pads -->
  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/><child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
  <link name="panda_hand_tcp"/>

  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/><child link="panda_leftfinger"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.04" velocity="0.2" effort="20"/>
  </joint>
  <link name="panda_leftfinger">
    <!-- 0.018 thick along the closing axis, 0.022 wide across, 0.054 long; tips 2 mm past the tcp -->
    <visual><origin xyz="0 0.009 0.0784"/><geometry><box size="0.022 0.018 0.054"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0.009 0.0784"/><geometry><box size="0.022 0.018 0.054"/></geometry></collision>
  </link>

  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/><child link="panda_rightfinger"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.04" velocity="0.2" effort="20"/>
    <mimic joint="panda_finger_joint1" multiplier="1" offset="0"/>
  </joint>
  <link name="panda_rightfinger">
    <visual><origin xyz="0 -0.009 0.0784"/><geometry><box size="0.022 0.018 0.054"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 -0.009 0.0784"/><geometry><box size="0.022 0.018 0.054"/></geometry></collision>
  </link>
</robot>
