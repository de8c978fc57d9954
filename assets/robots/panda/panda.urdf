<?xml version="1.0"?>
<!-- franka emika panda, authored by the pushtamp project from the published kinematic facts in
     ../shared/reference/panda.md. joint origins follow the modified dh table:
     xyz = (a, -sin(alpha) d, cos(alpha) d), rpy = (alpha, 0, 0), axis z.
     collision geometry: cylinders, spheres and boxes (urdfdom 3.0 has no capsules).
     visual geometry: the same primitives, coloured.
     inertials: masses identified by Gaz et al. (IEEE RA-L 2019), the hand and fingers from
     franka_description; centres of mass and inertias of a uniform solid over the collision
     primitives, written by scripts/panda_inertia.py (docs/execute.md). -->
<robot name="panda">
  <material name="white"><color rgba="0.92 0.92 0.92 1"/></material>
  <material name="dark"><color rgba="0.25 0.25 0.28 1"/></material>

  <link name="panda_link0">
    <inertial><origin xyz="0 0 0.095"/><mass value="2.814"/><inertia ixx="0.0124226" ixy="0" ixz="0" iyy="0.0124226" iyz="0" izz="0.00791437"/></inertial>
    <visual><origin xyz="0 0 0.095"/><geometry><cylinder radius="0.075" length="0.19"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.095"/><geometry><cylinder radius="0.075" length="0.19"/></geometry></collision>
  </link>

  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/><child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>
  <link name="panda_link1">
    <inertial><origin xyz="0 0 -0.08"/><mass value="4.97068"/><inertia ixx="0.0210426" ixy="0" ixz="0" iyy="0.0210426" iyz="0" izz="0.00894723"/></inertial>
    <visual><origin xyz="0 0 -0.08"/><geometry><cylinder radius="0.06" length="0.20"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.08"/><geometry><cylinder radius="0.06" length="0.20"/></geometry></collision>
  </link>

  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/><child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.1750" effort="87"/>
  </joint>
  <link name="panda_link2">
    <inertial><origin xyz="0 -0.0625 0"/><mass value="0.646926"/><inertia ixx="0.00373735" ixy="0" ixz="0" iyy="0.00123725" iyz="0" izz="0.00366457"/></inertial>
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
    <inertial><origin xyz="0.0328077 0 -0.0421631"/><mass value="3.2286"/><inertia ixx="0.0109815" ixy="0" ixz="-0.00446605" iyy="0.0159214" iyz="0" izz="0.0110296"/></inertial>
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
    <inertial><origin xyz="-0.0205053 0.0358843 0"/><mass value="3.5879"/><inertia ixx="0.0116316" ixy="0.00250992" ixz="0" iyy="0.00681892" iyz="0" izz="0.0126251"/></inertial>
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
    <inertial><origin xyz="0 0 -0.13"/><mass value="1.22595"/><inertia ixx="0.00783328" ixy="0" ixz="0" iyy="0.00783328" iyz="0" izz="0.00185424"/></inertial>
    <visual><origin xyz="0 0 -0.13"/><geometry><cylinder radius="0.055" length="0.26"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.13"/><geometry><cylinder radius="0.055" length="0.26"/></geometry></collision>
  </link>

  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.6100" effort="12"/>
  </joint>
  <link name="panda_link6">
    <inertial><origin xyz="0.0196602 0 0"/><mass value="1.66656"/><inertia ixx="0.00213824" ixy="0" ixz="0" iyy="0.00315007" iyz="0" izz="0.00293939"/></inertial>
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
    <inertial><origin xyz="0 0 0.045"/><mass value="0.735522"/><inertia ixx="0.00111401" ixy="0" ixz="0" iyy="0.00111401" iyz="0" izz="0.000744716"/></inertial>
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
    <inertial><origin xyz="0 0 0.018"/><mass value="0.73"/><inertia ixx="0.00261735" ixy="0" ixz="0" iyy="0.000403021" iyz="0" izz="0.00265233"/></inertial>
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
    <inertial><origin xyz="0 0.009 0.0784"/><mass value="0.015"/><inertia ixx="4.05e-06" ixy="0" ixz="0" iyy="4.25e-06" iyz="0" izz="1.01e-06"/></inertial>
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
    <inertial><origin xyz="0 -0.009 0.0784"/><mass value="0.015"/><inertia ixx="4.05e-06" ixy="0" ixz="0" iyy="4.25e-06" iyz="0" izz="1.01e-06"/></inertial>
    <visual><origin xyz="0 -0.009 0.0784"/><geometry><box size="0.022 0.018 0.054"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 -0.009 0.0784"/><geometry><box size="0.022 0.018 0.054"/></geometry></collision>
  </link>
</robot>
