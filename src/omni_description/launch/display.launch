<?xml version="1.0"?>
<!-- Show the omni base URDF: robot_state_publisher, a fixed world -> base_link pose,
     zero wheel joint states (joint_state_publisher is not available here) and rviz. -->
<launch>
  <arg name="rviz" default="true" doc="start rviz with rviz/omni.rviz"/>

  <param name="robot_description" textfile="$(find omni_description)/urdf/omni.urdf"/>

  <node name="robot_state_publisher" clear_params="true" pkg="robot_state_publisher" type="robot_state_publisher"/>

  <!-- Fixed world -> base_link pose (x 0, y 1.2, z 0, no rotation), latched on /tf_static.
       Equivalent to "tf2_ros static_transform_publisher 0 1.2 0 0 0 0 world base_link", whose
       binary is not shipped by Debian's tf2_ros packages. -->
  <node name="world_to_base_link" clear_params="true" pkg="rostopic" type="rostopic"
        args="pub -l /tf_static tf2_msgs/TFMessage
              '{transforms: [{header: {stamp: now, frame_id: world}, child_frame_id: base_link, transform: {translation: {x: 0.0, y: 1.2, z: 0.0}, rotation: {x: 0.0, y: 0.0, z: 0.0, w: 1.0}}}]}'"/>

  <!-- Zero positions for the four continuous wheel joints, re-stamped at 10 Hz (-s). -->
  <node name="wheel_joint_states" clear_params="true" pkg="rostopic" type="rostopic"
        args="pub -s -r 10 /joint_states sensor_msgs/JointState
              '{header: auto, name: [wheel_0_joint, wheel_1_joint, wheel_2_joint, wheel_3_joint], position: [0.0, 0.0, 0.0, 0.0], velocity: [], effort: []}'"/>

  <node if="$(arg rviz)" name="rviz" clear_params="true" pkg="rviz" type="rviz"
        args="-d $(find omni_description)/rviz/omni.rviz"/>
</launch>
