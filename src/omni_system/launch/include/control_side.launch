<launch>
  <!-- The control PC's side of sim.launch and robot.launch, kept here once: world -> map,
       the diagnostics aggregator, and the fusion, the follower and teleop in one nodelet
       manager. The base (simulated or CUnet) is the caller's. -->
  <arg name="fusion" default="true"
       doc="false: no manager, fusion, follower or teleop (robot.launch vision:=false drives the base alone)"/>
  <arg name="goal_x" default="" doc="a goal in world to run at start; empty: wait for goals"/>
  <arg name="goal_y" default=""/>
  <arg name="goal_yaw" default="0.0"/>
  <arg name="joy" default="false"/>
  <arg name="joy_dev" default="/dev/input/js0"/>
  <arg name="camera_steps" default="true" doc="false: the follower steps at its rate only (the latency baseline)"/>

  <!-- Frames: world -> map identity for clients that use map. -->
  <node pkg="tf2_ros" type="static_transform_publisher" name="world_to_map" clear_params="true"
        args="0 0 0 0 0 0 world map">
    <!-- A static transform needs no time: spare it the simulator's /clock traffic. -->
    <remap from="/clock" to="/clock_unused"/>
  </node>
  <!-- /diagnostics grouped on /diagnostics_agg: camera, control, hardware, simulation. It
       keeps /clock: it publishes and judges staleness in ROS time. -->
  <node pkg="diagnostic_aggregator" type="aggregator_node" name="diagnostic_aggregator" clear_params="true">
    <rosparam command="load" file="$(find omni_control)/config/diagnostics_analyzers.yaml"/>
  </node>

  <!-- The control side's nodelet manager: the fusion, the follower and teleop. The fused pose
       reaches the follower without being serialised, and at each control step the simulator
       waits for one process less. Not the camera's manager: the camera pipeline (the paper's
       PC2) can die without taking the fusion with it, so world -> odom keeps its last
       correction and the follower sees "camera lost" rather than a dead fusion (a fix is a few
       hundred bytes to copy); and split over two PCs the fusion sees the camera PC's stamps
       against the control PC's clock. -->
  <group if="$(arg fusion)">
    <node pkg="nodelet" type="nodelet" name="control_manager" clear_params="true" args="manager" output="screen" required="true"/>
    <!-- world -> odom: camera + odometry fusion. It is identity until the
         first camera fix (one frame, 33 ms, after the start). -->
    <include file="$(find omni_control)/launch/pose_fusion.launch">
      <arg name="manager" value="control_manager"/>
    </include>
    <!-- The follower (goals from rviz, the action or goal_x/goal_y; PID on the fused pose)
         with the command mux, and joystick teleop through it. -->
    <include file="$(find omni_control)/launch/follower.launch">
      <arg name="manager" value="control_manager"/>
      <arg name="goal_x" value="$(arg goal_x)"/>
      <arg name="goal_y" value="$(arg goal_y)"/>
      <arg name="goal_yaw" value="$(arg goal_yaw)"/>
      <arg name="camera_steps" value="$(arg camera_steps)"/>
    </include>
    <include file="$(find omni_control)/launch/teleop.launch">
      <arg name="joy" value="$(arg joy)"/>
      <arg name="joy_dev" value="$(arg joy_dev)"/>
      <arg name="manager" value="control_manager"/>
    </include>
  </group>
</launch>
