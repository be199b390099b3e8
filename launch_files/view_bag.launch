<!-- Watch a recorded run offline: `roslaunch sstar_launch view_bag.launch bag:=/path/run.bag`.
     Plays the bag and publishes its clock (rosbag play with clock), loads the rover's URDF
     for the RobotModel display, and opens rviz with launch_files/rviz/sstar.rviz.
     The reduced-rate images that record.launch stores (image_throttled) are
     played back under their live names (image_raw), so the same rviz
     configuration shows live runs and bags. -->
<launch>
  <arg name="bag"/>
  <arg name="rover" default="rover"/>
  <arg name="urdf" default="$(find sstar_description)/urdf/sstar_rover.urdf"/>
  <!-- Playback speed; loop:=true plays it again and again. -->
  <arg name="rate" default="1.0"/>
  <arg name="loop" default="false"/>
  <arg name="rviz_config" default="$(find sstar_launch)/rviz/sstar.rviz"/>
  <arg name="loop_option" value="$(eval '--loop' if arg('loop') else '')"/>

  <param name="/use_sim_time" value="true"/>
  <param name="$(arg rover)/robot_description" textfile="$(arg urdf)"/>
  <node pkg="rosbag" type="play" name="play" output="screen" required="true"
        args="--clock --rate=$(arg rate) $(arg loop_option) $(arg bag)
              /$(arg rover)/stereo/left/image_throttled:=/$(arg rover)/stereo/left/image_raw
              /$(arg rover)/stereo/right/image_throttled:=/$(arg rover)/stereo/right/image_raw"/>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
