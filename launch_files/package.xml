<?xml version="1.0"?>
<package format="2">
  <name>sstar_launch</name>
  <version>0.1.0</version>
  <description>
    Launch files and the rviz configuration of the S* mission executive.
  </description>
  <maintainer email="sstar@example.org">S* maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>sstar_sim</exec_depend>
  <exec_depend>sstar_mission</exec_depend>
  <exec_depend>sstar_description</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>topic_tools</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>actionlib</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>visualization_msgs</test_depend>
  <test_depend>sstar_msgs</test_depend>
  <test_depend>stereo_image_proc</test_depend>
  <test_depend>tf2_ros</test_depend>
  <test_depend>nav_msgs</test_depend>
  <test_depend>geometry_msgs</test_depend>
</package>
