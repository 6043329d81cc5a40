<library path="lib/libomni_vision_nodelets">
  <class name="omni_vision/MarkerTracker" type="omni_vision::MarkerTrackerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Colour-marker tracker: the blue (centre) and green (heading) balls in the camera image
      give the pose of base_link in world (/omni_vision/pose), through the exact camera model.
    </description>
  </class>
  <!-- @@SIM_CAMERA_PLUGIN@@ -->
  <!-- @@CAPTURE_PLUGIN@@ -->
</library>
