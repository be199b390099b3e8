<!-- Thesis 5.5.3, third mission: the targets named by RED_TARGET and
     BLUE_TARGET.
     `roslaunch sstar_launch tracking_5_5_3_symbols.launch` (examples/; rviz:=true to watch,
     real_time_factor:=3 to run faster); checked by test/tracking_symbols.test. -->
<launch>
  <arg name="world" default="$(find sstar_sim)/worlds/open_field.world.yaml"/>
  <arg name="rover" default="rover"/>
  <arg name="rover_count" default="-1"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="rviz" default="false"/>
  <arg name="trace_file" default=""/>
  <!-- The mission run at start; the rostest passes "" and publishes it itself. -->
  <arg name="mission" default="$(find sstar_mission)/missions/tracking_5_5_3_symbols.sstar"/>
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
