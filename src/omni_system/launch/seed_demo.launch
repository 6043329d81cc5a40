<launch>
  <!-- make demo: the paper's seed experiment on the whole simulated
       system: the simulated camera 1.83 m high, 45.47 deg from the vertical, 320x240; the
       robot from (0.00, 1.20, yaw 0) to (0.40, 2.00, yaw 0) under PID feedback from the
       camera. The monitor (omni_system/seed_demo.py) prints progress and the final errors,
       writes the plot and the rosbag into output_dir, and ends the launch when it is done. -->
  <arg name="rviz" default="false"/>
  <arg name="sim_speed" default="0.0" doc="1 = real time, 0 = as fast as the CPU allows"/>
  <arg name="output_dir" default="" doc="where the plot, rosbag and result go; empty: $ROS_HOME/omni_demo (never the install tree)"/>
  <arg name="bag" default="true"/>
  <arg name="bag_images" default="false" doc="also record /camera/image_raw (7 MB per simulated second)"/>
  <arg name="hold" default="0.0" doc="wall seconds to keep rviz open after the result"/>

  <include file="$(find omni_system)/launch/sim.launch">
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="sim_speed" value="$(arg sim_speed)"/>
    <arg name="camera_height" value="1.83"/>
    <arg name="camera_tilt_deg" value="45.47"/>
    <arg name="camera_info_url" value="package://omni_vision/config/seed_camera.yaml"/>
    <arg name="start_x" value="0.0"/>
    <arg name="start_y" value="1.2"/>
    <arg name="start_yaw" value="0.0"/>
    <arg name="goal_x" value="0.4"/>
    <arg name="goal_y" value="2.0"/>
    <arg name="goal_yaw" value="0.0"/>
  </include>
  <!-- Simulated time starts once the camera, the follower and the monitor (with its rosbag
       recorder connected) are all in, so the run is recorded from its first step. -->
  <rosparam param="control_loop/sync_clients">[/sim_camera, /follower, /seed_demo]</rosparam>
  <!-- Every cycle's ground truth in the record: the line distance misses no sample. -->
  <param name="control_loop/ground_truth_rate" value="500.0"/>

  <node pkg="omni_system" type="seed_demo.py" name="seed_demo" clear_params="true" output="screen" required="true">
    <param name="start_x" value="0.0"/>
    <param name="start_y" value="1.2"/>
    <param name="start_yaw" value="0.0"/>
    <param name="goal_x" value="0.4"/>
    <param name="goal_y" value="2.0"/>
    <param name="goal_yaw" value="0.0"/>
    <param name="output_dir" value="$(arg output_dir)"/>
    <param name="bag" value="$(arg bag)"/>
    <param name="bag_images" value="$(arg bag_images)"/>
    <param name="hold" value="$(arg hold)"/>
    <param name="sim_speed" value="$(arg sim_speed)" type="str"/>
  </node>
</launch>
