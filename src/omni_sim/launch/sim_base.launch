<launch>
  <!-- The base on simulated hardware: omni_control's base.launch with the Bullet world
       (hardware bullet), which owns /clock, and the simulator's parameters. -->
  <arg name="hardware" default="bullet" doc="bullet (the Bullet world) | loopback (ideal wheels, real time)"/>
  <arg name="floor" default="carpet" doc="carpet | hard"/>
  <arg name="start_x" default="0.0"/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_yaw" default="0.0"/>
  <arg name="sim_speed" default="1.0" doc="1 = real time, 0 = as fast as the CPU allows"/>
  <arg name="obstacles" default="" doc="a YAML list of obstacles to place (config/obstacles_example.yaml)"/>
  <arg name="obstacles_at" default="0.0" doc="s of simulated time at which they are placed"/>
  <arg name="on_blocks" default="false" doc="true: the chassis is held 5 cm above the floor, the wheels turn in the air (the wheel check)"/>
  <arg name="true_wheel_radius_scale" default="" doc="the real wheels' radii over the URDF's, a YAML list of four factors; empty: all 1"/>
  <arg name="true_wheel_distance" default="" doc="m, the real centre-to-wheel distance; empty: the URDF's"/>
  <arg name="kinematics" default="" doc="a calibrated wheel geometry YAML for the controller and the odometry; empty: the URDF's"/>

  <include file="$(find omni_control)/launch/base.launch">
    <arg name="hardware" value="$(arg hardware)"/>
    <arg name="kinematics" value="$(arg kinematics)"/>
  </include>
  <group if="$(eval hardware == 'bullet')" ns="control_loop">
    <rosparam command="load" file="$(find omni_sim)/config/bullet.yaml"/>
    <param name="floor" value="$(arg floor)"/>
    <param name="start_x" value="$(arg start_x)"/>
    <param name="start_y" value="$(arg start_y)"/>
    <param name="start_yaw" value="$(arg start_yaw)"/>
    <param name="sim_speed" value="$(arg sim_speed)"/>
    <rosparam if="$(eval obstacles != '')" command="load" file="$(arg obstacles)" param="obstacles"/>
    <param name="obstacles_at" value="$(arg obstacles_at)"/>
    <param name="on_blocks" value="$(arg on_blocks)"/>
    <rosparam if="$(eval true_wheel_radius_scale != '')" param="true_wheel_radius_scale" subst_value="true">$(arg true_wheel_radius_scale)</rosparam>
    <param if="$(eval true_wheel_distance != '')" name="true_wheel_distance" value="$(arg true_wheel_distance)" type="double"/>
  </group>
</launch>
