<launch>
  <!-- The four simulated motor-driver stations on the CUnet shim, for running
       robot.launch with no robot (shared/INTERFACES.md). Filled in by the CUnet issue. -->
</launch>
