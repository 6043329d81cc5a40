<launch>
  <!-- The four simulated motor-driver stations on the CUnet shim, for running
       robot.launch with no robot. Each runs the Bullet fake
       hardware's motor and driver model (motor.yaml) at 1 kHz; faults go through
       /driver_sim/set_fault (omni_msgs/SetDriverFault). omni_hw/doc/cunet.md has the map. -->
  <arg name="cunet_config" default="$(find omni_hw)/config/cunet.yaml" doc="the bus: transport, ports, memory map"/>
  <arg name="transport" default="" doc="udp | shm; empty: the config's (udp on loopback)"/>
  <arg name="drop_fraction" default="0.0" doc="of every frame, both ways"/>
  <arg name="corrupt_fraction" default="0.0" doc="of every frame, both ways (one bit flipped)"/>
  <arg name="cunet_key" default="" doc="the bus key file, as robot.launch's; empty: cunet.yaml's key_file"/>
  <arg name="generate_key" default="true" doc="create the key file (mode 0600) when it does not exist"/>
  <arg name="cunet_pc_port" default="" doc="UDP port of the PC station; empty: cunet.yaml's"/>
  <arg name="cunet_drivers_port" default="" doc="UDP port of the driver stations; empty: cunet.yaml's"/>
  <arg name="cunet_shm_name" default="" doc="shared-memory segment (transport shm); empty: cunet.yaml's"/>
  <arg name="on_blocks" default="false" doc="true: each wheel turns in the air, its load the wheel alone (the wheel check)"/>

  <node pkg="omni_sim" type="cunet_driver_sim" name="driver_sim" output="screen" clear_params="true">
    <rosparam command="load" file="$(arg cunet_config)"/>
    <rosparam command="load" file="$(find omni_hw)/config/motor.yaml"/>
    <param if="$(eval transport != '')" name="cunet/transport" value="$(arg transport)"/>
    <param name="driver_sim/drop_fraction" value="$(arg drop_fraction)"/>
    <param name="driver_sim/corrupt_fraction" value="$(arg corrupt_fraction)"/>
    <param name="driver_sim/generate_key" value="$(arg generate_key)"/>
    <!-- In the air a wheel's load is its own axle inertia (the URDF wheel's), not a quarter of the robot. -->
    <param if="$(arg on_blocks)" name="driver_sim/load_inertia" value="3.125e-4"/>
    <param if="$(eval cunet_key != '')" name="cunet/key_file" value="$(arg cunet_key)"/>
    <param if="$(eval cunet_pc_port != '')" name="cunet/udp/pc_port" value="$(arg cunet_pc_port)" type="int"/>
    <param if="$(eval cunet_drivers_port != '')" name="cunet/udp/drivers_port" value="$(arg cunet_drivers_port)" type="int"/>
    <param if="$(eval cunet_shm_name != '')" name="cunet/shm/name" value="$(arg cunet_shm_name)" type="str"/>
  </node>
</launch>
