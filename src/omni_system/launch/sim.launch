<launch>
  <!-- The whole system in simulation:
       the base on the Bullet fake hardware, which owns /clock, and the simulated camera and
       the tracker in one nodelet manager, the pose fusion, the follower and teleop. -->
  <arg name="rviz" default="true"/>
  <arg name="start_x" default="0.0"/>
  <arg name="start_y" default="1.2"/>
  <arg name="start_yaw" default="0.0"/>
  <arg name="goal_x" default="" doc="with no goal it waits for goals from rviz or the action"/>
  <arg name="goal_y" default=""/>
  <arg name="goal_yaw" default="0.0"/>
  <arg name="sim_speed" default="1.0" doc="1 = real time, 0 = as fast as the CPU allows"/>
  <arg name="floor" default="carpet" doc="carpet | hard"/>
  <arg name="on_blocks" default="false" doc="true: the robot stands on blocks, its wheels in the air (rosrun omni_control check_wheels --on-blocks)"/>
  <arg name="camera_height" default="1.83"/>
  <arg name="camera_tilt_deg" default="45.47"/>
  <arg name="camera_info_url" default="package://omni_vision/config/seed_camera.yaml"/>
  <arg name="true_camera_height" default="$(arg camera_height)"/>
  <arg name="true_camera_tilt_deg" default="$(arg camera_tilt_deg)"/>
  <arg name="camera_noise" default="1.0" doc="pixel noise, grey levels (1: the clean default)"/>
  <arg name="distractors" default="false"/>
  <arg name="light" default="1.0" doc="the simulated room's light factor at start (/sim/light changes it)"/>
  <arg name="marker_center_rgb" default="" doc="the centre ball's true colour: a YAML list of three values 0-1, e.g. &quot;[0.1, 0.4, 0.9]&quot;; empty: the URDF's"/>
  <arg name="marker_heading_rgb" default="" doc="the heading ball's true colour, as marker_center_rgb"/>
  <arg name="decoy_markers" default="" doc="a second pair of marker balls with no robot under them, at world &quot;[x, y, yaw]&quot;; empty: none"/>
  <arg name="markers" default="" doc="the tracker's colour YAML (calibrate_colours writes one); empty: omni_vision's config/markers.yaml"/>
  <arg name="true_wheel_radius_scale" default="" doc="the simulated robot's real wheel radii over the URDF's: a YAML list of four factors, e.g. &quot;[1.04, 0.97, 1.0, 1.02]&quot;; empty: all 1"/>
  <arg name="true_wheel_distance" default="" doc="m, the simulated robot's real centre-to-wheel distance; empty: the URDF's"/>
  <arg name="kinematics" default="" doc="a calibrated wheel geometry YAML (wheel_radius, wheel_distance) for the controller and the odometry; empty: the URDF's"/>
  <arg name="joy" default="false"/>
  <arg name="joy_dev" default="/dev/input/js0"/>
  <arg name="camera_steps" default="true"
       doc="false: the follower steps at its 50 Hz only, each fix acted on at the next step (the baseline of make latency)"/>
  <arg name="hardware" default="bullet" doc="fake hardware: bullet (physics) or loopback (ideal wheels)"/>
  <arg name="obstacles" default="" doc="a YAML list of obstacles to place in the world ($(find omni_sim)/config/obstacles_example.yaml)"/>
  <arg name="floor_model" default=""
       doc="the obstacle sensing's saved floor model; empty: it learns the empty floor at start, and the obstacles are placed after that"/>
  <arg name="obstacles_at" default="$(eval 0.0 if floor_model else 2.0)"
       doc="s of simulated time at which the obstacles are placed (the floor is learned from the first 30 frames, 1 s)"/>
  <!-- The paper's two-PC split (README "Two PCs"): run `pc:=control` on the robot's PC and
       `pc:=vision` on the camera's, against one master. The groups below are not indented, to
       keep this file's history readable. -->
  <arg name="pc" default="both"
       doc="both: everything here | vision: the camera side (sim camera, tracker, camera tf, in their manager) | control: the rest (simulator; fusion, follower and teleop in their manager; rviz)"/>
  <arg name="pc_allowed_both_vision_control" value="$(eval {'both': 0, 'vision': 0, 'control': 0}[pc])"/>
  <arg name="camera_clock_offset" default="0.0"
       doc="s the camera PC's clock is ahead: the simulated camera adds it to every image stamp"/>

  <!-- The simulator owns time. -->
  <param name="/use_sim_time" value="$(eval hardware == 'bullet')"/>

  <group if="$(eval pc != 'vision')">
  <include file="$(find omni_sim)/launch/sim_base.launch">
    <arg name="hardware" value="$(arg hardware)"/>
    <arg name="floor" value="$(arg floor)"/>
    <arg name="start_x" value="$(arg start_x)"/>
    <arg name="start_y" value="$(arg start_y)"/>
    <arg name="start_yaw" value="$(arg start_yaw)"/>
    <arg name="sim_speed" value="$(arg sim_speed)"/>
    <arg name="obstacles" value="$(arg obstacles)"/>
    <arg name="obstacles_at" value="$(arg obstacles_at)"/>
    <arg name="on_blocks" value="$(arg on_blocks)"/>
    <arg name="true_wheel_radius_scale" value="$(arg true_wheel_radius_scale)"/>
    <arg name="true_wheel_distance" value="$(arg true_wheel_distance)"/>
    <arg name="kinematics" value="$(arg kinematics)"/>
  </include>

  <!-- Simulated time starts once the camera and the follower are up (lockstep clients), so a
       run is the same at any sim_speed. Split over two PCs, the vision side joins later. -->
  <rosparam if="$(eval pc == 'both')" param="control_loop/sync_clients">[/sim_camera, /follower]</rosparam>

  <include file="$(find omni_system)/launch/include/control_side.launch">
    <arg name="goal_x" value="$(arg goal_x)"/>
    <arg name="goal_y" value="$(arg goal_y)"/>
    <arg name="goal_yaw" value="$(arg goal_yaw)"/>
    <arg name="joy" value="$(arg joy)"/>
    <arg name="joy_dev" value="$(arg joy_dev)"/>
    <arg name="camera_steps" value="$(arg camera_steps)"/>
  </include>
  </group>

  <!-- The simulated camera and the tracker share one nodelet manager: frames are not copied. -->
  <group if="$(eval pc != 'control')">
  <node pkg="nodelet" type="nodelet" name="camera_manager" clear_params="true" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="sim_camera" clear_params="true" output="screen"
        args="load omni_sim/SimCamera camera_manager">
    <param name="camera_info_url" value="$(arg camera_info_url)"/>
    <param name="true_camera_height" value="$(arg true_camera_height)"/>
    <param name="true_camera_tilt_deg" value="$(arg true_camera_tilt_deg)"/>
    <param name="noise" value="$(arg camera_noise)"/>
    <param name="distractors" value="$(arg distractors)"/>
    <param name="light" value="$(arg light)"/>
    <rosparam if="$(eval marker_center_rgb != '')" param="marker_center_rgb" subst_value="true">$(arg marker_center_rgb)</rosparam>
    <rosparam if="$(eval marker_heading_rgb != '')" param="marker_heading_rgb" subst_value="true">$(arg marker_heading_rgb)</rosparam>
    <rosparam if="$(eval decoy_markers != '')" param="decoy_markers" subst_value="true">$(arg decoy_markers)</rosparam>
    <param name="camera_clock_offset" value="$(arg camera_clock_offset)"/>
    <!-- The loader needs no clock; the camera itself takes /clock past this remap. -->
    <remap from="/clock" to="/clock_unused"/>
  </node>
  <include file="$(find omni_vision)/launch/tracker.launch">
    <arg name="manager" value="camera_manager"/>
    <arg name="start_manager" value="false"/>
    <arg name="load_description" value="$(eval pc == 'vision')"/>
    <arg name="camera_height" value="$(arg camera_height)"/>
    <arg name="camera_tilt_deg" value="$(arg camera_tilt_deg)"/>
    <arg name="floor_model" value="$(arg floor_model)"/>
    <arg name="markers" value="$(arg markers)"/>
  </include>
  </group>

  <node if="$(eval rviz and pc != 'vision')" pkg="rviz" type="rviz" name="rviz" clear_params="true"
        args="-d $(find omni_description)/rviz/omni.rviz"/>
</launch>
