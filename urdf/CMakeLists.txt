cmake_minimum_required(VERSION 3.10)
project(sstar_description)

find_package(catkin REQUIRED)

catkin_package()

install(DIRECTORY urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  # Debian's liburdfdom-dev ships its CMake config in
  # /usr/lib/<arch>/urdfdom/cmake (imported targets urdfdom::urdfdom_model,
  # urdfdom::urdfdom_sensor, ...; the sensor target brings TinyXML).
  find_package(urdfdom REQUIRED)
  catkin_add_gtest(${PROJECT_NAME}_test test/rover_urdf_test.cpp)
  if(TARGET ${PROJECT_NAME}_test)
    target_compile_features(${PROJECT_NAME}_test PRIVATE cxx_std_17)
    target_compile_definitions(${PROJECT_NAME}_test PRIVATE
      SSTAR_DESCRIPTION_URDF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/urdf")
    target_link_libraries(${PROJECT_NAME}_test urdfdom::urdfdom_model urdfdom::urdfdom_sensor
      GTest::gtest_main)
  endif()
endif()
