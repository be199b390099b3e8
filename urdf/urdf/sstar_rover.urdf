<?xml version="1.0"?>
<!--
  The S* rover (thesis chapter 2): differential drive (left_wheel_joint,
  right_wheel_joint) with a rear ball caster, a 4-DOF camera mast
  (mast_lift_joint, then mast_yaw_joint, mast_pitch_joint, mast_roll_joint)
  carrying a stereo pair, a ring of 8 sonars and 4 bumpers.
  base_link is the midpoint of the wheel axle.

  Plain URDF (no xacro). Frames per REP 103 (x forward, y left, z up;
  camera optical frames z forward, x right, y down) and REP 120
  (base_footprint on the ground below base_link). Units: m, kg, rad, s.
  <sensor> elements are urdfdom sensor elements (urdf::parseSensor,
  urdf::parseRay); <range> inside <ray>, update_rate and <sstar_limits>
  are S* extensions that urdfdom ignores. Links named bumper_* are contact
  sensors. All of it is documented in ../README.md.
-->
<robot name="sstar_rover">

  <material name="body_grey"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="light_grey"><color rgba="0.80 0.80 0.80 1"/></material>
  <material name="bumper_yellow"><color rgba="0.95 0.75 0.10 1"/></material>
  <material name="sonar_gold"><color rgba="0.80 0.65 0.30 1"/></material>
  <material name="mast_silver"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="head_dark"><color rgba="0.20 0.22 0.25 1"/></material>
  <material name="camera_blue"><color rgba="0.10 0.25 0.60 1"/></material>

  <!-- ===== Base (REP 120) ===== -->
  <!-- On the ground, below base_link; no geometry (a frame). -->
  <link name="base_footprint"/>
  <!-- base_link at the wheel axle height (= wheel radius 0.08 m). -->
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
  </joint>
  <!-- Body: 0.4 x 0.3 x 0.15 m box, its centre 0.05 m behind base_link, bottom 0.04 m above the ground. -->
  <link name="base_link">
    <inertial>
      <origin xyz="-0.05 0 0.035" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.075" ixy="0" ixz="0" iyy="0.121667" iyz="0" izz="0.166667"/>
    </inertial>
    <visual>
      <origin xyz="-0.05 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.4 0.3 0.15"/></geometry>
      <material name="body_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.05 0 0.035" rpy="0 0 0"/>
      <geometry><box size="0.4 0.3 0.15"/></geometry>
    </collision>
  </link>

  <!-- ===== Drive ===== -->
  <link name="left_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000866667" ixy="0" ixz="0" iyy="0.0016" iyz="0" izz="0.000866667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.04"/></geometry>
      <material name="black"/>
    </visual>
    <visual name="spoke">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.042 0.02"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.04"/></geometry>
    </collision>
  </link>
  <!-- Driven left wheel: positive velocity rolls the rover forward. -->
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel_link"/>
    <origin xyz="0 0.18 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="10" velocity="6.25"/>
    <sstar_limits acceleration="10"/>
  </joint>
  <link name="right_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000866667" ixy="0" ixz="0" iyy="0.0016" iyz="0" izz="0.000866667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.04"/></geometry>
      <material name="black"/>
    </visual>
    <visual name="spoke">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.12 0.042 0.02"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.04"/></geometry>
    </collision>
  </link>
  <!-- Driven right wheel: positive velocity rolls the rover forward. -->
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel_link"/>
    <origin xyz="0 -0.18 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="10" velocity="6.25"/>
    <sstar_limits acceleration="10"/>
  </joint>

  <!-- Ball caster: a sphere in a socket under the rear of the body. Fixed joint: a
       ball has no swivel axis or orientation that matters, the simulator treats it
       as a frictionless support point. -->
  <link name="caster_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="3.6e-05" ixy="0" ixz="0" iyy="3.6e-05" iyz="0" izz="3.6e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
      <material name="light_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_link"/>
    <origin xyz="-0.2 0 -0.05" rpy="0 0 0"/>
  </joint>

  <!-- ===== Bumpers: contact sensors (links named bumper_*), a ring outside the wheels ===== -->
  <link name="bumper_front">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000821667" ixy="0" ixz="0" iyy="1.54167e-05" iyz="0" izz="0.000807083"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.44 0.06"/></geometry>
      <material name="bumper_yellow"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.44 0.06"/></geometry>
    </collision>
  </link>
  <joint name="bumper_front_joint" type="fixed">
    <parent link="base_link"/>
    <child link="bumper_front"/>
    <origin xyz="0.155 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bumper_rear">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000821667" ixy="0" ixz="0" iyy="1.54167e-05" iyz="0" izz="0.000807083"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.44 0.06"/></geometry>
      <material name="bumper_yellow"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.01 0.44 0.06"/></geometry>
    </collision>
  </link>
  <joint name="bumper_rear_joint" type="fixed">
    <parent link="base_link"/>
    <child link="bumper_rear"/>
    <origin xyz="-0.255 0 0" rpy="0 0 0"/>
  </joint>
  <link name="bumper_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.54167e-05" ixy="0" ixz="0" iyy="0.000681667" iyz="0" izz="0.000667083"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.01 0.06"/></geometry>
      <material name="bumper_yellow"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.01 0.06"/></geometry>
    </collision>
  </link>
  <joint name="bumper_left_joint" type="fixed">
    <parent link="base_link"/>
    <child link="bumper_left"/>
    <origin xyz="-0.05 0.215 0" rpy="0 0 0"/>
  </joint>
  <link name="bumper_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.54167e-05" ixy="0" ixz="0" iyy="0.000681667" iyz="0" izz="0.000667083"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.01 0.06"/></geometry>
      <material name="bumper_yellow"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.01 0.06"/></geometry>
    </collision>
  </link>
  <joint name="bumper_right_joint" type="fixed">
    <parent link="base_link"/>
    <child link="bumper_right"/>
    <origin xyz="-0.05 -0.215 0" rpy="0 0 0"/>
  </joint>

  <!-- ===== Sonar ring: sonar_i faces i*45 deg (counter-clockwise from the front), on the body surface;
       the link x axis is the sonar axis (sensor_msgs/Range convention). ===== -->
  <link name="sonar_0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="2.375e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
      <material name="sonar_gold"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="sonar_0_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_0"/>
    <origin xyz="0.15 0 0.09" rpy="0 0 0"/>
  </joint>
  <link name="sonar_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="2.375e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
      <material name="sonar_gold"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="sonar_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_1"/>
    <origin xyz="0.1 0.15 0.09" rpy="0 0 0.7853981633974483"/>
  </joint>
  <link name="sonar_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="2.375e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
      <material name="sonar_gold"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="sonar_2_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_2"/>
    <origin xyz="-0.05 0.15 0.09" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="sonar_3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="2.375e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
      <material name="sonar_gold"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="sonar_3_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_3"/>
    <origin xyz="-0.2 0.15 0.09" rpy="0 0 2.356194490192345"/>
  </joint>
  <link name="sonar_4">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="2.375e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
      <material name="sonar_gold"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="sonar_4_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_4"/>
    <origin xyz="-0.25 0 0.09" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="sonar_5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="2.375e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
      <material name="sonar_gold"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="sonar_5_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_5"/>
    <origin xyz="-0.2 -0.15 0.09" rpy="0 0 -2.356194490192345"/>
  </joint>
  <link name="sonar_6">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="2.375e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
      <material name="sonar_gold"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="sonar_6_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_6"/>
    <origin xyz="-0.05 -0.15 0.09" rpy="0 0 -1.5707963267948966"/>
  </joint>
  <link name="sonar_7">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="2.375e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
      <material name="sonar_gold"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="sonar_7_joint" type="fixed">
    <parent link="base_link"/>
    <child link="sonar_7"/>
    <origin xyz="0.1 -0.15 0.09" rpy="0 0 -0.7853981633974483"/>
  </joint>

  <!-- ===== Camera mast: outer tube on the body, telescoping inner tube (mast_lift_joint),
       then a pan-tilt-roll head: yaw (z), pitch (y, positive looks DOWN, REP 103), roll (x, about
       the line of sight). ===== -->
  <!-- Outer tube, from 0.12 m inside the body to 0.33 m above its top. -->
  <link name="mast_base_link">
    <inertial>
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0102188" ixy="0" ixz="0" iyy="0.0102188" iyz="0" izz="0.0001875"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.45"/></geometry>
      <material name="mast_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.45"/></geometry>
    </collision>
  </link>
  <joint name="mast_base_joint" type="fixed">
    <parent link="base_link"/>
    <child link="mast_base_link"/>
    <origin xyz="0.05 0 0.11" rpy="0 0 0"/>
  </joint>
  <!-- Inner tube: 0.45 m below the lift joint to 0.04 m above it (0.05 m overlap at full height). -->
  <link name="mast_link">
    <inertial>
      <origin xyz="0 0 -0.205" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0060268" ixy="0" ixz="0" iyy="0.0060268" iyz="0" izz="4.86e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.205" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.49"/></geometry>
      <material name="mast_silver"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.205" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.49"/></geometry>
    </collision>
  </link>
  <!-- Mast height: 0 = retracted, 0.40 m = fully raised. -->
  <joint name="mast_lift_joint" type="prismatic">
    <parent link="mast_base_link"/>
    <child link="mast_link"/>
    <origin xyz="0 0 0.33" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.4" effort="100" velocity="0.1"/>
    <sstar_limits acceleration="0.2"/>
  </joint>
  <!-- Pan unit. -->
  <link name="mast_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="5.375e-05" ixy="0" ixz="0" iyy="5.375e-05" iyz="0" izz="6.75e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
      <material name="head_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
    </collision>
  </link>
  <!-- Camera yaw (pan): positive turns the cameras to the left (counter-clockwise), +-170 deg. -->
  <joint name="mast_yaw_joint" type="revolute">
    <parent link="mast_link"/>
    <child link="mast_yaw_link"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="5" velocity="1"/>
    <sstar_limits acceleration="2"/>
  </joint>
  <!-- Tilt unit. -->
  <link name="mast_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="4.33333e-05" ixy="0" ixz="0" iyy="2.66667e-05" iyz="0" izz="4.33333e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.06 0.04"/></geometry>
      <material name="head_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.06 0.04"/></geometry>
    </collision>
  </link>
  <!-- Camera pitch (tilt) about +y: positive looks DOWN (REP 103); 45 deg up to 60 deg down. -->
  <joint name="mast_pitch_joint" type="revolute">
    <parent link="mast_yaw_link"/>
    <child link="mast_pitch_link"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7854" upper="1.0472" effort="3" velocity="1"/>
    <sstar_limits acceleration="2"/>
  </joint>
  <!-- Roll unit. -->
  <link name="mast_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="5.41667e-06" iyz="0" izz="5.41667e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.01"/></geometry>
      <material name="head_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.02" length="0.01"/></geometry>
    </collision>
  </link>
  <!-- Camera roll about the line of sight (+x): positive lowers the right camera; +-30 deg. -->
  <joint name="mast_roll_joint" type="revolute">
    <parent link="mast_pitch_link"/>
    <child link="mast_roll_link"/>
    <origin xyz="0.03 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5236" upper="0.5236" effort="2" velocity="0.5"/>
    <sstar_limits acceleration="1"/>
  </joint>
  <!-- Stereo bar. -->
  <link name="camera_bar_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.15"/>
      <inertia ixx="0.00041625" ixy="0" ixz="0" iyy="2.25e-05" iyz="0" izz="0.00041625"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.18 0.03"/></geometry>
      <material name="head_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.18 0.03"/></geometry>
    </collision>
  </link>
  <joint name="camera_bar_joint" type="fixed">
    <parent link="mast_roll_link"/>
    <child link="camera_bar_link"/>
    <origin xyz="0.025 0 0" rpy="0 0 0"/>
  </joint>

  <!-- ===== Stereo pair: baseline 0.12 m, left camera at +0.06 m (y), right at -0.06 m.
       <side>_camera_link: REP 103 body axes (x forward), origin at the optical centre;
       <side>_camera_optical_frame: z forward, x right, y down (rpy -pi/2 0 -pi/2). ===== -->
  <link name="left_camera_link">
    <inertial>
      <origin xyz="-0.01 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.76e-06" ixy="0" ixz="0" iyy="5.54667e-06" iyz="0" izz="5.54667e-06"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.012" length="0.02"/></geometry>
      <material name="camera_blue"/>
    </visual>
    <collision>
      <origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.012" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="left_camera_joint" type="fixed">
    <parent link="camera_bar_link"/>
    <child link="left_camera_link"/>
    <origin xyz="0.025 0.06 0" rpy="0 0 0"/>
  </joint>
  <link name="left_camera_optical_frame"/>
  <joint name="left_camera_optical_joint" type="fixed">
    <parent link="left_camera_link"/>
    <child link="left_camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="right_camera_link">
    <inertial>
      <origin xyz="-0.01 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="5.76e-06" ixy="0" ixz="0" iyy="5.54667e-06" iyz="0" izz="5.54667e-06"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.012" length="0.02"/></geometry>
      <material name="camera_blue"/>
    </visual>
    <collision>
      <origin xyz="-0.01 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.012" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="right_camera_joint" type="fixed">
    <parent link="camera_bar_link"/>
    <child link="right_camera_link"/>
    <origin xyz="0.025 -0.06 0" rpy="0 0 0"/>
  </joint>
  <link name="right_camera_optical_frame"/>
  <joint name="right_camera_optical_joint" type="fixed">
    <parent link="right_camera_link"/>
    <child link="right_camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <!-- ===== Sensors (urdfdom <sensor> elements) ===== -->
  <!-- Cameras: the sensor frame is the optical frame (origin identity). urdfdom 3.0 reads
       width, height, format, hfov, near, far as attributes of <image>; update_rate (Hz) is read
       by the S* simulator itself (urdfdom 3.0 does not parse it). -->
  <sensor name="left_camera" parent_link_name="left_camera_optical_frame" update_rate="10">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <camera>
      <image width="640" height="480" format="R8G8B8" hfov="1.0472" near="0.05" far="50"/>
    </camera>
  </sensor>
  <sensor name="right_camera" parent_link_name="right_camera_optical_frame" update_rate="10">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <camera>
      <image width="640" height="480" format="R8G8B8" hfov="1.0472" near="0.05" far="50"/>
    </camera>
  </sensor>
  <!-- Sonars: a cone of rays about the sonar link x axis, 30 deg wide (horizontal and vertical
       +-0.2618 rad, 5 x 5 rays), range 0.10 m to 4.00 m in 0.01 m steps (<range> is an S*
       extension, as in SDF; urdfdom ignores it). -->
  <sensor name="sonar_0" parent_link_name="sonar_0" update_rate="10">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <ray>
      <horizontal samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <vertical samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <range min="0.1" max="4" resolution="0.01"/>
    </ray>
  </sensor>
  <sensor name="sonar_1" parent_link_name="sonar_1" update_rate="10">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <ray>
      <horizontal samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <vertical samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <range min="0.1" max="4" resolution="0.01"/>
    </ray>
  </sensor>
  <sensor name="sonar_2" parent_link_name="sonar_2" update_rate="10">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <ray>
      <horizontal samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <vertical samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <range min="0.1" max="4" resolution="0.01"/>
    </ray>
  </sensor>
  <sensor name="sonar_3" parent_link_name="sonar_3" update_rate="10">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <ray>
      <horizontal samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <vertical samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <range min="0.1" max="4" resolution="0.01"/>
    </ray>
  </sensor>
  <sensor name="sonar_4" parent_link_name="sonar_4" update_rate="10">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <ray>
      <horizontal samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <vertical samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <range min="0.1" max="4" resolution="0.01"/>
    </ray>
  </sensor>
  <sensor name="sonar_5" parent_link_name="sonar_5" update_rate="10">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <ray>
      <horizontal samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <vertical samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <range min="0.1" max="4" resolution="0.01"/>
    </ray>
  </sensor>
  <sensor name="sonar_6" parent_link_name="sonar_6" update_rate="10">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <ray>
      <horizontal samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <vertical samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <range min="0.1" max="4" resolution="0.01"/>
    </ray>
  </sensor>
  <sensor name="sonar_7" parent_link_name="sonar_7" update_rate="10">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <ray>
      <horizontal samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <vertical samples="5" resolution="1" min_angle="-0.2618" max_angle="0.2618"/>
      <range min="0.1" max="4" resolution="0.01"/>
    </ray>
  </sensor>

</robot>
