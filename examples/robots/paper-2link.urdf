<?xml version="1.0"?>
<!--
  SPEC §1's planar robot (Mei et al. 2026, Table 1) written as a spatial URDF.

  Every number from the paper: masses [40, 4, 3] kg, moments of inertia [16.67, 1.5, 1.5] kg·m²
  about z through each body's centre of mass, L0 = L1 = L2 = 1 m, Lc1 = Lc2 = 0.5 m, every joint
  axis along z.
  - The base frame is at the base's centre of mass; joint 1 sits L0 = 1 m along the base x axis.
  - Each link frame is at its joint; the link lies along its x axis with the CoM at Lc = 0.5 m and
    the next joint (or the tip) at L = 1 m.
  - Not in the paper (planar motion never excites them): the x and y moments. The base takes
    16.67 kg·m² about every axis (a compact bus); each link takes ixx = 0.2 kg·m² (a slender link
    about its own length) and iyy = izz, which satisfies the triangle inequality.
  - "tip" is a massless frame at the end of link 2 (the end effector), on a fixed joint.
  Base attitude and the joints are actuated in the attitude-controlled mode; the planar model's
  q0 is the yaw of the rotation-vector chart.
-->
<robot name="paper-2link">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="40"/>
      <inertia ixx="16.67" ixy="0" ixz="0" iyy="16.67" iyz="0" izz="16.67"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="1.5" iyz="0" izz="1.5"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="1.5" iyz="0" izz="1.5"/>
    </inertial>
  </link>
  <link name="tip"/>
  <joint name="joint1" type="continuous">
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="joint2" type="continuous">
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <parent link="link1"/>
    <child link="link2"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tip_frame" type="fixed">
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <parent link="link2"/>
    <child link="tip"/>
  </joint>
</robot>
