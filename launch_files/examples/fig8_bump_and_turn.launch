<!-- Thesis figure 8 (4.5), bump-and-turn: Wander drives for three minutes,
     the executive's Collide takes over on each bump and Wander resumes, in the
     kerbs world (kerbs the sonar misses). world:=.../cluttered.world.yaml
     rover:=rover1 rover_count:=1 runs it in the cluttered world.
     `roslaunch sstar_launch fig8_bump_and_turn.launch` (examples/; rviz:=true to watch,
     real_time_factor:=3 to run faster); checked by test/bump_and_turn.test. -->
<launch>
  <arg name="world" default="$(find sstar_sim)/worlds/kerbs.world.yaml"/>
  <arg name="rover" default="rover"/>
  <arg name="rover_count" default="-1"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="rviz" default="false"/>
  <arg name="trace_file" default=""/>
  <!-- The mission run at start; the rostest passes "" and publishes it itself. -->
  <arg name="mission" default="$(find sstar_mission)/missions/bump_and_turn_fig8.sstar"/>
  <include file="$(find sstar_launch)/mission.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rover" value="$(arg rover)"/>
    <arg name="rover_count" value="$(arg rover_count)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="trace_file" value="$(arg trace_file)"/>
    <arg name="mission" value="$(arg mission)"/>
  </include>
</launch>
