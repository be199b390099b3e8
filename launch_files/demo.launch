<!-- The main demo (make demo; launch_files/scripts/sstar_demo runs it):
     thesis 5.5.3's first mission, three targets found by vision in the
     simulator's stereo images, headless and faster than real time, recorded
     into a bag and a trace. The mission is sent by sstar_demo once it listens. -->
<launch>
  <arg name="out" doc="the directory for the bag and the trace"/>
  <arg name="real_time_factor" default="3.0"/>
  <arg name="world" default="$(find sstar_sim)/worlds/open_field.world.yaml"/>
  <include file="$(find sstar_launch)/mission.launch">
    <arg name="world" value="$(arg world)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="trace_file" value="$(arg out)/trace.jsonl"/>
  </include>
  <include file="$(find sstar_launch)/record.launch">
    <arg name="bag" value="$(arg out)/run.bag"/>
  </include>
</launch>
