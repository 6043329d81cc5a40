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
</library>
