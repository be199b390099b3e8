cmake_minimum_required(VERSION 3.10)
project(sstar_mission)

# The libraries use sstar_core only; ROS is for the executive node.
find_package(catkin REQUIRED COMPONENTS sstar_core sstar_vision roscpp std_msgs geometry_msgs
  nav_msgs sensor_msgs rosgraph_msgs visualization_msgs tf2_ros actionlib sstar_msgs)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES sstar_mission_compiler sstar_mission_robot sstar_mission_executive
  CATKIN_DEPENDS sstar_core sstar_vision
)

include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

# The mission compiler (no ROS): source positions and diagnostics, lexer,
# parser, catalog (manifests, representations, symbols), units, elaboration
# into the intermediate graph, and its JSON/DOT exports.
add_library(sstar_mission_compiler
  src/compiler/catalog.cpp
  src/compiler/catalog_file.cpp
  src/compiler/compile.cpp
  src/compiler/diagnostics.cpp
  src/compiler/elaborate.cpp
  src/compiler/ir.cpp
  src/compiler/lexer.cpp
  src/compiler/netdot.cpp
  src/compiler/netplan.cpp
  src/compiler/network_file.cpp
  src/compiler/parser.cpp
  src/compiler/source.cpp
  src/compiler/units.cpp
)
target_include_directories(sstar_mission_compiler PUBLIC include)
target_link_libraries(sstar_mission_compiler ${sstar_core_LIBRARIES} yaml-cpp)
target_compile_features(sstar_mission_compiler PUBLIC cxx_std_17)
# Optimised at -O3, except in a Debug build: sstar_mission_bench compiles 1k to
# 1M occurrences 1-3% faster than at -O2, measured side by side (link-time
# optimisation, tried too, was 1-2% slower).
target_compile_options(sstar_mission_compiler PRIVATE -Wall -Wextra $<$<NOT:$<CONFIG:Debug>>:-O3>)
add_dependencies(sstar_mission_compiler ${catkin_EXPORTED_TARGETS})

# The robot as the network sees it (no ROS): its representations, the
# standard behaviours, target tracking and landmarks with sstar_vision, and
# the occupancy map (docs/executive.md). mapping.h holds an sstar_vision
# OccupancyGrid: sstar_vision is a public dependency.
add_library(sstar_mission_robot src/robot/robot.cpp src/robot/behaviours.cpp
  src/robot/targets.cpp src/robot/landmarks.cpp src/robot/mapping.cpp)
target_include_directories(sstar_mission_robot PUBLIC include)
target_link_libraries(sstar_mission_robot PUBLIC sstar_mission_compiler ${sstar_vision_LIBRARIES})
target_compile_options(sstar_mission_robot PRIVATE -Wall -Wextra)

# The executive without ROS: compiler + network + missions, the trace
# writer (docs/trace.md) and the stale-sensor watchdog.
add_library(sstar_mission_executive
  src/executive/executive.cpp
  src/executive/trace_writer.cpp
  src/executive/watchdog.cpp
)
target_include_directories(sstar_mission_executive PUBLIC include)
target_link_libraries(sstar_mission_executive PUBLIC sstar_mission_robot sstar_mission_compiler)
target_compile_options(sstar_mission_executive PRIVATE -Wall -Wextra)

# The executive node (rosrun sstar_mission executive): a thin ROS adapter.
add_executable(executive src/node/executive_node.cpp)
target_link_libraries(executive sstar_mission_executive ${catkin_LIBRARIES})
target_compile_options(executive PRIVATE -Wall -Wextra)
add_dependencies(executive ${catkin_EXPORTED_TARGETS})

# The command-line compiler: check a mission, print its graph or network.

add_executable(sstar_missionc src/tools/missionc.cpp)
target_link_libraries(sstar_missionc sstar_mission_robot sstar_mission_compiler)
target_compile_options(sstar_missionc PRIVATE -Wall -Wextra)

install(TARGETS sstar_mission_compiler sstar_mission_robot sstar_mission_executive sstar_missionc
  executive
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
# The thesis's missions and network files (sstar_launch's examples run them).
install(DIRECTORY missions networks
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
# The picture tools (docs/trace.md, docs/missionc.md): a trace's timeline,
# and a mission's graph and network as pictures (Python, matplotlib, dot).
catkin_install_python(PROGRAMS scripts/sstar_timeline scripts/sstar_pictures
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(sstar_mission_test
    test/catalog_test.cpp
    test/diagnostics_test.cpp
    test/executive_test.cpp
    test/elaborate_test.cpp
    test/golden_test.cpp
    test/ir_test.cpp
    test/landmarks_test.cpp
    test/lexer_test.cpp
    test/mapping_test.cpp
    test/missionc_test.cpp
    test/netplan_test.cpp
    test/network_file_test.cpp
    test/parser_test.cpp
    test/robot_test.cpp
    test/targets_test.cpp
    test/trace_writer_test.cpp
    test/units_test.cpp
  )
  if(TARGET sstar_mission_test)
    target_link_libraries(sstar_mission_test sstar_mission_compiler sstar_mission_executive
      ${sstar_vision_LIBRARIES} GTest::gtest_main)
    add_dependencies(sstar_mission_test sstar_missionc)
    target_compile_definitions(sstar_mission_test PRIVATE
      SSTAR_MISSION_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      SSTAR_MISSIONC="$<TARGET_FILE:sstar_missionc>")
    # The landmark tests render the rover's stereo pair in the target field
    # with the simulator (sstar_sim, a test dependency only) and read the
    # rover's URDF (test/landmark_rig.h).
    find_package(sstar_sim REQUIRED)
    target_link_libraries(sstar_mission_test ${sstar_sim_LIBRARIES})
    target_include_directories(sstar_mission_test SYSTEM PRIVATE ${sstar_sim_INCLUDE_DIRS})
    target_compile_definitions(sstar_mission_test PRIVATE
      SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../sstar_sim"
      SSTAR_DESCRIPTION_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../urdf")
  endif()
  # The picture tools' unittest, run through rostest so catkin collects it.
  find_package(rostest REQUIRED)
  add_rostest(test/tools.test DEPENDENCIES sstar_missionc)
endif()

# Benchmark harness (make bench): built on request only, never installed.
# A benchmark is run from the devel space, not installed.
#catkin_lint: ignore uninstalled_target
add_executable(sstar_mission_bench EXCLUDE_FROM_ALL bench/compiler_bench.cpp)
target_link_libraries(sstar_mission_bench sstar_mission_compiler)

# The reflex benchmark (make bench; launch_files/reflex_bench.launch): the
# executive's bumper-to-cmd_vel round trip against a plain roscpp echo node.
#catkin_lint: ignore uninstalled_target
add_executable(sstar_mission_reflex_bench EXCLUDE_FROM_ALL bench/reflex_bench.cpp)
target_link_libraries(sstar_mission_reflex_bench ${catkin_LIBRARIES})
add_dependencies(sstar_mission_reflex_bench ${catkin_EXPORTED_TARGETS})
#catkin_lint: ignore uninstalled_target
add_executable(sstar_mission_reflex_echo EXCLUDE_FROM_ALL bench/reflex_echo.cpp)
target_link_libraries(sstar_mission_reflex_echo ${catkin_LIBRARIES})
add_dependencies(sstar_mission_reflex_echo ${catkin_EXPORTED_TARGETS})
