<?xml version="1.0"?>
<package format="2">
  <name>sstar_description</name>
  <version>0.1.0</version>
  <description>
    The URDF description of the S* rover: a differential-drive rover and a
    car-like (Ackermann) variant, each with a 4-DOF camera mast carrying a
    stereo pair, a ring of sonars (urdfdom sensor elements) and bumpers.
  </description>
  <maintainer email="sstar@example.org">S* maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <test_depend>gtest</test_depend>
  <test_depend>urdfdom</test_depend>
  <test_depend>urdfdom_headers</test_depend>
  <test_depend>tinyxml</test_depend>
  <test_depend>liburdfdom-tools</test_depend>
</package>
