<!-- Thesis figure 10 (5.5.1), behaviour-based target tracking: a network
     file, no mission; SelectCurrentTarget, ScanForTarget, TrackTarget,
     GoToTarget and UpdateTargetList chain through the representations
     until every target is analysed (docs/network_file.md).
     `roslaunch sstar_launch fig10_target_tracking.launch` (examples/; rviz:=true to watch,
     real_time_factor:=3 to run faster); checked by test/network_tracking_fig10.test. -->
<launch>
  <arg name="world" default="$(find sstar_sim)/worlds/open_field.world.yaml"/>
  <arg name="rover" default="rover"/>
  <arg name="rover_count" default="-1"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="rviz" default="false"/>
  <arg name="trace_file" default=""/>
  <!-- The network file run at start; the rostest passes "" and publishes it itself. -->
  <arg name="network" default="$(find sstar_mission)/networks/target_tracking_fig10.network.yaml"/>
  <include file="$(find sstar_launch)/mission.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rover" value="$(arg rover)"/>
    <arg name="rover_count" value="$(arg rover_count)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="trace_file" value="$(arg trace_file)"/>
    <arg name="network" value="$(arg network)"/>
  </include>
</launch>
