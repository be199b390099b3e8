cmake_minimum_required(VERSION 3.10)
project(sstar_sim)

find_package(catkin REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES sstar_sim_world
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

# --- drive (locomotion and mast) ---

# --- collision (Bullet: bumpers, motion, sonar) ---

# --- render (OSMesa: stereo cameras, bird's-eye view) ---

# --- simulator core ---
# The rover description read from its URDF (docs/simulator.md), and the
# simulator that steps every rover in a world.
find_package(urdfdom REQUIRED)
find_package(Eigen3 REQUIRED)
add_library(sstar_sim_core src/rover_model.cpp)
target_include_directories(sstar_sim_core PUBLIC include)
target_link_libraries(sstar_sim_core PUBLIC sstar_sim_world Eigen3::Eigen
  urdfdom::urdfdom_model urdfdom::urdfdom_sensor)
target_compile_features(sstar_sim_core PUBLIC cxx_std_17)
target_compile_options(sstar_sim_core PRIVATE -Wall -Wextra)
install(TARGETS sstar_sim_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(sstar_sim_world_test test/world_test.cpp)
  if(TARGET sstar_sim_world_test)
    target_link_libraries(sstar_sim_world_test sstar_sim_world GTest::gtest_main)
    target_compile_definitions(sstar_sim_world_test PRIVATE
      SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
  # --- drive tests ---
  # --- collision tests ---
  # --- render tests ---
  # --- simulator core tests ---
  catkin_add_gtest(sstar_sim_core_test test/rover_model_test.cpp)
  if(TARGET sstar_sim_core_test)
    target_link_libraries(sstar_sim_core_test sstar_sim_core GTest::gtest_main)
    target_compile_definitions(sstar_sim_core_test PRIVATE
      SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
      SSTAR_DESCRIPTION_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../urdf")
  endif()
endif()
