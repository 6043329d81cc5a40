<launch>
  <!-- The base: robot_description, the control loop (hardware read -> base controller ->
       hardware write) and robot_state_publisher. Shared by sim.launch and robot.launch. -->
  <arg name="hardware" default="loopback"
       doc="a hardware plugin's name: loopback | cunet (omni_hw) | bullet (omni_sim: include omni_sim's sim_base.launch, which sets its parameters)"/>
  <arg name="config" default="$(find omni_control)/config/base_controller.yaml"/>
  <arg name="kinematics" default=""
       doc="a calibrated wheel geometry YAML (wheel_radius: four values, wheel_distance; calibrate_kinematics writes it) for the controller and the odometry; empty: the URDF's"/>
  <!-- Real hardware only (hardware:=cunet). -->
  <arg name="cunet_config" default="$(find omni_hw)/config/cunet.yaml"/>
  <!-- Overrides of cunet_config's values; empty: the file's. -->
  <arg name="cunet_key" default=""/>
  <arg name="cunet_pc_port" default=""/>
  <arg name="cunet_drivers_port" default=""/>
  <arg name="cunet_shm_name" default=""/>

  <param name="robot_description" textfile="$(find omni_description)/urdf/omni.urdf"/>

  <node pkg="omni_control" type="control_loop_node" name="control_loop" output="screen" required="true"
        clear_params="true">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam command="load" file="$(find omni_hw)/config/motor.yaml"/>
    <param name="hardware" value="$(arg hardware)"/>
    <rosparam if="$(eval kinematics != '')" command="load" file="$(arg kinematics)" ns="kinematics"/>
  </node>
  <group if="$(eval hardware == 'cunet')" ns="control_loop">
    <rosparam command="load" file="$(arg cunet_config)"/>
    <param if="$(eval cunet_key != '')" name="cunet/key_file" value="$(arg cunet_key)"/>
    <param if="$(eval cunet_pc_port != '')" name="cunet/udp/pc_port" value="$(arg cunet_pc_port)" type="int"/>
    <param if="$(eval cunet_drivers_port != '')" name="cunet/udp/drivers_port" value="$(arg cunet_drivers_port)" type="int"/>
    <param if="$(eval cunet_shm_name != '')" name="cunet/shm/name" value="$(arg cunet_shm_name)" type="str"/>
  </group>

  <!-- Keeps /clock: Debian's robot_state_publisher sends the fixed joints (chassis, balls) to
       /tf_static from a one-shot timer, which in simulated time never fires without a clock. -->
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher" clear_params="true"/>
</launch>
