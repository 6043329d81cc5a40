<launch>
  <!-- The trajectory follower with the goal inputs and the command mux: goals from rviz
       (/move_base_simple/goal) and the /move_base action, teleop on /teleop/cmd_vel, out
       to /cmd_vel. Its pose comes from the pose fusion (/omni_control/pose). -->
  <arg name="config" default="$(find omni_control)/config/follower.yaml"/>
  <arg name="pose_topic" default="/omni_control/pose"/>
  <node pkg="omni_control" type="follower_node" name="follower" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="pose_topic" value="$(arg pose_topic)"/>
  </node>
</launch>
