<?xml version="1.0"?>
<!--
  A 7-joint arm on a 500 kg satellite bus (free-floating spatial test robot).

  Plausible, documented parameters; NOT a real spacecraft. Sources of the numbers:
  - The bus is a mid-size satellite bus (~500 kg, ~1.5 m): mass and size typical of small-GEO /
    large-LEO platforms; its moments follow from a uniform 1.6 x 1.4 x 1.5 m box, rounded up,
    with small products of inertia and a CoM offset of a few cm (every real bus has both).
  - The arms are scaled between ERA (European Robotic Arm, 11 m, 630 kg) and the small
    on-orbit-servicing arms of ~2-3 m and 40-80 kg: link lengths give a reach of about 3.3 m,
    link masses 5-15 kg, each modelled as a solid aluminium-like tube (moments of a solid
    cylinder), with the CoM offset by a few mm to 1 cm from the tube axis (motors, harness) and
    principal axes turned by a few degrees to a few tenths of a radian.
  - Joint order follows a 7-DOF anthropomorphic arm (roll, pitch, roll, pitch, roll, pitch,
    roll), each link along its own z axis.
  - Limits are ±2π rad (the model ignores limits; they are written only for other tools).
  - The arm is mounted on the bus's +x face, 0.3 m above the centre, pointing along +x.
-->
<robot name="satellite-7dof">
  <!-- bus: 500 kg, a 1.6 x 1.4 x 1.5 m box (solid-box moments m(b²+c²)/12 = 175.4, 200.4, 188.3
       kg·m²), raised a little for propellant and harness (180, 205, 192 kg·m²) with products of
       inertia of a few kg·m² and a CoM 2-3 cm off the geometric centre, as a real bus's mass
       properties sheet shows after integration. -->
  <link name="bus">
    <inertial>
      <origin xyz="0.02 -0.015 0.03" rpy="0 0 0"/>
      <mass value="500"/>
      <inertia ixx="180" ixy="4" ixz="-2.5" iyy="205" iyz="1.5" izz="192"/>
    </inertial>
  </link>
  <!-- link1: 9 kg, a 0.25 m tube of radius 0.08 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0.5/0 cm off axis (motor and cabling), principal axes turned by rpy (0.0, 0.0, 0.3) -->
  <link name="link1">
    <inertial>
      <origin xyz="0.005 0 0.125" rpy="0 0 0.3"/>
      <mass value="9"/>
      <inertia ixx="0.061275" ixy="0" ixz="0" iyy="0.061275" iyz="0" izz="0.0288"/>
    </inertial>
  </link>
  <!-- link2: 15 kg, a 1.1 m tube of radius 0.07 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 1/-0.5 cm off axis (motor and cabling), principal axes turned by rpy (0.04, -0.02, 0.5) -->
  <link name="link2">
    <inertial>
      <origin xyz="0.01 -0.005 0.55" rpy="0.04 -0.02 0.5"/>
      <mass value="15"/>
      <inertia ixx="1.530875" ixy="0" ixz="0" iyy="1.530875" iyz="0" izz="0.03675"/>
    </inertial>
  </link>
  <!-- link3: 7 kg, a 0.2 m tube of radius 0.07 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0/0.8 cm off axis (motor and cabling), principal axes turned by rpy (0.1, 0.0, 0.0) -->
  <link name="link3">
    <inertial>
      <origin xyz="0 0.008 0.1" rpy="0.1 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.031908" ixy="0" ixz="0" iyy="0.031908" iyz="0" izz="0.01715"/>
    </inertial>
  </link>
  <!-- link4: 12 kg, a 1 m tube of radius 0.06 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, -1/0.4 cm off axis (motor and cabling), principal axes turned by rpy (-0.03, 0.05, -0.4) -->
  <link name="link4">
    <inertial>
      <origin xyz="-0.01 0.004 0.5" rpy="-0.03 0.05 -0.4"/>
      <mass value="12"/>
      <inertia ixx="1.0108" ixy="0" ixz="0" iyy="1.0108" iyz="0" izz="0.0216"/>
    </inertial>
  </link>
  <!-- link5: 6 kg, a 0.2 m tube of radius 0.06 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0.4/0 cm off axis (motor and cabling), principal axes turned by rpy (0.0, 0.1, 0.2) -->
  <link name="link5">
    <inertial>
      <origin xyz="0.004 0 0.1" rpy="0 0.1 0.2"/>
      <mass value="6"/>
      <inertia ixx="0.0254" ixy="0" ixz="0" iyy="0.0254" iyz="0" izz="0.0108"/>
    </inertial>
  </link>
  <!-- link6: 5 kg, a 0.2 m tube of radius 0.05 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0/-0.6 cm off axis (motor and cabling), principal axes turned by rpy (0.05, 0.0, -0.2) -->
  <link name="link6">
    <inertial>
      <origin xyz="0 -0.006 0.1" rpy="0.05 0 -0.2"/>
      <mass value="5"/>
      <inertia ixx="0.019792" ixy="0" ixz="0" iyy="0.019792" iyz="0" izz="0.00625"/>
    </inertial>
  </link>
  <!-- link7: 5 kg, a 0.15 m tube of radius 0.05 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0.3/0.3 cm off axis (motor and cabling), principal axes turned by rpy (0.0, -0.05, 0.6) -->
  <link name="link7">
    <inertial>
      <origin xyz="0.003 0.003 0.075" rpy="0 -0.05 0.6"/>
      <mass value="5"/>
      <inertia ixx="0.0125" ixy="0" ixz="0" iyy="0.0125" iyz="0" izz="0.00625"/>
    </inertial>
  </link>
  <!-- gripper: a 4 kg end effector on a fixed joint (merged into the last link) -->
  <link name="gripper">
    <inertial>
      <origin xyz="0 0.01 0.08" rpy="0 0 0.3"/>
      <mass value="4"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.012"/>
    </inertial>
  </link>
  <!-- tool: massless tool-centre-point frame 0.2 m beyond the gripper flange -->
  <link name="tool"/>
  <joint name="shoulder_roll" type="revolute">
    <origin xyz="0.8 0 0.3" rpy="0 1.570796 0"/>
    <parent link="bus"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="shoulder_pitch" type="revolute">
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <parent link="link1"/>
    <child link="link2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="upper_roll" type="revolute">
    <origin xyz="0 0 1.1" rpy="0 0 0"/>
    <parent link="link2"/>
    <child link="link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="elbow_pitch" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="link3"/>
    <child link="link4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="forearm_roll" type="revolute">
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <parent link="link4"/>
    <child link="link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="wrist_pitch" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="link5"/>
    <child link="link6"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="wrist_roll" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="link6"/>
    <child link="link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="gripper_mount" type="fixed">
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <parent link="link7"/>
    <child link="gripper"/>
  </joint>
  <joint name="tool_frame" type="fixed">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="gripper"/>
    <child link="tool"/>
  </joint>
</robot>
