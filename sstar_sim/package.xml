<?xml version="1.0"?>
<package format="2">
  <name>sstar_sim</name>
  <version>0.1.0</version>
  <description>
    The rover simulator of the S* mission executive: simulated locomotion
    (LocomotorCommand / LocomotorStatus) and camera mast (MastCommand), and
    the world file format with its loader (a ROS-free library).
  </description>
  <maintainer email="sstar@example.org">S* maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>yaml-cpp</depend>
  <test_depend>gtest</test_depend>
</package>
