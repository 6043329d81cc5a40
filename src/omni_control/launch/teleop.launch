<launch>
  <!-- Joystick teleop: joy_node (/joy) and teleop (/joy -> /teleop/cmd_vel, which the command
       mux takes in). -->
  <arg name="joy" default="true" doc="start joy_node (false: /joy comes from elsewhere)"/>
  <arg name="joy_dev" default="/dev/input/js0" doc="joystick device, or a FIFO of js_event records"/>
  <arg name="cmd_vel" default="teleop/cmd_vel" doc="where teleop's commands go"/>
  <arg name="config" default="$(find omni_control)/config/teleop.yaml"/>
  <arg name="manager" default="" doc="nodelet manager to load into; empty: a standalone node"/>

  <node if="$(arg joy)" pkg="omni_control" type="joy_node" name="joy_node" clear_params="true" output="screen">
    <param name="dev" value="$(arg joy_dev)"/>
    <param name="deadzone" value="0.05"/>
    <!-- A stick held still sends no events: repeat the state well inside teleop's
         joy_timeout (0.5 s) and the base's cmd_vel timeout (0.25 s). -->
    <param name="autorepeat_rate" value="20.0"/>
    <param name="coalesce_interval" value="0.001"/>
  </node>

  <node name="teleop" clear_params="true" output="screen"
        pkg="$(eval 'omni_control' if manager == '' else 'nodelet')"
        type="$(eval 'teleop_node' if manager == '' else 'nodelet')"
        args="$(eval '' if manager == '' else 'load omni_control/Teleop ' + manager)">
    <!-- A nodelet's loader needs no clock (the nodelet runs on its manager's): spare it the
         simulator's /clock traffic. -->
    <remap if="$(eval manager != '')" from="/clock" to="/clock_unused"/>
    <rosparam command="load" file="$(arg config)"/>
    <remap from="teleop/cmd_vel" to="$(arg cmd_vel)"/>
  </node>
</launch>
