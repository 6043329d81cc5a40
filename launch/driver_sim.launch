<launch>
  <!-- The four simulated motor-driver stations on the CUnet shim, for running
       robot.launch with no robot (shared/INTERFACES.md). Each runs the Bullet fake
       hardware's motor and driver model (motor.yaml) at 1 kHz; faults go through
       /driver_sim/set_fault (omni_hw/SetDriverFault). omni_hw/doc/cunet.md has the map. -->
  <arg name="cunet_config" default="$(find omni_hw)/config/cunet.yaml" doc="the bus: transport, ports, memory map"/>
  <arg name="transport" default="" doc="udp | shm; empty: the config's (udp on loopback)"/>
  <arg name="drop_fraction" default="0.0" doc="of every frame, both ways"/>
  <arg name="corrupt_fraction" default="0.0" doc="of every frame, both ways (one bit flipped)"/>

  <node pkg="omni_hw" type="cunet_driver_sim" name="driver_sim" output="screen">
    <rosparam command="load" file="$(arg cunet_config)"/>
    <rosparam command="load" file="$(find omni_hw)/config/motor.yaml"/>
    <param if="$(eval transport != '')" name="cunet/transport" value="$(arg transport)"/>
    <param name="driver_sim/drop_fraction" value="$(arg drop_fraction)"/>
    <param name="driver_sim/corrupt_fraction" value="$(arg corrupt_fraction)"/>
  </node>
</launch>
