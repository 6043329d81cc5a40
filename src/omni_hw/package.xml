<?xml version="1.0"?>
<package format="3">
  <name>omni_hw</name>
  <version>0.1.0</version>
  <description>
    What talks to the real hardware of the four-omniwheel base, in the shape of ros_control's
    RobotHW: a ROS-free core (joint handles, loop pacing and timing, a loop-back fake, the
    motor model, the CUnet shim with the motor-driver protocol and its authentication), the
    hardware plugins the control loop loads by name (loopback, cunet) and the bus key tool.
  </description>
  <maintainer email="omni@example.com">Omni Stack Team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>diagnostic_updater</depend>
  <depend>boost</depend>
  <depend>std_msgs</depend>
  <depend>omni_description</depend>
  <depend>omni_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>libsodium-dev</depend>
  <depend>eigen</depend>
  <depend>pluginlib</depend>
  <build_depend>pkg-config</build_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <export>
    <omni_hw plugin="${prefix}/hardware_plugins.xml"/>
  </export>
</package>
