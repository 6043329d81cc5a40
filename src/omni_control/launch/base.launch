<launch>
  <!-- The base: robot_description, the control loop (hardware read -> base controller ->
       hardware write) and robot_state_publisher. Shared by sim.launch and robot.launch. -->
  <arg name="hardware" default="loopback" doc="loopback | bullet | cunet"/>
  <arg name="config" default="$(find omni_control)/config/base_controller.yaml"/>

  <param name="robot_description" textfile="$(find omni_description)/urdf/omni.urdf"/>

  <node pkg="omni_control" type="control_loop_node" name="control_loop" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="hardware" value="$(arg hardware)"/>
  </node>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
</launch>
