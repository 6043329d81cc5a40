<library path="lib/libomni_vision_nodelets">
  <class name="omni_vision/MarkerTracker" type="omni_vision::MarkerTrackerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Colour-marker tracker: the blue (centre) and green (heading) balls in the camera image
      give the pose of base_link in world (/omni_vision/pose), through the exact camera model.
    </description>
  </class>
  <class name="omni_vision/Capture" type="omni_vision::CaptureNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Camera capture: frames from a V4L2 device, a device index or a video file
      (cv::VideoCapture) on camera/image_raw + camera/camera_info (bgr8, camera_info_manager),
      reconnecting when the device vanishes, with diagnostics.
    </description>
  </class>
  <class name="omni_vision/ObstacleSensor" type="omni_vision::ObstacleSensorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Obstacle sensing: the camera image against a learned model of the empty floor, with the
      robot's own image masked out at its tracked pose, gives the obstacle map
      (/omni_vision/obstacles, nav_msgs/OccupancyGrid in world); /omni_vision/learn_floor
      learns the floor again.
    </description>
  </class>
</library>
