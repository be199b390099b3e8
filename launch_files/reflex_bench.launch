<!-- The reflex benchmark (make bench): the executive with only the bumpers
     and cmd_vel bound, a plain echo node, and the bench, which owns /clock.
     `roslaunch sstar_launch reflex_bench.launch` after building the targets
     sstar_mission_reflex_bench and sstar_mission_reflex_echo. -->
<launch>
  <param name="/use_sim_time" value="true"/>
  <group ns="rover">
    <node pkg="sstar_mission" type="executive" name="executive" output="log">
      <param name="default_behaviour" value="-"/>
      <rosparam>
        bindings:
          sensors:
            - {representation: CollisionSensor, type: bumpers, topic: bumpers, stale_after: 0}
          actuators:
            - {representation: Locomotor, type: twist, topic: cmd_vel, rate: 0}
      </rosparam>
    </node>
  </group>
  <node ns="echo" pkg="sstar_mission" type="sstar_mission_reflex_echo" name="echo"/>
  <node pkg="sstar_mission" type="sstar_mission_reflex_bench" name="reflex_bench" output="screen"
        required="true">
    <param name="samples" value="200"/>
  </node>
</launch>
