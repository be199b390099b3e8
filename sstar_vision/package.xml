<?xml version="1.0"?>
<package format="2">
  <name>sstar_vision</name>
  <version>0.1.0</version>
  <description>
    Image processing of the S* mission executive (ROS-free, OpenCV):
    Laplacian images, stereo disparity and depth, colour targets and
    patterned landmarks with bearing and range, panoramas from mast
    snapshots, and an occupancy grid from sonar ranges.
  </description>
  <maintainer email="sstar@example.org">S* maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>libopencv-dev</depend>
  <!-- The tests and the benchmark render their images with the simulator
       and read the rover's cameras from its URDF. -->
  <test_depend>gtest</test_depend>
  <test_depend>sstar_sim</test_depend>
  <test_depend>sstar_description</test_depend>
</package>
