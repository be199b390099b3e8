<!-- Record a run into a bag, for view_bag.launch:
     `roslaunch sstar_launch record.launch bag:=/tmp/run.bag` beside a running simulator
     (and executive). Records tf, odometry, ground truth, joint states, sonar,
     bumpers, the locomotor and mast topics, the world markers, the stereo
     images at a reduced rate (throttled copies), and the executive's
     representation, status, exception, trace and network-marker topics, the
     occupancy map and the panorama. -->
<launch>
  <arg name="bag" default="$(env HOME)/sstar_run.bag"/>
  <arg name="rover" default="rover"/>
  <!-- Image rate in the bag (Hz): full-rate stereo at 640x480 is 18 MB/s. -->
  <arg name="image_rate" default="2.0"/>

  <group ns="$(arg rover)/stereo">
    <node pkg="topic_tools" type="throttle" name="throttle_left"
          args="messages left/image_raw $(arg image_rate) left/image_throttled"/>
    <node pkg="topic_tools" type="throttle" name="throttle_right"
          args="messages right/image_raw $(arg image_rate) right/image_throttled"/>
  </group>
  <node pkg="rosbag" type="record" name="record" output="screen"
        args="-O $(arg bag) --lz4
              /tf /tf_static /world_markers
              /$(arg rover)/odom /$(arg rover)/ground_truth /$(arg rover)/joint_states
              /$(arg rover)/bumpers /$(arg rover)/locomotor/status /$(arg rover)/locomotor/command
              /$(arg rover)/mast/status /$(arg rover)/mast/command /$(arg rover)/cmd_vel
              /$(arg rover)/stereo/left/camera_info /$(arg rover)/stereo/right/camera_info
              /$(arg rover)/stereo/left/image_throttled /$(arg rover)/stereo/right/image_throttled
              /$(arg rover)/mission /$(arg rover)/network /$(arg rover)/mission_status /$(arg rover)/exceptions
              /$(arg rover)/trace /$(arg rover)/network_state /$(arg rover)/network_markers
              /$(arg rover)/map /$(arg rover)/map_metadata /$(arg rover)/panorama
              -e '/$(arg rover)/sonar/.*|/$(arg rover)/representations/.*|/$(arg rover)/status/.*'"/>
</launch>
