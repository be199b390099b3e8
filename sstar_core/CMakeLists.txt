cmake_minimum_required(VERSION 3.10)
project(sstar_core)

find_package(catkin REQUIRED)
find_package(Threads REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES sstar_core
)

set(SSTAR_CORE_SOURCES
  src/completion.cpp
  src/exception.cpp
  src/instance.cpp
  src/manifest.cpp
  src/network.cpp
  src/predicate.cpp
  src/registry.cpp
  src/representation.cpp
  src/status.cpp
  src/time.cpp
  src/trace.cpp
  src/value.cpp
)

# The runtime library (no ROS).
add_library(sstar_core ${SSTAR_CORE_SOURCES})
target_include_directories(sstar_core PUBLIC include)
target_compile_features(sstar_core PUBLIC cxx_std_17)
target_compile_options(sstar_core PRIVATE -Wall -Wextra)
target_link_libraries(sstar_core Threads::Threads)

# The thesis's reactive networks, built by hand: used by the demo and the tests.
add_library(sstar_core_examples examples/bump_and_turn.cpp examples/target_tracking.cpp)
target_include_directories(sstar_core_examples PUBLIC examples)
target_compile_options(sstar_core_examples PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
target_link_libraries(sstar_core_examples sstar_core)

add_executable(sstar_core_demo examples/demo.cpp)
target_link_libraries(sstar_core_demo sstar_core_examples)

install(TARGETS sstar_core sstar_core_examples sstar_core_demo
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  # Benchmarks (make bench): Google Benchmark, built on request only, never installed.
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    # A benchmark is run from the devel space, not installed.
    #catkin_lint: ignore uninstalled_target
    add_executable(sstar_core_bench EXCLUDE_FROM_ALL bench/runtime_bench.cpp)
    target_link_libraries(sstar_core_bench sstar_core benchmark::benchmark)
  endif()

  set(SSTAR_CORE_TESTS
    test/support.cpp
    test/clock_test.cpp
    test/completion_test.cpp
    test/examples_test.cpp
    test/group_test.cpp
    test/inhibition_test.cpp
    test/network_test.cpp
    test/predicate_test.cpp
    test/registry_test.cpp
    test/representation_test.cpp
    test/stress_test.cpp
    test/teardown_test.cpp
    test/temporal_test.cpp
    test/while_ensure_test.cpp
  )
  catkin_add_gtest(sstar_core_test ${SSTAR_CORE_TESTS})
  if(TARGET sstar_core_test)
    target_link_libraries(sstar_core_test sstar_core_examples GTest::gtest_main)
  endif()

  # The same tests (the 10k-behaviour stress test among them) against a
  # ThreadSanitizer build of the runtime and of GoogleTest. A report aborts
  # the run (halt_on_error), which leaves no result file: catkin counts that
  # as a failure.
  option(SSTAR_TSAN_TESTS "Build and run the tests against a ThreadSanitizer build" ON)
  find_path(SSTAR_GTEST_DIR src/gtest-all.cc
    PATHS /usr/src/googletest/googletest /usr/src/gtest NO_DEFAULT_PATH)
  if(SSTAR_TSAN_TESTS AND SSTAR_GTEST_DIR)
    add_library(sstar_gtest_tsan STATIC EXCLUDE_FROM_ALL
      ${SSTAR_GTEST_DIR}/src/gtest-all.cc ${SSTAR_GTEST_DIR}/src/gtest_main.cc)
    target_include_directories(sstar_gtest_tsan SYSTEM PRIVATE ${SSTAR_GTEST_DIR}/include ${SSTAR_GTEST_DIR})
    target_compile_options(sstar_gtest_tsan PUBLIC -fsanitize=thread -fno-omit-frame-pointer)
    target_link_libraries(sstar_gtest_tsan PUBLIC -fsanitize=thread Threads::Threads)
    add_executable(sstar_core_tsan_test EXCLUDE_FROM_ALL ${SSTAR_CORE_SOURCES} ${SSTAR_CORE_TESTS}
      examples/bump_and_turn.cpp examples/target_tracking.cpp)
    target_include_directories(sstar_core_tsan_test PRIVATE include examples)
    target_include_directories(sstar_core_tsan_test SYSTEM PRIVATE ${SSTAR_GTEST_DIR}/include)
    target_compile_features(sstar_core_tsan_test PRIVATE cxx_std_17)
    target_compile_definitions(sstar_core_tsan_test PRIVATE SSTAR_UNDER_TSAN=1)
    target_link_libraries(sstar_core_tsan_test sstar_gtest_tsan)
    add_dependencies(tests sstar_core_tsan_test)
    find_program(SSTAR_SETARCH setarch)
    set(_sstar_tsan_prefix "")
    if(SSTAR_SETARCH)
      # TSan needs its fixed memory layout; some kernels' address-space
      # randomisation breaks it, so run with randomisation off.
      set(_sstar_tsan_prefix "${SSTAR_SETARCH} ${CMAKE_SYSTEM_PROCESSOR} -R ")
    endif()
    catkin_run_tests_target("gtest" sstar_core_tsan_test "gtest-sstar_core_tsan_test.xml"
      COMMAND "env TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 ${_sstar_tsan_prefix}$<TARGET_FILE:sstar_core_tsan_test> --gtest_output=xml:${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/gtest-sstar_core_tsan_test.xml"
      DEPENDENCIES sstar_core_tsan_test)
  endif()
endif()
