<?xml version="1.0"?>
<package format="3">
  <name>omni_vision</name>
  <version>0.1.0</version>
  <description>
    Pose of the omni base from an external camera: colour-marker tracking (HSV threshold,
    labelling, noise removal, centroids, exact pixel-to-world), the camera-to-world
    transform and its calibration, camera capture, and obstacle sensing from the same camera
    (a learned floor model, segmentation, and an occupancy grid of the floor).
  </description>
  <maintainer email="omni@example.com">Omni Stack Team</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>actionlib</depend>
  <depend>camera_calibration_parsers</depend>
  <depend>camera_info_manager</depend>
  <depend>cv_bridge</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>eigen</depend>
  <depend>geometry_msgs</depend>
  <depend>image_transport</depend>
  <depend>libopencv-dev</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>omni_description</depend>
  <depend>omni_msgs</depend>
  <depend>pluginlib</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>sensor_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_ros</depend>
  <exec_depend>rospy</exec_depend>
  <!-- rosrun image_view image_view: the debug image and masks without rviz -->
  <exec_depend>image_view</exec_depend>
  <test_depend>camera_calibration</test_depend>
  <test_depend>image_geometry</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-opencv</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>python3-rospkg</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
