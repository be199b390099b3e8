cmake_minimum_required(VERSION 3.10)
project(sstar_launch)

find_package(catkin REQUIRED)

catkin_package()

install(FILES sim.launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  # Whole-node tests under simulated time (rostest starts its own master).
  find_package(rostest REQUIRED)
  add_rostest(test/sim_node.test)
  add_rostest(test/stereo.test)
  add_rostest(test/multi_rover.test)
endif()
