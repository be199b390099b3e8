cmake_minimum_required(VERSION 3.10)
project(sstar_launch)

find_package(catkin REQUIRED)

catkin_package()

install(FILES sim.launch mission.launch record.launch view_bag.launch demo.launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)
# The main demo (make demo): docs in the script.
catkin_install_python(PROGRAMS scripts/sstar_demo
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION}
)
install(DIRECTORY rviz config examples
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}
)

if(CATKIN_ENABLE_TESTING)
  # Whole-node tests under simulated time (rostest starts its own master).
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  # Every launch file parses and names packages and nodes that exist.
  roslaunch_add_file_check(sim.launch)
  roslaunch_add_file_check(record.launch)
  roslaunch_add_file_check(mission.launch)
  roslaunch_add_file_check(demo.launch out:=/tmp)
  roslaunch_add_file_check(view_bag.launch bag:=/dev/null)
  roslaunch_add_file_check(examples)
  add_rostest(test/sim_node.test)
  add_rostest(test/stereo.test)
  add_rostest(test/multi_rover.test)
  add_rostest(test/sim_errors.test)
  add_rostest(test/executive.test)
  add_rostest(test/executive_stale.test)
  add_rostest(test/executive_late.test)
  add_rostest(test/executive_joint_states.test)
  add_rostest(test/executive_tasks.test)
  add_rostest(test/executive_shutdown.test)
  add_rostest(test/tracking_explicit.test)
  add_rostest(test/tracking_phase.test)
  add_rostest(test/tracking_symbols.test)
  add_rostest(test/tracking_collisions.test)
  add_rostest(test/panorama.test)
  add_rostest(test/bump_and_turn.test)
  add_rostest(test/bump_and_turn_cluttered.test)
  add_rostest(test/ensure_5_5_5_behaviour.test)
  add_rostest(test/ensure_5_5_5_predicate.test)
  add_rostest(test/map.test)
  add_rostest(test/network_tracking_fig10.test)
  add_rostest(test/network_tracking_fig11.test)
endif()
