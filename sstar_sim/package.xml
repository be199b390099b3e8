<?xml version="1.0"?>
<package format="2">
  <name>sstar_sim</name>
  <version>0.1.0</version>
  <description>
    The rover simulator of the S* mission executive: rovers described by
    their URDF in a world file, differential and Ackermann drives, a 4-DOF
    camera mast, Bullet collision (bumpers, sonar), OSMesa stereo cameras,
    several rovers, simulated time. ROS-free libraries and the `sim` node.
  </description>
  <maintainer email="sstar@example.org">S* maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>yaml-cpp</depend>
  <depend>urdfdom</depend>
  <depend>eigen</depend>
  <depend>bullet</depend>
  <depend>libosmesa6-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>sstar_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>visualization_msgs</depend>
  <exec_depend>sstar_description</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <test_depend>gtest</test_depend>

</package>
