<library path="lib/libomni_hw_plugins">
  <class name="loopback" type="omni_hw::LoopbackHardware" base_class_type="omni_hw::HardwarePlugin">
    <description>
      Ideal wheels for tests and the first demo: each joint's velocity follows its command one
      cycle later. Paced on the monotonic clock.
    </description>
  </class>
  <class name="cunet" type="omni_hw::CunetHardware" base_class_type="omni_hw::HardwarePlugin">
    <description>
      The real robot: the PC's station on the CUnet bus to the four motor drivers, with
      authenticated blocks (cunet/* parameters, config/cunet.yaml).
    </description>
  </class>
</library>
