<?xml version="1.0"?>
<package format="2">
  <name>sstar_mission</name>
  <version>0.1.0</version>
  <description>
    The S* mission language compiler (mission source to behaviour network,
    with diagnostics) and the mission executive node that serves the
    ExecuteMission action and runs the compiled network.
  </description>
  <maintainer email="sstar@example.org">S* maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>sstar_core</depend>
  <!-- mapping.h holds an sstar_vision OccupancyGrid: exported. -->
  <depend>sstar_vision</depend>
  <depend>yaml-cpp</depend>
  <!-- For the executive node only: the libraries export no ROS. -->
  <build_depend>roscpp</build_depend>
  <exec_depend>roscpp</exec_depend>
  <build_depend>std_msgs</build_depend>
  <exec_depend>std_msgs</exec_depend>
  <build_depend>geometry_msgs</build_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <build_depend>nav_msgs</build_depend>
  <exec_depend>nav_msgs</exec_depend>
  <build_depend>sensor_msgs</build_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <build_depend>rosgraph_msgs</build_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <build_depend>visualization_msgs</build_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <build_depend>tf2_ros</build_depend>
  <exec_depend>tf2_ros</exec_depend>
  <build_depend>actionlib</build_depend>
  <exec_depend>actionlib</exec_depend>
  <build_depend>sstar_msgs</build_depend>
  <exec_depend>sstar_msgs</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>graphviz</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <!-- The landmark tests render the rover's cameras with the simulator. -->
  <test_depend>sstar_sim</test_depend>
</package>
