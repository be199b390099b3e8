<!-- The whole system: `roslaunch sstar_launch mission.launch mission:=FILE`.
     Starts the simulator, robot_state_publisher with the URDF and the
     executive (docs/executive.md) in the rover's namespace, which compiles
     and runs the mission file; `rviz:=true` watches it live. New missions
     can be published on /<rover>/mission or sent to /<rover>/execute_mission,
     network files on /<rover>/network. -->
<launch>
  <!-- The mission file to run at start ("" = none: wait for one). -->
  <arg name="mission" default=""/>
  <!-- Or a network file (docs/network_file.md), e.g. the thesis's figure 10
       or 11 in $(find sstar_mission)/networks/; not both. -->
  <arg name="network" default=""/>
  <arg name="world" default="$(find sstar_sim)/worlds/target_field.world.yaml"/>
  <arg name="rover" default="rover"/>
  <arg name="rover_count" default="-1"/>
  <!-- Simulated seconds per wall second; 0 = as fast as possible. -->
  <arg name="real_time_factor" default="1.0"/>
  <arg name="seed" default="1"/>
  <arg name="urdf" default="$(find sstar_description)/urdf/sstar_rover.urdf"/>
  <!-- The JSON Lines trace (docs/trace.md); "" = none. -->
  <arg name="trace_file" default=""/>
  <!-- The default behaviour ("" = Wander, "-" = none). -->
  <arg name="default_behaviour" default=""/>
  <!-- Which representation maps to which topic (docs/executive.md). -->
  <arg name="bindings" default="$(find sstar_launch)/config/sim_rover_bindings.yaml"/>
  <arg name="rviz" default="false"/>
  <!-- The target list (docs/executive.md, "Targets"): the target_field world's. -->
  <arg name="targets" default="$(find sstar_launch)/config/targets.yaml"/>
  <!-- The landmarks (docs/executive.md, "Landmarks and the panorama"). -->
  <arg name="landmarks" default="$(find sstar_launch)/config/landmarks.yaml"/>
  <!-- Build the occupancy map from sonar and odometry and publish it on
       /<rover>/map (docs/executive.md, "The occupancy map"). -->
  <arg name="map" default="true"/>

  <include file="$(find sstar_launch)/sim.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="rover" value="$(arg rover)"/>
    <arg name="rover_count" value="$(arg rover_count)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="urdf" value="$(arg urdf)"/>
  </include>

  <group ns="$(arg rover)">
    <node pkg="sstar_mission" type="executive" name="executive" output="screen" required="true">
      <rosparam command="load" file="$(arg bindings)"/>
      <rosparam command="load" file="$(arg targets)"/>
      <rosparam command="load" file="$(arg landmarks)"/>
      <param name="mission_file" value="$(arg mission)"/>
      <param name="network_file" value="$(arg network)"/>
      <param name="trace_file" value="$(arg trace_file)"/>
      <param name="default_behaviour" value="$(arg default_behaviour)"/>
      <param name="map/enabled" value="$(arg map)"/>
    </node>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find sstar_launch)/rviz/sstar.rviz"/>
</launch>
