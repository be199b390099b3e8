cmake_minimum_required(VERSION 3.10)
project(sstar_msgs)

find_package(catkin REQUIRED COMPONENTS
  actionlib_msgs
  geometry_msgs
  message_generation
  roscpp_serialization
  std_msgs
)

add_message_files(
  FILES
  BehaviourStatus.msg
  BehaviourStatusArray.msg
  BumperState.msg
  Diagnostic.msg
  ExceptionRecord.msg
  Field.msg
  LocomotorCommand.msg
  LocomotorStatus.msg
  MastCommand.msg
  MastStatus.msg
  MissionStatus.msg
  RepresentationState.msg
  RepresentationStateArray.msg
  TraceEvent.msg
)

add_service_files(
  FILES
  EstimateLocomotorCommand.srv
  EstimateMastCommand.srv
)

add_action_files(
  FILES
  ExecuteMission.action
)

generate_messages(
  DEPENDENCIES
  actionlib_msgs
  geometry_msgs
  std_msgs
)

catkin_package(
  CATKIN_DEPENDS actionlib_msgs geometry_msgs message_runtime std_msgs
)

if(CATKIN_ENABLE_TESTING)
  # Compiles the generated C++ headers and round-trips messages through
  # ros::serialization (roscpp_serialization, a test dependency).
  include_directories(${catkin_INCLUDE_DIRS})
  catkin_add_gtest(${PROJECT_NAME}_test_messages test/test_messages.cpp)
  if(TARGET ${PROJECT_NAME}_test_messages)
    target_compile_features(${PROJECT_NAME}_test_messages PRIVATE cxx_std_17)
    target_link_libraries(${PROJECT_NAME}_test_messages ${catkin_LIBRARIES})
    add_dependencies(${PROJECT_NAME}_test_messages
      ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  endif()
endif()
