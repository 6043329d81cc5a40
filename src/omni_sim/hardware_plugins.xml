<library path="lib/libomni_sim_hardware">
  <class name="bullet" type="omni_sim::BulletHardware" base_class_type="omni_hw::HardwarePlugin">
    <description>
      The simulated base: the Bullet world with the robot on its floor, motors and drivers
      modelled as on the real robot, /sim/ground_truth and /sim/set_wheel_fault. It owns
      simulated time: /clock, and lockstep with the clients on /sim/sync.
    </description>
  </class>
</library>
