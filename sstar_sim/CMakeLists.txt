cmake_minimum_required(VERSION 3.10)
project(sstar_sim)

find_package(catkin REQUIRED COMPONENTS
  geometry_msgs
  nav_msgs
  rosgraph_msgs
  roscpp
  roslib
  sensor_msgs
  sstar_msgs
  tf2_msgs
  visualization_msgs
)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 REQUIRED)
find_package(urdfdom REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
find_package(PkgConfig REQUIRED)
# Bullet in its double-precision build (bullet-float64.pc, in the same
# libbullet-dev): single-precision GJK is off by up to 1.4 mm between a
# bumper plate and a long wall, too coarse for the 2 mm motion skin. Every
# target of the process that uses Bullet must link this same target (the
# float and double builds share symbol names).
pkg_check_modules(SSTAR_BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# The libraries are ROS-free (plain C++17); only the node uses ROS.
catkin_package(
  INCLUDE_DIRS include
  LIBRARIES sstar_sim_core sstar_sim_world sstar_sim_drive sstar_sim_collision sstar_sim_render
  CATKIN_DEPENDS geometry_msgs nav_msgs rosgraph_msgs roscpp sensor_msgs sstar_msgs
    visualization_msgs
)

# The world: the world file format (docs/world.md) and its loader. Plain
# C++17 with yaml-cpp, no ROS.
add_library(sstar_sim_world src/world.cpp)
target_include_directories(sstar_sim_world PUBLIC include)
target_link_libraries(sstar_sim_world yaml-cpp)
target_compile_features(sstar_sim_world PUBLIC cxx_std_17)
target_compile_options(sstar_sim_world PRIVATE -Wall -Wextra)

install(TARGETS sstar_sim_world
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)
install(DIRECTORY worlds
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

# The locomotion (differential and Ackermann drives, odometry) and the camera
# mast (docs/simulator.md). Plain C++17, no ROS, no dependencies.
add_library(sstar_sim_drive src/drive.cpp src/mast.cpp)
target_include_directories(sstar_sim_drive PUBLIC include)
target_compile_features(sstar_sim_drive PUBLIC cxx_std_17)
target_compile_options(sstar_sim_drive PRIVATE -Wall -Wextra)
install(TARGETS sstar_sim_drive
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

# The collision world (docs/simulator.md, "Collision and sonar"): Bullet
# shapes and broadphase, swept motion, bumpers, sonar cones. Imported
# includes are SYSTEM, so Bullet's own warnings stay out of -Wall -Wextra;
# collision.h does not include Bullet.
add_library(sstar_sim_collision src/collision.cpp)
target_include_directories(sstar_sim_collision PUBLIC include)
target_link_libraries(sstar_sim_collision PUBLIC sstar_sim_world Eigen3::Eigen PRIVATE PkgConfig::SSTAR_BULLET)
target_compile_features(sstar_sim_collision PUBLIC cxx_std_17)
target_compile_options(sstar_sim_collision PRIVATE -Wall -Wextra)
install(TARGETS sstar_sim_collision
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# The offscreen renderer: the stereo cameras and the bird's-eye view on
# OSMesa (llvmpipe), ROS-free. Only libOSMesa is linked, not libGL: the
# renderer fetches its GL entry points from OSMesa itself.
add_library(sstar_sim_render src/render.cpp)
target_include_directories(sstar_sim_render PUBLIC include)
target_include_directories(sstar_sim_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(sstar_sim_render PUBLIC sstar_sim_world Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA ${OpenCV_LIBS})
target_compile_features(sstar_sim_render PUBLIC cxx_std_17)
target_compile_options(sstar_sim_render PRIVATE -Wall -Wextra)
install(TARGETS sstar_sim_render
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
# The rover description read from its URDF (docs/simulator.md), and the
# simulator that steps every rover in a world.
add_library(sstar_sim_core src/rover_model.cpp src/simulator.cpp)
target_include_directories(sstar_sim_core PUBLIC include)
target_link_libraries(sstar_sim_core PUBLIC sstar_sim_world sstar_sim_drive sstar_sim_collision
  sstar_sim_render Eigen3::Eigen urdfdom::urdfdom_model urdfdom::urdfdom_sensor)
target_compile_features(sstar_sim_core PUBLIC cxx_std_17)
target_compile_options(sstar_sim_core PRIVATE -Wall -Wextra)

# The node (`rosrun sstar_sim sim`): the thin ROS adapter.
add_executable(sim src/node/sim_node.cpp src/node/world_markers.cpp)
target_include_directories(sim SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(sim sstar_sim_core PkgConfig::SSTAR_BULLET ${catkin_LIBRARIES})
target_compile_options(sim PRIVATE -Wall -Wextra)
add_dependencies(sim ${catkin_EXPORTED_TARGETS})

install(TARGETS sstar_sim_core sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

# Benchmarks (make bench, docs/simulator.md "Performance"): built on request
# only, run from the devel space, never installed. sstar_sim_bench is a plain
# harness (real-time factors); the component benchmarks use Google Benchmark.
# The render bench also writes sample images to /tmp/render_samples/.
find_package(benchmark QUIET)
#catkin_lint: ignore uninstalled_target
add_executable(sstar_sim_bench EXCLUDE_FROM_ALL bench/sim_bench.cpp)
target_link_libraries(sstar_sim_bench sstar_sim_core)
target_compile_options(sstar_sim_bench PRIVATE -Wall -Wextra)
target_compile_definitions(sstar_sim_bench PRIVATE SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  SSTAR_DESCRIPTION_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../urdf")
if(benchmark_FOUND)
  add_executable(sstar_sim_collision_bench EXCLUDE_FROM_ALL bench/collision_bench.cpp)
  target_link_libraries(sstar_sim_collision_bench sstar_sim_collision benchmark::benchmark)
  target_compile_options(sstar_sim_collision_bench PRIVATE -Wall -Wextra)
  target_compile_definitions(sstar_sim_collision_bench PRIVATE SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  add_executable(sstar_sim_render_bench EXCLUDE_FROM_ALL bench/render_bench.cpp)
  target_link_libraries(sstar_sim_render_bench sstar_sim_render benchmark::benchmark ${OpenCV_LIBS})
  target_include_directories(sstar_sim_render_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_options(sstar_sim_render_bench PRIVATE -Wall -Wextra)
  target_compile_definitions(sstar_sim_render_bench PRIVATE SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(sstar_sim_world_test test/world_test.cpp)
  if(TARGET sstar_sim_world_test)
    target_link_libraries(sstar_sim_world_test sstar_sim_world GTest::gtest_main)
    target_compile_definitions(sstar_sim_world_test PRIVATE
      SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  catkin_add_gtest(sstar_sim_drive_test test/drive_test.cpp test/mast_test.cpp)
  if(TARGET sstar_sim_drive_test)
    target_link_libraries(sstar_sim_drive_test sstar_sim_drive GTest::gtest_main)
    target_compile_options(sstar_sim_drive_test PRIVATE -Wall -Wextra)
  endif()
  catkin_add_gtest(sstar_sim_collision_test test/collision_test.cpp)
  if(TARGET sstar_sim_collision_test)
    target_link_libraries(sstar_sim_collision_test sstar_sim_collision PkgConfig::SSTAR_BULLET GTest::gtest_main)
    target_compile_options(sstar_sim_collision_test PRIVATE -Wall -Wextra)
    target_compile_definitions(sstar_sim_collision_test PRIVATE SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  catkin_add_gtest(sstar_sim_render_test test/render_test.cpp)
  if(TARGET sstar_sim_render_test)
    target_link_libraries(sstar_sim_render_test sstar_sim_render ${OpenCV_LIBS}
      GTest::gtest_main)
    target_include_directories(sstar_sim_render_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(sstar_sim_render_test PRIVATE
      SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  # The node's rostests are in sstar_launch (launch_files/test): they start
  # it with the launch file that users use.
  catkin_add_gtest(sstar_sim_core_test test/rover_model_test.cpp test/simulator_test.cpp)
  if(TARGET sstar_sim_core_test)
    target_link_libraries(sstar_sim_core_test sstar_sim_core GTest::gtest_main)
    target_compile_definitions(sstar_sim_core_test PRIVATE
      SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      SSTAR_DESCRIPTION_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../urdf")
  endif()
endif()
