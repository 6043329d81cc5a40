<launch>
  <!-- The trajectory follower with the goal inputs and the command mux: goals from rviz
       (/move_base_simple/goal) and the /move_base action, teleop on /teleop/cmd_vel, out
       to /cmd_vel. Its pose comes from the pose fusion (/omni_control/pose). -->
  <arg name="config" default="$(find omni_control)/config/follower.yaml"/>
  <arg name="pose_topic" default="/omni_control/pose"/>
  <arg name="goal_x" default="" doc="a goal in world to run at start; empty: wait for goals"/>
  <arg name="goal_y" default=""/>
  <arg name="goal_yaw" default="0.0"/>
  <arg name="manager" default="" doc="nodelet manager to load into; empty: a standalone node"/>
  <arg name="camera_steps" default="true"
       doc="lockstep: each camera frame gets a step of its own; false: steps at the rate only (the latency baseline)"/>
  <node name="follower" clear_params="true" output="screen" required="true"
        pkg="$(eval 'omni_control' if manager == '' else 'nodelet')"
        type="$(eval 'follower_node' if manager == '' else 'nodelet')"
        args="$(eval '' if manager == '' else 'load omni_control/Follower ' + manager)">
    <!-- A nodelet's loader needs no clock (the nodelet runs on its manager's): spare it the
         simulator's /clock traffic. -->
    <remap if="$(eval manager != '')" from="/clock" to="/clock_unused"/>
    <rosparam command="load" file="$(arg config)"/>
    <param name="pose_topic" value="$(arg pose_topic)"/>
    <param unless="$(arg camera_steps)" name="camera_sync_client" value="" type="str"/>
    <param if="$(eval goal_x != '' and goal_y != '')" name="goal_x" value="$(arg goal_x)" type="double"/>
    <param if="$(eval goal_x != '' and goal_y != '')" name="goal_y" value="$(arg goal_y)" type="double"/>
    <param if="$(eval goal_x != '' and goal_y != '')" name="goal_yaw" value="$(arg goal_yaw)" type="double"/>
  </node>
</launch>
