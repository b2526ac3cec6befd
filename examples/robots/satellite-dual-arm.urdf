<?xml version="1.0"?>
<!--
  Two arms (7 and 6 joints) on one 500 kg satellite bus, plus a fixed antenna (free-floating spatial test robot).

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
  - Arm A (7 joints, prefix a_) is mounted on the +x face at y = +0.4 m; arm B (6 joints,
    prefix b_) on the +y face at x = -0.3 m, pointing along +y; arm B's first axis is tilted
    by 0.1 rad and its last one is across the link (x), to exercise arbitrary axes.
  - A 25 kg antenna reflector on a fixed joint (a 1.2 m dish, thin-disc moments m r²/4, m r²/2)
    is merged into the bus.
-->
<robot name="satellite-dual-arm">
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
  <!-- antenna: 25 kg dish of radius 0.6 m (thin disc m r²/4, m r²/4, m r²/2), on a 0.3 m boom -->
  <link name="antenna">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0.2 0"/>
      <mass value="25"/>
      <inertia ixx="2.25" ixy="0" ixz="0" iyy="2.25" iyz="0" izz="4.5"/>
    </inertial>
  </link>
  <!-- a_link1: 9 kg, a 0.25 m tube of radius 0.08 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0.5/0 cm off axis (motor and cabling), principal axes turned by rpy (0.0, 0.0, 0.3) -->
  <link name="a_link1">
    <inertial>
      <origin xyz="0.005 0 0.125" rpy="0 0 0.3"/>
      <mass value="9"/>
      <inertia ixx="0.061275" ixy="0" ixz="0" iyy="0.061275" iyz="0" izz="0.0288"/>
    </inertial>
  </link>
  <!-- a_link2: 15 kg, a 1.1 m tube of radius 0.07 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 1/-0.5 cm off axis (motor and cabling), principal axes turned by rpy (0.04, -0.02, 0.5) -->
  <link name="a_link2">
    <inertial>
      <origin xyz="0.01 -0.005 0.55" rpy="0.04 -0.02 0.5"/>
      <mass value="15"/>
      <inertia ixx="1.530875" ixy="0" ixz="0" iyy="1.530875" iyz="0" izz="0.03675"/>
    </inertial>
  </link>
  <!-- a_link3: 7 kg, a 0.2 m tube of radius 0.07 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0/0.8 cm off axis (motor and cabling), principal axes turned by rpy (0.1, 0.0, 0.0) -->
  <link name="a_link3">
    <inertial>
      <origin xyz="0 0.008 0.1" rpy="0.1 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.031908" ixy="0" ixz="0" iyy="0.031908" iyz="0" izz="0.01715"/>
    </inertial>
  </link>
  <!-- a_link4: 12 kg, a 1 m tube of radius 0.06 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, -1/0.4 cm off axis (motor and cabling), principal axes turned by rpy (-0.03, 0.05, -0.4) -->
  <link name="a_link4">
    <inertial>
      <origin xyz="-0.01 0.004 0.5" rpy="-0.03 0.05 -0.4"/>
      <mass value="12"/>
      <inertia ixx="1.0108" ixy="0" ixz="0" iyy="1.0108" iyz="0" izz="0.0216"/>
    </inertial>
  </link>
  <!-- a_link5: 6 kg, a 0.2 m tube of radius 0.06 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0.4/0 cm off axis (motor and cabling), principal axes turned by rpy (0.0, 0.1, 0.2) -->
  <link name="a_link5">
    <inertial>
      <origin xyz="0.004 0 0.1" rpy="0 0.1 0.2"/>
      <mass value="6"/>
      <inertia ixx="0.0254" ixy="0" ixz="0" iyy="0.0254" iyz="0" izz="0.0108"/>
    </inertial>
  </link>
  <!-- a_link6: 5 kg, a 0.2 m tube of radius 0.05 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0/-0.6 cm off axis (motor and cabling), principal axes turned by rpy (0.05, 0.0, -0.2) -->
  <link name="a_link6">
    <inertial>
      <origin xyz="0 -0.006 0.1" rpy="0.05 0 -0.2"/>
      <mass value="5"/>
      <inertia ixx="0.019792" ixy="0" ixz="0" iyy="0.019792" iyz="0" izz="0.00625"/>
    </inertial>
  </link>
  <!-- a_link7: 5 kg, a 0.15 m tube of radius 0.05 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0.3/0.3 cm off axis (motor and cabling), principal axes turned by rpy (0.0, -0.05, 0.6) -->
  <link name="a_link7">
    <inertial>
      <origin xyz="0.003 0.003 0.075" rpy="0 -0.05 0.6"/>
      <mass value="5"/>
      <inertia ixx="0.0125" ixy="0" ixz="0" iyy="0.0125" iyz="0" izz="0.00625"/>
    </inertial>
  </link>
  <!-- a_gripper: a 4 kg end effector on a fixed joint (merged into the last link) -->
  <link name="a_gripper">
    <inertial>
      <origin xyz="0 0.01 0.08" rpy="0 0 0.3"/>
      <mass value="4"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.012"/>
    </inertial>
  </link>
  <!-- a_tool: massless tool-centre-point frame 0.2 m beyond the gripper flange -->
  <link name="a_tool"/>
  <!-- b_link1: 10 kg, a 0.25 m tube of radius 0.08 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0.4/0.2 cm off axis (motor and cabling), principal axes turned by rpy (0.0, 0.0, -0.2) -->
  <link name="b_link1">
    <inertial>
      <origin xyz="0.004 0.002 0.125" rpy="0 0 -0.2"/>
      <mass value="10"/>
      <inertia ixx="0.068083" ixy="0" ixz="0" iyy="0.068083" iyz="0" izz="0.032"/>
    </inertial>
  </link>
  <!-- b_link2: 14 kg, a 1 m tube of radius 0.07 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0.8/0 cm off axis (motor and cabling), principal axes turned by rpy (0.02, 0.03, 0.1) -->
  <link name="b_link2">
    <inertial>
      <origin xyz="0.008 0 0.5" rpy="0.02 0.03 0.1"/>
      <mass value="14"/>
      <inertia ixx="1.183817" ixy="0" ixz="0" iyy="1.183817" iyz="0" izz="0.0343"/>
    </inertial>
  </link>
  <!-- b_link3: 11 kg, a 0.95 m tube of radius 0.06 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0/-0.7 cm off axis (motor and cabling), principal axes turned by rpy (-0.04, 0.0, 0.3) -->
  <link name="b_link3">
    <inertial>
      <origin xyz="0 -0.007 0.475" rpy="-0.04 0 0.3"/>
      <mass value="11"/>
      <inertia ixx="0.837192" ixy="0" ixz="0" iyy="0.837192" iyz="0" izz="0.0198"/>
    </inertial>
  </link>
  <!-- b_link4: 6 kg, a 0.2 m tube of radius 0.05 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0.5/0 cm off axis (motor and cabling), principal axes turned by rpy (0.0, 0.06, 0.0) -->
  <link name="b_link4">
    <inertial>
      <origin xyz="0.005 0 0.1" rpy="0 0.06 0"/>
      <mass value="6"/>
      <inertia ixx="0.02375" ixy="0" ixz="0" iyy="0.02375" iyz="0" izz="0.0075"/>
    </inertial>
  </link>
  <!-- b_link5: 5 kg, a 0.2 m tube of radius 0.05 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0/0.4 cm off axis (motor and cabling), principal axes turned by rpy (0.1, 0.0, 0.4) -->
  <link name="b_link5">
    <inertial>
      <origin xyz="0 0.004 0.1" rpy="0.1 0 0.4"/>
      <mass value="5"/>
      <inertia ixx="0.019792" ixy="0" ixz="0" iyy="0.019792" iyz="0" izz="0.00625"/>
    </inertial>
  </link>
  <!-- b_link6: 5 kg, a 0.15 m tube of radius 0.05 m (solid-cylinder moments m(3r²+L²)/12, mr²/2); CoM at mid-length, 0.3/-0.2 cm off axis (motor and cabling), principal axes turned by rpy (0.0, -0.03, -0.5) -->
  <link name="b_link6">
    <inertial>
      <origin xyz="0.003 -0.002 0.075" rpy="0 -0.03 -0.5"/>
      <mass value="5"/>
      <inertia ixx="0.0125" ixy="0" ixz="0" iyy="0.0125" iyz="0" izz="0.00625"/>
    </inertial>
  </link>
  <!-- b_gripper: a 4 kg end effector on a fixed joint (merged into the last link) -->
  <link name="b_gripper">
    <inertial>
      <origin xyz="0 0.01 0.08" rpy="0 0 0.3"/>
      <mass value="4"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.012"/>
    </inertial>
  </link>
  <!-- b_tool: massless tool-centre-point frame 0.2 m beyond the gripper flange -->
  <link name="b_tool"/>
  <joint name="antenna_mount" type="fixed">
    <origin xyz="0 -0.2 1.05" rpy="0.1 0 0"/>
    <parent link="bus"/>
    <child link="antenna"/>
  </joint>
  <joint name="a_shoulder_roll" type="revolute">
    <origin xyz="0.8 0.4 0.3" rpy="0 1.570796 0"/>
    <parent link="bus"/>
    <child link="a_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="a_shoulder_pitch" type="revolute">
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <parent link="a_link1"/>
    <child link="a_link2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="a_upper_roll" type="revolute">
    <origin xyz="0 0 1.1" rpy="0 0 0"/>
    <parent link="a_link2"/>
    <child link="a_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="a_elbow_pitch" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="a_link3"/>
    <child link="a_link4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="a_forearm_roll" type="revolute">
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <parent link="a_link4"/>
    <child link="a_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="a_wrist_pitch" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="a_link5"/>
    <child link="a_link6"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="a_wrist_roll" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="a_link6"/>
    <child link="a_link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="a_gripper_mount" type="fixed">
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <parent link="a_link7"/>
    <child link="a_gripper"/>
  </joint>
  <joint name="a_tool_frame" type="fixed">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="a_gripper"/>
    <child link="a_tool"/>
  </joint>
  <joint name="b_shoulder_yaw" type="revolute">
    <origin xyz="-0.3 0.7 0.2" rpy="-1.570796 0 0"/>
    <parent link="bus"/>
    <child link="b_link1"/>
    <axis xyz="0 0.099504 0.995037"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="b_shoulder_pitch" type="revolute">
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <parent link="b_link1"/>
    <child link="b_link2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="b_elbow_pitch" type="revolute">
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <parent link="b_link2"/>
    <child link="b_link3"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="b_wrist_pitch" type="revolute">
    <origin xyz="0 0 0.95" rpy="0 0 0"/>
    <parent link="b_link3"/>
    <child link="b_link4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="b_wrist_roll" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="b_link4"/>
    <child link="b_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="b_wrist_yaw" type="revolute">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="b_link5"/>
    <child link="b_link6"/>
    <axis xyz="1 0 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="200" velocity="0.2"/>
  </joint>
  <joint name="b_gripper_mount" type="fixed">
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <parent link="b_link6"/>
    <child link="b_gripper"/>
  </joint>
  <joint name="b_tool_frame" type="fixed">
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <parent link="b_gripper"/>
    <child link="b_tool"/>
  </joint>
</robot>
