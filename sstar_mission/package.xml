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
  <depend>yaml-cpp</depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>graphviz</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
</package>
