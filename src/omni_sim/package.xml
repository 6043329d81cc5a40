<?xml version="1.0"?>
<package format="3">
  <name>omni_sim</name>
  <version>0.1.0</version>
  <description>
    Everything that exists only for simulation, around one world: the Bullet world with the
    omni base on its floor, as hardware the control loop loads by name (bullet); the
    simulator's clock and lockstep barrier; /sim/ground_truth and wheel faults; the simulated
    camera that renders the same world; the motor driver model and the CUnet driver simulator
    (driver_sim.launch).
  </description>
  <maintainer email="omni@example.com">Omni Stack Team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>pkg-config</build_depend>
  <depend>bullet</depend>
  <depend>camera_info_manager</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>eigen</depend>
  <depend>image_transport</depend>
  <depend>libopencv-dev</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>omni_description</depend>
  <depend>omni_hw</depend>
  <depend>omni_msgs</depend>
  <depend>pluginlib</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <!-- sim_base.launch: the base, from omni_control, on the simulated hardware -->
  <exec_depend>omni_control</exec_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslib</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>python3-yaml</test_depend>
  <!-- the real-time-factor benchmark runs the base controller on the simulated base -->
  <test_depend>omni_control</test_depend>

  <export>
    <omni_hw plugin="${prefix}/hardware_plugins.xml"/>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
