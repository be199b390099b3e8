cmake_minimum_required(VERSION 3.10)
project(sstar_vision)

find_package(catkin REQUIRED)
# The library is ROS-free: OpenCV only (core, imgproc for colour, filters
# and blobs, calib3d for the stereo matchers).
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES sstar_vision
  DEPENDS OpenCV
)

# The image processing of the vision package (docs/vision.md): Laplacian
# images, stereo disparity and depth, colour targets and landmarks with
# their ranges, panoramas, and the occupancy grid from sonar.
add_library(sstar_vision
  src/camera.cpp
  src/colour.cpp
  src/landmark.cpp
  src/laplacian.cpp
  src/occupancy_grid.cpp
  src/panorama.cpp
  src/pipeline.cpp
  src/range.cpp
  src/stereo.cpp
  src/target.cpp
)
target_include_directories(sstar_vision PUBLIC include)
target_link_libraries(sstar_vision PUBLIC ${OpenCV_LIBS})
target_compile_features(sstar_vision PUBLIC cxx_std_17)
target_compile_options(sstar_vision PRIVATE -Wall -Wextra)

install(TARGETS sstar_vision
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)

# The tests and the benchmark render their images with the simulator
# (sstar_sim, a test dependency only): its renderer, worlds and rover model.
if(CATKIN_ENABLE_TESTING)
  find_package(sstar_sim REQUIRED)

  catkin_add_gtest(sstar_vision_test
    test/sim_fixture.cpp
    test/camera_test.cpp
    test/laplacian_test.cpp
    test/stereo_test.cpp
    test/target_test.cpp
    test/landmark_test.cpp
    test/panorama_test.cpp
    test/occupancy_grid_test.cpp
    test/pipeline_test.cpp
  )
  if(TARGET sstar_vision_test)
    # opencv_imgcodecs: the tests write a texture image for the worlds they
    # build (OpenCV's config defines a target for every module).
    target_link_libraries(sstar_vision_test sstar_vision ${sstar_sim_LIBRARIES} opencv_imgcodecs
      GTest::gtest_main)
    target_include_directories(sstar_vision_test SYSTEM PRIVATE ${sstar_sim_INCLUDE_DIRS})
    target_compile_options(sstar_vision_test PRIVATE -Wall -Wextra)
    target_compile_definitions(sstar_vision_test PRIVATE
      SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../sstar_sim"
      SSTAR_DESCRIPTION_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../urdf")
  endif()

  # The benchmark (Google Benchmark; docs/vision.md "Performance"): built on
  # request only, run from the devel space, never installed.
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    #catkin_lint: ignore uninstalled_target
    add_executable(sstar_vision_bench EXCLUDE_FROM_ALL bench/vision_bench.cpp test/sim_fixture.cpp)
    target_link_libraries(sstar_vision_bench sstar_vision ${sstar_sim_LIBRARIES} opencv_imgcodecs
      benchmark::benchmark)
    target_include_directories(sstar_vision_bench SYSTEM PRIVATE ${sstar_sim_INCLUDE_DIRS})
    target_compile_options(sstar_vision_bench PRIVATE -Wall -Wextra)
    target_compile_definitions(sstar_vision_bench PRIVATE
      SSTAR_SIM_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../sstar_sim"
      SSTAR_DESCRIPTION_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../urdf")
  endif()
endif()
