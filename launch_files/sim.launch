<!-- The rover simulator alone: `roslaunch sstar_launch sim.launch`.
     Starts the sim node (simulated time on /clock) and robot_state_publisher
     for the first rover. Topics and frames: docs/simulator.md ("The node"). -->
<launch>
  <!-- The world file (docs/world.md). -->
  <arg name="world" default="$(find sstar_sim)/worlds/target_field.world.yaml"/>
  <!-- The name (namespace, frame prefix) of the world's first rover. -->
  <arg name="rover" default="rover"/>
  <!-- How many rovers: -1 = the world's; more than the world has are placed
       on a grid beside the origin, named rover<N>. -->
  <arg name="rover_count" default="-1"/>
  <!-- Simulated seconds per wall second; 0 = as fast as possible. -->
  <arg name="real_time_factor" default="1.0"/>
  <arg name="seed" default="1"/>
  <arg name="urdf" default="$(find sstar_description)/urdf/sstar_rover.urdf"/>
  <!-- true: the sim node publishes every rover's link frames itself (for
       several rovers); false: robot_state_publisher does, for the first. -->
  <arg name="publish_link_tf" default="false"/>
  <arg name="camera_rate" default="0"/>

  <param name="/use_sim_time" value="true"/>
  <param name="$(arg rover)/robot_description" textfile="$(arg urdf)"/>

  <node pkg="sstar_sim" type="sim" name="sim" output="screen" required="true">
    <param name="world" value="$(arg world)"/>
    <param name="rover_count" value="$(arg rover_count)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="urdf" value="$(arg urdf)"/>
    <param name="publish_link_tf" value="$(arg publish_link_tf)"/>
    <param name="camera_rate" value="$(arg camera_rate)"/>
  </node>

  <group unless="$(arg publish_link_tf)" ns="$(arg rover)">
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
      <param name="tf_prefix" value="$(arg rover)"/>
      <param name="publish_frequency" value="50"/>
    </node>
  </group>
</launch>
