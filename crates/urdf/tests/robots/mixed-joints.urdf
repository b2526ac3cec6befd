<?xml version="1.0"?>
<!--
  A test robot for the oracle comparison only (not a spacecraft): every joint kind the loader
  accepts, oblique axes, rotated joint origins, a massive link on a fixed joint in the middle of a
  chain (merged into its parent, with bodies hanging below it), and two branches on the base.
  Coordinates in file order: a_rev, a_slide, a_cont, b_rev, b_slide.
-->
<robot name="mixed-joints">
  <link name="base">
    <inertial>
      <origin xyz="0.05 -0.03 0.02" rpy="0.1 0.2 -0.3"/>
      <mass value="80"/>
      <inertia ixx="12" ixy="0.5" ixz="-0.3" iyy="10" iyz="0.2" izz="14"/>
    </inertial>
  </link>
  <link name="a1">
    <inertial>
      <origin xyz="0.2 0.01 0.0" rpy="0 0.3 0"/>
      <mass value="6"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.3"/>
    </inertial>
  </link>
  <link name="a2">
    <inertial>
      <origin xyz="0.0 0.0 0.15" rpy="0.2 0 0.1"/>
      <mass value="4"/>
      <inertia ixx="0.05" ixy="0.001" ixz="0" iyy="0.05" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="a_camera">
    <inertial>
      <origin xyz="0.03 0.0 0.02" rpy="0 0 0.5"/>
      <mass value="2.5"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.007"/>
    </inertial>
  </link>
  <link name="a3">
    <inertial>
      <origin xyz="0.1 0.0 0.0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <link name="b1">
    <inertial>
      <origin xyz="0 0.3 0" rpy="0.4 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.25" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.25"/>
    </inertial>
  </link>
  <link name="b2">
    <inertial>
      <origin xyz="0 0.1 0.05" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.012"/>
    </inertial>
  </link>
  <link name="b_tip"/>
  <joint name="a_rev" type="revolute">
    <origin xyz="0.6 0.1 0.2" rpy="0.3 -0.2 0.5"/>
    <parent link="base"/>
    <child link="a1"/>
    <axis xyz="0.2 0.3 0.9"/>
    <limit lower="-3" upper="3" effort="50" velocity="1"/>
  </joint>
  <joint name="a_slide" type="prismatic">
    <origin xyz="0.4 0 0" rpy="0 0.4 0"/>
    <parent link="a1"/>
    <child link="a2"/>
    <axis xyz="0.6 0.0 0.8"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="0.2"/>
  </joint>
  <joint name="a_camera_mount" type="fixed">
    <origin xyz="0 0.05 0.3" rpy="0.2 0.1 0.7"/>
    <parent link="a2"/>
    <child link="a_camera"/>
  </joint>
  <joint name="a_cont" type="continuous">
    <origin xyz="0.1 0 0.05" rpy="0 0 0"/>
    <parent link="a_camera"/>
    <child link="a3"/>
    <axis xyz="1 1 0"/>
  </joint>
  <joint name="b_rev" type="revolute">
    <origin xyz="-0.2 0.5 0.1" rpy="-0.4 0 0.2"/>
    <parent link="base"/>
    <child link="b1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="1"/>
  </joint>
  <joint name="b_slide" type="prismatic">
    <origin xyz="0 0.6 0" rpy="0 0 0"/>
    <parent link="b1"/>
    <child link="b2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="0.3" effort="100" velocity="0.2"/>
  </joint>
  <joint name="b_tip_frame" type="fixed">
    <origin xyz="0 0.2 0" rpy="0 0 0"/>
    <parent link="b2"/>
    <child link="b_tip"/>
  </joint>
</robot>
