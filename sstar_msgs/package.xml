<?xml version="1.0"?>
<package format="2">
  <name>sstar_msgs</name>
  <version>0.1.0</version>
  <description>
    Message and action definitions of the S* mission executive: mirrored
    representation state, behaviour statuses, exceptions and trace events of
    the executive, mission status and compiler diagnostics, rover locomotion
    and mast commands and status, bumper state, the time-estimate services,
    and the ExecuteMission action.
  </description>
  <maintainer email="sstar@example.org">S* maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>

  <test_depend>roscpp_serialization</test_depend>
</package>
