<library path="lib/libomni_sim_nodelets">
  <class name="omni_sim/SimCamera" type="omni_sim::SimCameraNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Simulated overhead camera: renders the robot's marker balls and chassis on a textured
      floor from /sim/ground_truth at k / fps of simulated time, publishes camera/image_raw +
      camera/camera_info, and keeps in lockstep with the simulator through /sim/sync.
      Parameters include latency (s from capture to publication) and camera_clock_offset
      (s added to every stamp: a camera PC whose clock is ahead).
    </description>
  </class>
</library>
